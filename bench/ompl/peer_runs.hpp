#pragma once
/// @file peer_runs.hpp
/// The measured runs of the peer benchmark: our lattice planner (warm Planner, a fresh plan per run) and
/// one OMPL planner (a fresh planner per run on one SimpleSetup), each on one scenario.

#include <optional>
#include <string>

#include <ompl/control/SimpleSetup.h>

#include "g2t/io/scenario_loader.hpp"
#include "g2t/runtime/planner.hpp"
#include "peer_stats.hpp"
#include "rig_ompl.hpp"

namespace g2t::bench {

struct OurRow {
  std::string scenario;
  int runs = 0, found = 0;
  std::string status;  ///< of the last run
  Summary time_ms, heuristic_ms;
  double expanded = NAN, edges = NAN, cost = NAN, length = NAN, switches = NAN;  ///< of a found plan
  double map_precompute_ms = NAN;  ///< the map's collision checker, once (not in time_ms)
  std::optional<io::ScenarioReference> reference;
};

struct OmplRow {
  std::string scenario, planner;
  int runs = 0, solved = 0;
  Summary time_ms, length_m, switches;  ///< over the solved runs
  Summary miss;  ///< unsolved runs: the goal distance (m + weighted rad, rig_ompl.cpp) of the closest state
};

/// `runs` plans of scenario `sc` on `grid`; planning time is the wall time of Planner::plan, after the
/// per-goal obstacle field is forgotten (every run pays for it). Path length: trailer axle arc length.
OurRow runOurs(runtime::Planner& planner, const io::Scenario& sc, const runtime::OccupancyGrid& grid, int runs);

/// `runs` solves of planner `name` with `limit_s` each; time = solve() wall time, which ends at the
/// first exact solution (rig_ompl.cpp). Path length: trailer axle arc length of the control path (not
/// simplified) at propagation-step resolution.
OmplRow runOmpl(ompl::control::SimpleSetup& ss, const std::string& scenario, const std::string& name, int runs,
                double limit_s, const RigOmplOptions& options);

}  // namespace g2t::bench
