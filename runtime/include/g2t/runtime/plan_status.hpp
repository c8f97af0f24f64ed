#pragma once
/// @file plan_status.hpp
/// How a plan ended and what its search did (Planner::plan's PlanResult).

#include <cstddef>

namespace g2t::runtime {

/// What Planner::plan returns as status (every other failure is an exception, planner.hpp).
enum class PlanStatus : int {
  kFound = 0,         ///< an optimal plan was found
  kNoPath = 1,        ///< the reachable lattice was exhausted without reaching the goal
  kInvalidStart = 2,  ///< the start's footprint is in collision or outside the map
  kInvalidGoal = 3,   ///< the goal's footprint is in collision or outside the map
  kLimitReached = 4,  ///< max_expansions, max_time_s or max_states hit first
};
const char* toString(PlanStatus s);

/// What one search did.
struct SearchStats {
  std::size_t expanded = 0;         ///< states popped and expanded
  std::size_t evaluated_edges = 0;  ///< edges collision-checked
  std::size_t generated = 0;        ///< search states created
  std::size_t reopened = 0;         ///< closed states whose cost improved (0 for a consistent heuristic)
  std::size_t rescans = 0;          ///< lazy mode: deferred parts of expansions taken up again (tokens)
  double time_s = 0.0;              ///< wall time of the search
};

}  // namespace g2t::runtime
