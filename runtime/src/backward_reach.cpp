#include "backward_reach.hpp"

#include <unordered_set>
#include <vector>

#include "g2t/runtime/astar.hpp"

namespace g2t::runtime::detail {

BackwardReach backwardReach(const PrimitiveSet& set, const CollisionChecker& checker, const LatticeState& start,
                            const LatticeState& goal, std::size_t max_states,
                            std::chrono::steady_clock::time_point deadline, std::size_t* found) {
  if (start == goal) {
    if (found) *found = 1;
    return BackwardReach::kReached;
  }
  const int alphas = set.alphaCount();
  const std::vector<Motion>& motions = set.motions();
  // Motions by end class, with their start (heading, alpha).
  std::vector<std::vector<uint32_t>> into(static_cast<std::size_t>(set.headingCount()) * alphas);
  std::vector<LatticeState> from_class(motions.size());
  for (int h = 0; h < set.headingCount(); ++h) {
    for (int a = 0; a < alphas; ++a) {
      for (uint32_t m = set.motionsBegin(h, a); m < set.motionsEnd(h, a); ++m) {
        into[static_cast<std::size_t>(motions[m].end_heading) * alphas + motions[m].end_alpha].push_back(m);
        from_class[m] = {0, 0, static_cast<int16_t>(h), static_cast<int16_t>(a)};
      }
    }
  }
  std::unordered_set<uint64_t> seen{packSearchState(goal, 0)};
  std::vector<LatticeState> todo{goal};
  BackwardReach result = BackwardReach::kSealed;
  while (!todo.empty()) {
    const LatticeState v = todo.back();
    todo.pop_back();
    if (seen.size() >= max_states || std::chrono::steady_clock::now() > deadline) {
      result = BackwardReach::kBudget;
      break;
    }
    for (uint32_t m : into[static_cast<std::size_t>(v.heading) * alphas + v.alpha]) {
      LatticeState p = from_class[m];
      p.x = v.x - motions[m].dx;
      p.y = v.y - motions[m].dy;
      const uint64_t key = packSearchState(p, 0);
      if (seen.count(key) != 0 || !checker.motionFree(p, m)) continue;
      seen.insert(key);
      if (p == start) {
        result = BackwardReach::kReached;
        todo.clear();
        break;
      }
      todo.push_back(p);
    }
  }
  if (found) *found = seen.size();
  return result;
}

}  // namespace g2t::runtime::detail
