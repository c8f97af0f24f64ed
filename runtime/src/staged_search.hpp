#pragma once
/// @file staged_search.hpp
/// (internal) The planner's search (issue 15). First, on every map, the goal's backward-reachable set
/// (backward_reach.hpp, at most InformedHeuristicOptions::backward_reach_first states): if it runs out
/// without the start, kNoPath with no expansions. Then in two stages: where the heading-aware obstacle bound fits
/// the map (InformedHeuristic::headingBoundFits), A* with the heuristic as prepared; if it expands
/// InformedHeuristicOptions::heading_obstacle_after states without finishing, first the goal's
/// backward-reachable set is searched (backward_reach.hpp, at most backward_reach_states states): if it
/// runs out without the start, the result is kNoPath (the first stage's stats); otherwise the bound
/// (heading_obstacle_bound.hpp) is built for this (start, goal) and A* starts again with it. Elsewhere one
/// plain A*.
/// Both stages are optimal A* with admissible bounds, so the result is the one-stage result; the stats
/// add up both stages (expansions, edges, time incl. building the bound), and the limits hold for the sum.
/// Not thread-safe (uses the caller's search and heuristic).

#include "g2t/runtime/astar.hpp"
#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/informed_heuristic.hpp"

namespace g2t::runtime::detail {

/// `search` must use `heuristic` (directly or weighted); `heuristic` prepared for `goal` on checker's map.
/// time_budget_s as AStarSearch::search.
SearchResult stagedSearch(AStarSearch& search, InformedHeuristic& heuristic, const CollisionChecker& checker,
                          const LatticeState& start, const LatticeState& goal, double time_budget_s);

}  // namespace g2t::runtime::detail
