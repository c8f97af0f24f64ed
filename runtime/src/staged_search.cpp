#include "staged_search.hpp"

#include <algorithm>
#include <chrono>

#include "g2t/runtime/deadline.hpp"
#include "backward_reach.hpp"

namespace g2t::runtime::detail {

namespace {
void addStats(SearchStats& to, const SearchStats& from) {
  to.expanded += from.expanded;
  to.evaluated_edges += from.evaluated_edges;
  to.generated += from.generated;
  to.reopened += from.reopened;
  to.rescans += from.rescans;
  to.time_s += from.time_s;
}
}  // namespace

SearchResult stagedSearch(AStarSearch& search, InformedHeuristic& heuristic, const CollisionChecker& checker,
                          const LatticeState& start, const LatticeState& goal, double time_budget_s) {
  const InformedHeuristicOptions& o = heuristic.bounds().options();
  const SearchLimits limits = search.limits();
  // Only for a valid start and goal: the search itself throws for states outside the lattice and reports
  // kInvalidStart / kInvalidGoal.
  const PrimitiveSet* set = heuristic.bounds().primitiveSet();
  const auto valid = [&](const LatticeState& s) {
    return s.heading >= 0 && s.heading < set->headingCount() && s.alpha >= 0 && s.alpha < set->alphaCount() &&
           checker.stateFree(s);
  };
  if (o.backward_reach_first > 0 && set && valid(start) && valid(goal)) {
    const auto t0 = std::chrono::steady_clock::now();
    if (backwardReach(*set, checker, start, goal, o.backward_reach_first,
                      deadlineAfter(t0, time_budget_s)) == BackwardReach::kSealed) {
      SearchResult r;
      r.status = PlanStatus::kNoPath;  // the goal's backward-reachable set ran out without the start
      r.stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return r;
    }
  }
  if (o.heading_obstacle_after == 0 || o.heading_obstacle_after >= limits.max_expansions ||
      !heuristic.headingBoundFits(checker)) {
    return search.search(checker, start, goal, time_budget_s);
  }
  SearchLimits first = limits;
  first.max_expansions = o.heading_obstacle_after;
  search.setLimits(first);
  SearchResult a = search.search(checker, start, goal, time_budget_s);
  search.setLimits(limits);
  if (a.status != PlanStatus::kLimitReached || a.stats.expanded < first.max_expansions) return a;

  const auto t0 = std::chrono::steady_clock::now();
  const double left_s = time_budget_s - a.stats.time_s;
  const auto deadline = deadlineAfter(t0, left_s);
  if (o.backward_reach_states > 0 && set &&
      backwardReach(*set, checker, start, goal, o.backward_reach_states, deadline) == BackwardReach::kSealed) {
    a.status = PlanStatus::kNoPath;  // the goal's backward-reachable set ran out without the start
    a.stats.time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return a;
  }
  heuristic.prepareHeadingBound(checker, start, goal, deadline);
  const double build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  SearchLimits second = limits;
  second.max_expansions = limits.max_expansions - a.stats.expanded;
  search.setLimits(second);
  SearchResult b = search.search(checker, start, goal, time_budget_s - a.stats.time_s - build_s);
  search.setLimits(limits);
  b.stats.time_s += build_s;
  addStats(b.stats, a.stats);
  return b;
}

}  // namespace g2t::runtime::detail
