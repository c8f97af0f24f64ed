#pragma once
/// @file scenario.hpp
/// A planning problem as stored in configs/scenarios/*.scenario.yaml (format: configs/scenarios/README.md):
/// a map file, a start and a goal. Positions in metres (world frame) of the trailer's rear axle, heading
/// theta3 in radians counter-clockwise from +x, steering = the equilibrium steering angle alpha_e (rad).

#include <optional>
#include <string>

namespace g2t::io {

/// A rig configuration given by a user: trailer axle pose plus steering angle. For the start, the joint
/// angles beta3, beta2 may be given too (the rig is then not in an equilibrium); when absent, the rig
/// stands in the circular equilibrium of `steering` (eq. 3). A goal always is an equilibrium.
struct ScenarioState {
  double x = 0.0;         ///< m
  double y = 0.0;         ///< m
  double heading = 0.0;   ///< theta3, rad
  double steering = 0.0;  ///< alpha (start) or alpha_e (goal), rad
  std::optional<double> beta3 = std::nullopt;  ///< trailer-dolly angle, rad (start only)
  std::optional<double> beta2 = std::nullopt;  ///< dolly-truck angle, rad (start only)
};

/// Figures the paper reports for the scenario, for comparison only.
struct ScenarioReference {
  double planning_time_ms = 0.0;
  int expanded_edges = 0;
  std::string cpu;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string map_path;  ///< resolved: relative paths are taken from the scenario file's folder
  ScenarioState start;
  ScenarioState goal;
  std::optional<ScenarioReference> reference;
};

}  // namespace g2t::io
