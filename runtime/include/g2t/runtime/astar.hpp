#pragma once
/// @file astar.hpp
/// A* over the state lattice (paper Section III). Cost of a plan = sum of primitive costs (m) +
/// direction_switch_cost between consecutive primitives of opposite direction. Because that switch cost
/// depends on the previous primitive, the search state is (lattice state, direction of the last
/// primitive: none / forward / backward); the start has none, so its first primitive pays no switch
/// cost. Searching over lattice states alone would merge states with different futures and lose
/// optimality. The goal is reached by any direction.
///
/// Resolution optimal: with an admissible heuristic the returned cost is the optimum over the lattice
/// (states whose cost improves after expansion are re-opened, so an admissible but inconsistent
/// heuristic such as the look-up table is still exact). Edges are only collision-checked when they could
/// matter: in eager mode when they would improve their end state, in lazy mode (default, below) when
/// their candidate is popped ("evaluated edges" counts the checks actually done).
///
/// Lazy edge evaluation (default, setLazy): instead of collision-checking every improving edge when its
/// parent is expanded, the edge is pushed unchecked as a candidate (f, g, child, parent, motion) and
/// checked only when it is popped; a blocked candidate is dropped and the child stays reachable through
/// its other candidates (all candidates cheaper than the child's verified cost are kept, so none is
/// lost). Popping the goal through a checked edge is still optimal: every heap entry's f lower-bounds
/// every solution through it, and blocked edges only remove solutions. With an informed heuristic most
/// pushed candidates never pop, so checks drop from ~motions per expansion to ~1. Cost: one heap entry
/// (32 B) per improving candidate instead of per improved state. "evaluated_edges" counts checks done.
///
/// A heuristic value of +infinity is a proof that the goal is unreachable from that state (e.g. the
/// obstacle-distance bound in a closed-off region): such states are not stored, and a start with +inf
/// gives kNoPath at once.
///
/// Data layout: nodes in one vector (no per-node allocation), StateMap from the packed 64-bit key to
/// the node, binary heap of (f, g, node) with lazy deletion (stale entries skipped on pop). Buffers are
/// kept between calls to search(); one AStarSearch is therefore not thread-safe - use one per thread.

#include <chrono>
#include <cstdint>
#include <vector>

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/heuristic.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/runtime/state_map.hpp"

namespace g2t::runtime {

enum class PlanStatus : int {
  kFound = 0,         ///< an optimal plan was found
  kNoPath = 1,        ///< the reachable lattice was exhausted without reaching the goal
  kInvalidStart = 2,  ///< the start's footprint is in collision or outside the map
  kInvalidGoal = 3,   ///< the goal's footprint is in collision or outside the map
  kLimitReached = 4,  ///< max_expansions, max_time_s or max_states hit first
};
const char* toString(PlanStatus s);

/// Search budgets. Defaults are generous against the paper's scenarios (a few hundred expansions with
/// a heuristic table) so that they only stop runaway searches: a real-time caller should set
/// max_time_s to its cycle budget.
struct SearchLimits {
  /// Expanded states. 2e6 is ~100x a hard Euclidean-heuristic search on a 100 m map; more rarely pays.
  std::size_t max_expansions = 2'000'000;
  /// Wall time, s (checked every 64 expansions). 5 s: far above any plan the caller can still use.
  double max_time_s = 5.0;
  /// Stored search states, the memory bound: ~40 B per node + ~32 B of hash slots + heap entries (lazy
  /// mode: one entry per pushed candidate (32 B), up to ~motions per expansion), so 8e6 states is
  /// ~0.6 GB plus the heap at worst; max_expansions bounds the lazy heap (~motions x 32 B each).
  /// Lower it on small machines.
  std::size_t max_states = 8'000'000;
};

/// What one search did.
struct SearchStats {
  std::size_t expanded = 0;         ///< states popped and expanded
  std::size_t evaluated_edges = 0;  ///< edges collision-checked
  std::size_t generated = 0;        ///< search states created
  std::size_t reopened = 0;         ///< closed states whose cost improved (0 for a consistent heuristic)
  double time_s = 0.0;              ///< wall time of the search
};

/// One primitive of a plan: motion index into PrimitiveSet::motions() and the state it starts from.
struct SearchStep {
  uint32_t motion = 0;
  LatticeState from;
};

struct SearchResult {
  PlanStatus status = PlanStatus::kNoPath;
  double cost = 0.0;              ///< m of weighted trailer path incl. switch costs; only when found
  std::vector<SearchStep> steps;  ///< in driving order; only when found
  SearchStats stats;
};

/// Direction of the last primitive in a search state: 0 none (start), 1 forward, 2 backward.
inline uint64_t packSearchState(const LatticeState& s, unsigned last_direction) {
  return (static_cast<uint64_t>(static_cast<uint32_t>(s.x + (1 << 23)) & 0xFFFFFFu) << 40) |
         (static_cast<uint64_t>(static_cast<uint32_t>(s.y + (1 << 23)) & 0xFFFFFFu) << 16) |
         (static_cast<uint64_t>(s.heading & 0xFF) << 8) | (static_cast<uint64_t>(s.alpha & 0x3F) << 2) |
         (last_direction & 0x3u);
}

class AStarSearch {
 public:
  /// The set and heuristic must outlive the search. Throws std::invalid_argument if the lattice does not
  /// fit the 64-bit key (more than 256 headings or 64 alpha_e values) or a limit is zero.
  AStarSearch(const PrimitiveSet& set, const Heuristic& heuristic, const SearchLimits& limits = {});

  /// Plans from start to goal (lattice states; heading/alpha out of range throw std::invalid_argument).
  SearchResult search(const CollisionChecker& checker, const LatticeState& start, const LatticeState& goal);

  const SearchLimits& limits() const { return limits_; }
  /// Lazy (default) or eager edge evaluation; both return the same optimal cost.
  void setLazy(bool lazy) { lazy_ = lazy; }
  bool lazy() const { return lazy_; }
  void setLimits(const SearchLimits& limits);

 private:
  struct Node {
    LatticeState s;
    double g;
    double h;
    uint32_t parent;
    uint32_t motion;
    uint8_t dir;
    bool closed;
  };
  struct HeapEntry {
    double f;
    double g;
    uint32_t node;
  };
  struct LazyEntry {
    double f;
    double g;
    uint32_t node;    // child
    uint32_t parent;  // StateMap::kNone for the start
    uint32_t motion;
  };
  SearchResult searchLazy(const CollisionChecker& checker, const LatticeState& start, const LatticeState& goal);
  /// Sets res.cost and res.steps (driving order) from the parents of `node`, the goal node.
  void tracePath(uint32_t node, SearchResult& res) const;
  /// True when max_expansions or max_time_s (checked every 64 expansions) is spent.
  bool budgetSpent(const SearchStats& stats, std::chrono::steady_clock::time_point t0) const;

  const PrimitiveSet* set_;
  const Heuristic* heuristic_;
  SearchLimits limits_;
  double switch_cost_;
  std::vector<Node> nodes_;
  std::vector<HeapEntry> heap_;
  std::vector<LazyEntry> lazy_heap_;
  StateMap map_;
  bool lazy_ = true;
};

}  // namespace g2t::runtime
