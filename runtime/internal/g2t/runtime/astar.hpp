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
/// parent is expanded, the edge is pushed unchecked as a candidate (f, g, parent, motion) and checked only
/// when it is popped; a blocked candidate is dropped and the child stays reachable through its other
/// candidates. Popping the goal through a checked edge is still optimal: every heap entry's f
/// lower-bounds every solution through it, and blocked edges only remove solutions. A candidate names
/// its child only implicitly (parent state + motion): the child's search node is looked up - or created
/// - when the candidate pops, so pushing costs no hash look-up and nodes exist only for states actually
/// reached (measured on the paper scenarios: the look-ups' cache misses at push time were ~60 % of the
/// search time). The price: a candidate is pushed even if its child is already reached more cheaply;
/// it is skipped when it pops. "evaluated_edges" counts the collision checks done.
///
/// Partial expansion (lazy mode; Felner et al.'s PEA*): an expansion popped at key F pushes only the
/// candidates with f <= F and one token keyed by the smallest f of the rest; when the token pops
/// (key F'), the node's motions with f in (F, F'] are pushed, and so on. A token's key lower-bounds
/// every candidate it stands for, so the pop order and the optimality argument are those of plain A*;
/// with an informed heuristic almost every child has f > F and never becomes a heap entry. The first
/// pass keeps the children's f (rounded down to float) in a cache block of the node, so a rescan costs
/// one comparison per motion and a heuristic evaluation only for the motions it pushes
/// (SearchLimits::expansion_cache_mb bounds that memory). A node improved after its expansion gets a
/// new epoch, which voids its older tokens ("rescans" counts tokens taken up).
///
/// A heuristic value of +infinity is a proof that the goal is unreachable from that state (e.g. the
/// obstacle-distance bound in a closed-off region): no candidate into such a state is pushed, and a start
/// with +inf gives kNoPath at once.
///
/// Data layout: nodes in one vector (no per-node allocation), StateMap from the packed 64-bit key to
/// the node, binary heap with lazy deletion (stale entries skipped on pop). Buffers are kept between
/// calls to search(); one AStarSearch is therefore not thread-safe - use one per thread.

#include <chrono>
#include <cstdint>
#include <vector>

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/heuristic.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/plan_status.hpp"
#include "g2t/runtime/planner_options.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/runtime/state_map.hpp"

namespace g2t::runtime {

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
  /// Same, with the wall-time budget min(time_budget_s, max_time_s) (the planner passes what its
  /// preparation left of max_time_s); a budget <= 0 returns kLimitReached at the first time check.
  SearchResult search(const CollisionChecker& checker, const LatticeState& start, const LatticeState& goal,
                      double time_budget_s);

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
    uint32_t epoch;  // lazy mode: number of times the node was accepted (token validity)
    uint32_t cache;  // lazy mode: its block of cached child f values, StateMap::kNone if none
    uint8_t dir;
    bool closed;
  };
  struct HeapEntry {
    double f;
    double g;
    uint32_t node;
  };
  /// A heap entry of the lazy search: a candidate edge (node = parent, motion) at cost g - the child is
  /// derived from them when it pops -, the start (motion == kStart, node = the start), or a token
  /// (motion == kToken): the rest of a partial expansion of `node`, its motions with f in (g, f], valid
  /// while the node's epoch is `epoch`.
  struct LazyEntry {
    double f;
    double g;
    uint32_t node;
    uint32_t motion;
    uint32_t epoch;
  };
  static constexpr uint32_t kToken = ~uint32_t{0};
  static constexpr uint32_t kStart = ~uint32_t{0} - 1;
  /// The two loops behind search(), after it has validated start and goal: fill res (path, stats but
  /// the time) and return the status.
  PlanStatus searchEager(const CollisionChecker& checker, const LatticeState& start, const LatticeState& goal,
                         std::chrono::steady_clock::time_point t0, SearchResult& res);
  PlanStatus searchLazy(const CollisionChecker& checker, const LatticeState& start, const LatticeState& goal,
                        std::chrono::steady_clock::time_point t0, SearchResult& res);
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
  uint32_t block_size_ = 0;            // most motions of any (heading, alpha)
  std::size_t max_cache_floats_ = 0;   // from limits_.expansion_cache_mb
  std::vector<float> fcache_;          // blocks of block_size_ child f values (partial expansion)
  std::vector<uint32_t> free_blocks_;
  StateMap map_;
  bool lazy_ = true;
  double time_budget_s_ = 0.0;  // of the current search
};

}  // namespace g2t::runtime
