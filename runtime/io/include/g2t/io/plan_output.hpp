#pragma once
/// @file plan_output.hpp
/// A planned path as handed to users and controllers (PlanReport), and its two file writers: JSON for
/// programs (format: schema/plan_format.md) and an SVG picture like the paper's Figs. 5-7.
/// PlanReport is plain data, independent of the planner's types; the command-line app fills it.
///
/// Units: metres and radians, world frame of the map; headings counter-clockwise from +x.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "g2t/model/vehicle.hpp"
#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::io {

/// The status values of schema/plan_format.md: runtime::toString(PlanStatus) of every planner outcome.
inline constexpr const char* kPlanStatuses[] = {"found", "no_path", "invalid_start", "invalid_goal", "limit_reached"};

/// The start or goal the planner actually used (snapped to the lattice) and how far it is from the
/// requested one: offset = snapped - requested (dheading wrapped to (-pi, pi]).
struct PlanEndpoint {
  double x = 0.0;         ///< trailer rear axle, m
  double y = 0.0;         ///< m
  double heading = 0.0;   ///< theta3, rad
  double steering = 0.0;  ///< equilibrium steering angle alpha_e, rad
  double dx = 0.0;        ///< m
  double dy = 0.0;        ///< m
  double dheading = 0.0;  ///< rad
};

/// One motion primitive of the solution, in driving order.
struct PlanPrimitive {
  int id = 0;         ///< index of the primitive in the library file
  int direction = 1;  ///< +1 forward, -1 backward
};

/// One state along the path, sampled densely along the trailer's arc length.
struct PlanSample {
  double x3 = 0.0, y3 = 0.0;  ///< trailer rear axle, m
  double theta3 = 0.0;        ///< trailer heading, rad
  double beta3 = 0.0;         ///< trailer-dolly angle, rad
  double beta2 = 0.0;         ///< dolly-truck angle, rad
  double alpha = 0.0;         ///< truck steering angle, rad
  int direction = 1;          ///< +1 forward, -1 backward
  double s = 0.0;             ///< trailer rear-axle arc length from the start, m (non-decreasing)
};

/// The full vehicle state a plan starts from (echoed from the request), m and rad, omega in rad/m.
struct PlanVehicleState {
  double x3 = 0.0, y3 = 0.0, theta3 = 0.0, beta3 = 0.0, beta2 = 0.0, alpha = 0.0, omega = 0.0;
};

/// Outcome of the optimal-control refinement (g2t::refine); see schema/plan_format.md.
struct PlanRefinement {
  std::string status;          ///< "refined", "failed" or "off"
  std::string reason;          ///< why it failed; empty otherwise
  int iterations = 0;
  double time_ms = 0.0;
  double lattice_cost = 0.0;   ///< cost of the lattice plan
  double refined_cost = 0.0;   ///< cost of the refined path (when refined)
  double max_violation = 0.0;  ///< largest constraint violation of the solution
  double start_error_m = 0.0, start_error_rad = 0.0;  ///< offsets of the returned path's start from the state
  double goal_error_m = 0.0, goal_error_rad = 0.0;    ///< and of its end from the goal
};

struct PlanReport {
  std::string status;             ///< one of kPlanStatuses (schema/plan_format.md); the writers refuse others
  double cost = 0.0;              ///< planner cost of the solution; not finite when there is none
  double planning_time_ms = 0.0;  ///< wall-clock planning time, ms
  std::int64_t expanded_states = 0;
  std::int64_t evaluated_edges = 0;
  double margin_m = 0.0;     ///< safety margin the collision check grew every body rectangle by, m
  double clearance_m = 0.0;  ///< lower bound on the plan's smallest clearance to an obstacle, m; not finite when none
  PlanEndpoint start;
  PlanEndpoint goal;
  std::vector<PlanPrimitive> primitives;
  std::vector<PlanSample> path;  ///< empty when no path was found
  std::string reason;            ///< for invalid_start / invalid_goal: which value breaks which bound
  std::optional<PlanVehicleState> start_state;  ///< the vehicle state planned from, when known
  std::optional<PlanRefinement> refinement;     ///< absent: the planner has no refinement step
  std::vector<PlanSample> lattice_path;  ///< the lattice plan beneath a refined `path` (SVG only, not in JSON)
  std::string scenario;          ///< scenario name
  std::string library;           ///< primitive library file name
};

/// Writes the report as JSON (schema/plan_format.md) to a temporary file beside `path`, then renames it, so a
/// reader never sees a half-written file. Throws std::invalid_argument for a direction other than +-1,
/// OutputError when the file cannot be written.
void writePlanJson(const PlanReport& report, const std::string& path);

/// Drawing options of writePlanSvg.
struct SvgOptions {
  double outline_spacing_m = 8.0;  ///< vehicle outlines every this much trailer arc length, m (> 0)
  double max_width_px = 1200.0;    ///< the map is scaled to about this width in pixels
};

/// Draws the map, the trailer-axle path coloured by direction, vehicle outlines along it, start and
/// goal, a legend, a scale bar and a title (y axis up). Temporary file + rename like writePlanJson.
/// Throws std::invalid_argument for bad directions or options, OutputError when the file cannot be written.
void writePlanSvg(const PlanReport& report, const runtime::OccupancyGrid& map, const model::VehicleParams& vehicle,
                  const std::string& path, const SvgOptions& options = {});

}  // namespace g2t::io
