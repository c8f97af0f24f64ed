#pragma once
/// @file plan_check.hpp
/// An independent judge of a lattice plan, for tests and benchmarks: is the plan drivable by the rig of
/// its library and does it stay in free space? Shares no code with the runtime (search, collision
/// checker, swept footprints, path assembly) nor with the model's kinematics: eq. (1) of Ljungqvist et
/// al. and its RK4 integration are written again here, and the footprint is tested against the map with
/// the exact body rectangles. It reads only the library's data (schema::Library) and the map's cells.
///
/// What checkPlan() checks (every failure is one line of PlanCheckReport::failures):
///  1. Chain: each primitive exists, is not reduced away, has the reported direction; the first starts at
///     the plan's start lattice state, each starts where the previous ended (heading, alpha_e, position as
///     the sum of the primitives' grid displacements), the last ends at the goal. The reported cost is the
///     sum of the primitives' costs plus direction_switch_cost per change of direction.
///  2. Re-simulation: eq. (1) is integrated along the plan, driven by each primitive's own steering
///     profile alpha(t) (schema/README.md, "The steering profile between samples": u quadratic through
///     each Hermite-Simpson interval's knot, midpoint and knot; alpha and omega the stored sample's plus
///     the integrals of u) with its direction v = +-1, by classical RK4 with steps of at most
///     max_integration_step_m of truck travel, from the equilibrium configurations of eq. (3) at the
///     lattice joints (the library's beta3e, beta2e, which must make eq. (1)'s beta rates vanish). The
///     state is never reset inside a run of one direction: a forward run is integrated from its first
///     joint through all of its primitives; a backward run from its last joint in reversed time, its
///     stable direction (backward driving is unstable, paper Section II: open-loop, a 2 mm error grows to
///     over a metre within four backward primitives; Theorem 1 makes the reversed run a forward motion).
///     The re-simulated configuration must stay within m x sample_position_tol_m / sample_angle_tol_rad
///     of every stored sample (placed at the primitive's lattice start) and reach every joint and the
///     goal (position, theta3, beta3e, beta2e) within m x joint_position_tol_m / joint_angle_tol_rad,
///     m = 1, 2, ... the primitive's place in its run: the factory accepts each primitive within the
///     tolerance from its own start, and the open-loop drift of a run adds up (in the stable direction
///     in which runs are integrated it is not amplified); each
///     primitive's stored length_m must match the re-simulated trailer path length within length_rel_tol,
///     its alpha must start and end at its joints' alpha_e.
///  3. Bounds of eq. (4): |beta3| <= beta3_max, |beta2| <= beta2_max (re-simulated, every step),
///     |alpha| <= alpha_margin * alpha_max (the profile, every step), |omega| <= omega_max and
///     |u| <= u_max (stored samples), omega = 0 at both ends of every primitive; each up to bound_slack.
///  4. Footprint: at re-simulated configurations spaced so that no point of any body moves more than
///     max_point_step_m between two of them (measured on the rectangles' corners, which bound a rigid
///     body's point displacements), the three body rectangles of the vehicle geometry, each grown by
///     max_point_step_m / 2 on every side (so that they cover the motion between the checked
///     configurations), touch only free cells. A rectangle touches every cell whose closed square meets
///     it; cells outside the map count as occupied (and so do unknown cells, as the map loader reads them).
///  5. Path (when given): the dense path starts at the start and ends at the goal configuration, its
///     samples are at most path_spacing_m apart (trailer axle) and s is their accumulated distance, its
///     directions follow the primitives', and every sample lies within path_position_tol_m /
///     path_angle_tol_rad of the re-simulated motion (matched in driving order), its alpha within
///     path_steering_tol_rad of the steering profile.
///
/// Units: metres, radians; "time" t is truck travel (|v| = 1), as in the library. Thread-safe (pure).

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "g2t/schema/library.hpp"

namespace g2t::test_support {

/// An occupancy grid as the checker reads it: cell (ix, iy) covers [origin_x + ix r, origin_x + (ix + 1) r)
/// x [origin_y + iy r, ...), row-major from the lowest row, non-zero = occupied.
struct CheckGrid {
  int width = 0, height = 0;
  double resolution_m = 1.0, origin_x_m = 0.0, origin_y_m = 0.0;
  std::vector<uint8_t> occupied;
  bool blocked(long ix, long iy) const {
    if (ix < 0 || iy < 0 || ix >= width || iy >= height) return true;
    return occupied[static_cast<std::size_t>(iy) * static_cast<std::size_t>(width) + static_cast<std::size_t>(ix)] != 0;
  }
};

/// A lattice endpoint in the world: trailer rear axle (m), trailer heading theta3 (rad), equilibrium
/// steering angle alpha_e (rad). Must be a lattice state of the library exactly (within 1e-9).
struct Endpoint {
  double x3 = 0.0, y3 = 0.0, theta3 = 0.0, alpha_e = 0.0;
};

/// One sample of a plan's dense path (schema/plan_format.md, "Path").
struct PathPoint {
  double x3 = 0.0, y3 = 0.0, theta3 = 0.0, beta3 = 0.0, beta2 = 0.0, alpha = 0.0;
  int direction = 1;
  double s = 0.0;
};

/// A plan as reported by a planner: what checkPlan() judges.
struct PlanUnderTest {
  Endpoint start, goal;
  std::vector<int32_t> primitives;  ///< indices into Library::primitives, in driving order
  std::vector<int> directions;      ///< +1 / -1 per primitive, as reported
  double cost = 0.0;                ///< reported cost, m
  std::vector<PathPoint> path;      ///< the dense path; empty: not checked
};

/// Tolerances. The defaults are tight against what a factory library achieves: the factory accepts a
/// primitive whose own RK4 re-integration (of the control u) ends within 1e-3 m / 1e-3 rad of its target;
/// this re-simulation (of the steering profile, whole runs without reset) must stay within m x 1e-3 of
/// every stored sample and joint of a run's m-th primitive. Measured on the e2e library's plans: worst
/// 9e-5 m / 3e-4 rad; on the paper library's plans, a forward run of 6 primitives drifts 2.0 mm.
struct PlanCheckOptions {
  double max_integration_step_m = 2e-3;  ///< RK4 step bound, m of truck travel (the factory's is 1e-3
                                         ///< on the control; this one is on the steering profile)
  double sample_position_tol_m = 1e-3;
  double sample_angle_tol_rad = 1e-3;
  double joint_position_tol_m = 1e-3;
  double joint_angle_tol_rad = 1e-3;
  double length_rel_tol = 1e-3;          ///< stored length_m vs re-simulated trailer path length
  double bound_slack = 1e-6;             ///< rad, rad/m, rad/m^2
  double max_point_step_m = 0.02;        ///< footprint checks: body point travel between checks
  double path_spacing_m = 0.1;           ///< largest allowed distance between path samples (+1e-9)
  /// Path sample vs re-simulated motion. The runtime joins stored samples by straight lines (runtime/path.hpp),
  /// which cut the true curve by up to ~6 mm (measured on the e2e library's plans).
  double path_position_tol_m = 0.01;
  double path_angle_tol_rad = 5e-3;      ///< theta3, beta3, beta2
  /// alpha of a path sample vs the steering profile. The runtime interpolates alpha linearly between
  /// stored samples (runtime/path.hpp), which misses the profile by up to ~0.021 rad where the
  /// steering moves fastest (measured on the e2e library); a controller takes it as feed-forward only.
  double path_steering_tol_rad = 0.03;
  double equilibrium_rate_tol = 1e-9;    ///< |d beta / dt| at a joint, rad/m
};

struct PlanCheckReport {
  std::vector<std::string> failures;  ///< empty: the plan passed; at most ~20 kept per check
  double max_sample_position_error_m = 0.0, max_sample_angle_error_rad = 0.0;
  double max_joint_position_error_m = 0.0, max_joint_angle_error_rad = 0.0;
  double max_path_position_error_m = 0.0, max_path_angle_error_rad = 0.0, max_path_steering_error_rad = 0.0;
  std::size_t integration_steps = 0;
  std::size_t footprint_poses = 0;     ///< configurations whose rectangles were tested against the map
  double truck_travel_m = 0.0;
  bool ok() const { return failures.empty(); }
  /// One line: ok/FAILED, the worst errors and counts, then the failures.
  std::string summary() const;
};

PlanCheckReport checkPlan(const schema::Library& lib, const CheckGrid& grid, const PlanUnderTest& plan,
                          const PlanCheckOptions& options = {});

/// Reads a plan file (schema/plan_format.md, format "g2t-plan" version 1) into a PlanUnderTest.
/// Throws std::runtime_error naming the problem (not JSON, wrong format, missing key, status not
/// "success").
PlanUnderTest planFromJson(const std::string& json_text);

// ---- pieces, for other tests (the swept-footprint bound, refinement) ----

/// A configuration of the rig: x3, y3 (m), theta3, beta3, beta2 (rad).
struct RigPose {
  double x3 = 0.0, y3 = 0.0, theta3 = 0.0, beta3 = 0.0, beta2 = 0.0;
};

/// Eq. (1): d/dt of (x3, y3, theta3, beta3, beta2) at steering angle alpha and speed v (+-1).
RigPose rigRate(const model::Geometry& g, const RigPose& p, double alpha, double v);

/// The steering profile of a stored primitive at time t in [0, T], as schema/README.md documents it ("The
/// steering profile between samples"): u quadratic on each Hermite-Simpson interval (linear for an even
/// sample count), alpha and omega its integrals from the stored sample. Outputs alpha and omega.
void steeringAt(const schema::Primitive& p, double t, double& alpha, double& omega);

/// Re-simulates one primitive with eq. (1) driven by its own steering profile (steeringAt), RK4 with steps
/// <= max_step_m: from `from` at t = 0 to t = T, or (reversed) from `from` at t = T back to t = 0, the
/// stable direction of a backward primitive. Calls observer(t, pose, alpha) at the first t and after every
/// step, at_sample(i, pose) on reaching stored sample i. Returns the pose reached.
RigPose resimulate(const model::Geometry& g, const schema::Primitive& p, const RigPose& from, double max_step_m,
                   bool reversed,
                   const std::function<void(double t, const RigPose& pose, double alpha)>& observer,
                   const std::function<void(std::size_t i, const RigPose& pose)>& at_sample);

/// The four corners of each body rectangle (trailer, dolly, truck) at pose p, grown by `grow_m` on every
/// side; 12 points, 4 per body, counter-clockwise.
std::vector<std::array<double, 2>> bodyCorners(const model::VehicleParams& v, const RigPose& p, double grow_m);

/// Calls cell(ix, iy) for every map cell whose closed square meets the convex quadrilateral `q` (world m).
void forEachTouchedCell(const CheckGrid& grid, const std::array<std::array<double, 2>, 4>& q,
                        const std::function<void(long ix, long iy)>& cell);

/// Whether the 4-corner body rectangles in `corners` (bodyCorners' layout) touch only free cells.
bool rectanglesFree(const CheckGrid& grid, const std::vector<std::array<double, 2>>& corners);

}  // namespace g2t::test_support
