#pragma once
/// @file refiner.hpp
/// Optimal-control refinement of a lattice plan: from the vehicle's real state (off-lattice, not in
/// equilibrium) to an exact goal pose, warm-started by the lattice path and keeping its sequence of
/// driving directions. The OCP (dynamics of eq. 1 with alpha' = omega, omega' = u; the bounds of eq. 4;
/// omega = 0 at switches and at the goal; corridor constraints keeping every body in obstacle-free boxes)
/// is transcribed by Hermite-Simpson collocation and solved by a sparse primal-dual interior-point method
/// whose KKT systems are factored by SuiteSparse LDL (LDL^T on SuiteSparse AMD's order). Theory and parameters:
/// refine/README.md.
///
/// A refined path is returned only if it converged, re-simulates (RK4 of its own controls from the
/// exact start) to the goal within the tolerances, respects every bound and is collision-free with the
/// exact body rectangles (map semantics of A*: unknown and outside occupied) at <= 0.1 m of trailer
/// travel. Otherwise the status is kFailed with the reason, and the caller keeps the lattice plan.
///
/// Units: m, rad, world frame of the map; "time" is truck travel (m). Thread safety: a Refiner is a
/// workspace (solver and factorisation buffers); use one per thread. The Library must outlive it.

#include <array>
#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/path.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/vehicle_state.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::refine {
namespace detail {
struct LatticeSegment;
}

struct RefineOptions {
  /// Collocation interval, m of truck travel. Shorter: more accurate (Hermite-Simpson error ~ h^4) and
  /// more freedom, but a larger KKT system; 0.75 m keeps the re-simulated goal error below 1e-4 m on
  /// the paper rig while a 60 m plan stays ~80 intervals.
  double step_m = 0.75;
  /// Collocation interval on forward segments, m. Forward driving is stable (the trailers' errors decay),
  /// so coarser intervals there keep the re-simulated goal error small: fewer variables, a smaller KKT
  /// system per iteration; too coarse and the steering passes its bound between collocation points,
  /// which costs a second attempt (bench/README.md, refinement).
  double step_forward_m = 0.75;
  /// Weights of eq. (4)'s smoothness terms, added to the planner's cost (m): w_omega * int omega^2 and
  /// w_u * int u^2 over truck travel. Larger: smoother steering, less length saved.
  double w_omega = 1.0;
  double w_u = 0.1;
  /// Safe boxes: grown from each body's warm-start rectangle in steps of box_step_m up to
  /// box_max_growth_m per side, then shrunk by corridor_margin_m. Larger growth: more freedom to
  /// shorten the path; the margin covers the motion between collocation points.
  double box_step_m = 0.25;
  double box_max_growth_m = 2.5;
  double corridor_margin_m = 0.05;
  /// The trailer axle stays within +-trust_region_m (x and y) of the warm start at every point: keeps
  /// the refinement local (few iterations, the lattice plan's homotopy). Larger: more cost saved where
  /// the lattice path is far from optimal, more iterations. The second attempt (after a solve that did
  /// not converge) doubles it: a start far off the lattice path may need the room to rejoin it.
  double trust_region_m = 2.0;
  /// Within this truck travel of the start the trust region is trust_region_start_factor times as wide:
  /// the start offset blended out of the warm start (heading, joint angles) can need more lateral room
  /// there. Over the next trust_region_start_taper_m metres the factor falls linearly to 1 (a step in
  /// the region's width held solves at its corner). All >= 0; the factor >= 1.
  double trust_region_start_m = 30.0;
  double trust_region_start_factor = 1.5;
  double trust_region_start_taper_m = 20.0;
  /// A solve that stops (stalled, iteration limit) with the trailer held at the trust region is re-solved
  /// once from where it stopped, with the region doubled within 5 m of every held point, before the
  /// second attempt.
  bool trust_region_widening = true;
  /// A corridor row is added only where its corner starts within this distance of its box side (all
  /// rows near a failed footprint check). Smaller: a smaller KKT system, more re-solves.
  double corridor_activation_m = 0.75;
  /// The steering bound is enforced this much tighter at the collocation points, so that the steering
  /// between them (quadratic in truck travel) stays within the bound itself.
  double steering_backoff_rad = 0.005;
  /// The same for |beta3|, |beta2| (their bound pi/2 is a jack-knife; the path should not touch it).
  double joint_backoff_rad = 0.05;
  /// Re-solves with the boxes shrunk by a further 0.1 m around a failed footprint check.
  int max_tightenings = 3;
  /// Re-simulation step, m of truck travel (<= 0.1 m of trailer travel for the paper rig).
  double check_step_m = 0.05;
  double goal_tolerance_m = 1e-3;
  double goal_tolerance_rad = 1e-3;
  int max_iterations = 150;
  /// planAndRefine: when the refinement from the nearest lattice states fails, up to this many other
  /// start lattice states (1 and 2 lattice steps ahead of / behind the vehicle along its heading) and half
  /// as many goal states are searched and refined in turn. More: a higher success rate; each candidate
  /// tried costs one lattice search and one refinement, and only when the first one failed.
  int lattice_candidates = 4;
  /// Wall-clock budget, s, of one refine() call, and of all refinements of one planAndRefine() call
  /// together (every lattice candidate). When it runs out the refinement fails ("time budget") and the
  /// lattice plan is the one to drive. On the paper scenarios a refinement takes 20-200 ms (bench/README.md);
  /// a vehicle sets its planning cycle minus the lattice search. +infinity: no budget.
  double max_time_s = 1.0;
  /// Development: the solver's iterations, the CPU time of each step and the residuals on stderr.
  bool trace = false;
};

enum class RefineStatus { kRefined, kFailed, kOff };
const char* toString(RefineStatus s);

/// Piecewise-constant steering acceleration: u for `duration_m` of truck travel in `direction`.
struct ControlPiece {
  int direction = 1;
  double duration_m = 0.0;
  double u = 0.0;
};

struct RefineResult {
  RefineStatus status = RefineStatus::kOff;
  std::string reason;            ///< why it failed (empty when refined)
  int iterations = 0;            ///< interior-point iterations, all solves
  double time_ms = 0.0;          ///< wall time of refine()
  double cpu_ms = 0.0;           ///< CPU time of refine() on the calling thread
  double lattice_cost = 0.0;     ///< planner cost of the lattice path (incl. switch costs), m
  double refined_cost = 0.0;     ///< planner cost of the refined path (re-simulated), m
  double lattice_objective = 0.0;  ///< OCP objective of the lattice path (warm start)
  double refined_objective = 0.0;  ///< OCP objective of the solution
  double max_violation = 0.0;    ///< largest constraint violation of the NLP solution
  double start_error_m = 0.0, start_error_rad = 0.0;  ///< path start vs vehicle state (refined) or lattice start
  double goal_error_m = 0.0, goal_error_rad = 0.0;    ///< path end vs goal
  runtime::VehicleState start;   ///< the start state used
  std::vector<runtime::PathSample> path;  ///< refined path (status kRefined), samples <= 0.1 m apart
  std::vector<ControlPiece> controls;     ///< its steering profile, from `start`
};

class Refiner {
 public:
  /// Throws std::invalid_argument for non-positive steps or tolerances.
  explicit Refiner(const schema::Library& lib, const RefineOptions& options = {});
  ~Refiner();
  Refiner(const Refiner&) = delete;
  Refiner& operator=(const Refiner&) = delete;

  /// Refines the lattice plan `motions` (from runtime::PlanResult) of cost `lattice_cost` to start
  /// exactly at `start` and end exactly at `goal`. Never throws for a failed refinement (status kFailed).
  RefineResult refine(const runtime::OccupancyGrid& grid, const runtime::VehicleState& start,
                      const runtime::GoalPose& goal, const std::vector<runtime::PlannedMotion>& motions,
                      double lattice_cost);
  /// As above, but the budget ends at `deadline` (steady clock) instead of max_time_s from now.
  RefineResult refine(const runtime::OccupancyGrid& grid, const runtime::VehicleState& start,
                      const runtime::GoalPose& goal, const std::vector<runtime::PlannedMotion>& motions,
                      double lattice_cost, std::chrono::steady_clock::time_point deadline);

  const RefineOptions& options() const { return options_; }

 private:
  struct Workspace;
  /// One solve (with corridor tightenings) on a collocation grid of `scale` x the options' steps, stopped at
  /// `deadline`; true when refined. The map is the workspace's (set by refine()).
  bool solveOnGrid(const std::vector<detail::LatticeSegment>& segs, const std::array<double, 7>& s0,
                   const std::array<double, 7>& g0, double scale, double trust_m,
                   std::chrono::steady_clock::time_point deadline, RefineResult& res);
  const schema::Library* lib_;
  RefineOptions options_;
  std::unique_ptr<Workspace> ws_;
};

/// A lattice plan and its refinement.
struct RefinedPlan {
  runtime::PlanResult lattice;  ///< the lattice plan refined (or the one between the nearest lattice states)
  RefineResult refinement;      ///< status kOff when the search failed or the states were invalid
  std::string status;           ///< "found", "invalid_start", "invalid_goal", or the search's status
  std::string reason;           ///< for invalid states: which value and which bound
  /// The path to drive: refinement.path when refined, else lattice.path.
  const std::vector<runtime::PathSample>& path() const {
    return refinement.status == RefineStatus::kRefined ? refinement.path : lattice.path;
  }
};

/// Validates start and goal (runtime::startStateProblem / goalPoseProblem), searches the lattice between
/// the lattice states nearest to them, and refines when `refiner` is not null. If that refinement fails,
/// lattice states ahead of and behind the start (then the goal) are tried (RefineOptions::
/// lattice_candidates); `lattice` is then the plan that was refined. iterations, time_ms and cpu_ms of the
/// refinement count every refinement tried.
RefinedPlan planAndRefine(runtime::Planner& planner, Refiner* refiner, const runtime::OccupancyGrid& grid,
                          const runtime::VehicleState& start, const runtime::GoalPose& goal);

}  // namespace g2t::refine
