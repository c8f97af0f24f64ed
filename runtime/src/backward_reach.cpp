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
    for (const uint32_t* it = set.intoBegin(v.heading, v.alpha); it != set.intoEnd(v.heading, v.alpha); ++it) {
      const uint32_t m = *it;
      const int from = set.startIndexOf(m);
      const LatticeState p{v.x - motions[m].dx, v.y - motions[m].dy, static_cast<int16_t>(from / alphas),
                           static_cast<int16_t>(from % alphas)};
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
