#pragma once
/// @file scenario_loader.hpp
/// Loader for planning scenarios (configs/scenarios/*.scenario.yaml; format: configs/scenarios/README.md).

#include <string>

#include "g2t/io/scenario.hpp"

namespace g2t::io {

/// Loads a scenario. Keys: name, map, start, goal (required), description, reference (optional); start
/// and goal need x, y (m), heading, steering (rad); reference needs planning_time_ms and expanded_edges,
/// cpu is optional. The map path is resolved relative to the scenario file's folder and must exist.
/// Unknown or duplicate keys, wrong types and non-finite numbers throw InputError naming the file and key.
Scenario loadScenario(const std::string& path);

}  // namespace g2t::io
