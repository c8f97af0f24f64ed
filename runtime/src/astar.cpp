#include "g2t/runtime/astar.hpp"

#include "float_bounds.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace g2t::runtime {

const char* toString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kFound: return "found";
    case PlanStatus::kNoPath: return "no_path";
    case PlanStatus::kInvalidStart: return "invalid_start";
    case PlanStatus::kInvalidGoal: return "invalid_goal";
    case PlanStatus::kLimitReached: return "limit_reached";
  }
  return "unknown";
}

namespace {

// Min-heap on f; among equal f prefer the larger g (deeper, closer to the goal).
struct Later {
  template <typename E>
  bool operator()(const E& a, const E& b) const {
    return a.f > b.f || (a.f == b.f && a.g < b.g);
  }
};

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();


void checkState(const PrimitiveSet& set, const LatticeState& s, const char* which) {
  if (s.heading < 0 || s.heading >= set.headingCount() || s.alpha < 0 || s.alpha >= set.alphaCount() ||
      std::abs(s.x) > kMaxGridIndex || std::abs(s.y) > kMaxGridIndex) {
    throw std::invalid_argument(std::string("A*: ") + which + " state (" + std::to_string(s.x) + ", " +
                                std::to_string(s.y) + ", heading " + std::to_string(s.heading) + ", alpha " +
                                std::to_string(s.alpha) + ") is outside the lattice");
  }
}

}  // namespace

AStarSearch::AStarSearch(const PrimitiveSet& set, const Heuristic& heuristic, const SearchLimits& limits)
    : set_(&set), heuristic_(&heuristic), switch_cost_(set.library().cost.direction_switch_cost) {
  if (set.headingCount() > 256 || set.alphaCount() > 64) {
    throw std::invalid_argument("A*: " + std::to_string(set.headingCount()) + " headings x " +
                                std::to_string(set.alphaCount()) +
                                " alpha_e do not fit the packed state key (at most 256 x 64)");
  }
  setLimits(limits);
  for (int h = 0; h < set.headingCount(); ++h) {
    for (int a = 0; a < set.alphaCount(); ++a) {
      block_size_ = std::max(block_size_, set.motionsEnd(h, a) - set.motionsBegin(h, a));
    }
  }
  block_size_ = std::max<uint32_t>(block_size_, 1);
}

void AStarSearch::setLimits(const SearchLimits& limits) {
  if (limits.max_expansions == 0 || limits.max_states == 0 || !(limits.max_time_s > 0.0)) {
    throw std::invalid_argument("A*: limits must be positive (max_expansions " +
                                std::to_string(limits.max_expansions) + ", max_states " +
                                std::to_string(limits.max_states) + ", max_time_s " +
                                std::to_string(limits.max_time_s) + ")");
  }
  if (!(limits.expansion_cache_mb >= 0.0 && limits.expansion_cache_mb <= 65536.0)) {
    throw std::invalid_argument("A*: expansion_cache_mb = " + std::to_string(limits.expansion_cache_mb) +
                                " must be in [0, 65536]");
  }
  limits_ = limits;
  max_cache_floats_ = static_cast<std::size_t>(limits.expansion_cache_mb * (1024.0 * 1024.0 / sizeof(float)));
}

void AStarSearch::tracePath(uint32_t node, SearchResult& res) const {
  res.cost = nodes_[node].g;
  for (uint32_t n = node; nodes_[n].parent != StateMap::kNone; n = nodes_[n].parent) {
    res.steps.push_back({nodes_[n].motion, nodes_[nodes_[n].parent].s});
  }
  std::reverse(res.steps.begin(), res.steps.end());
}

bool AStarSearch::budgetSpent(const SearchStats& stats, std::chrono::steady_clock::time_point t0) const {
  if (stats.expanded >= limits_.max_expansions) return true;
  return (stats.expanded & 63u) == 0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > time_budget_s_;
}

SearchResult AStarSearch::search(const CollisionChecker& checker, const LatticeState& start,
                                 const LatticeState& goal) {
  return search(checker, start, goal, limits_.max_time_s);
}

SearchResult AStarSearch::search(const CollisionChecker& checker, const LatticeState& start, const LatticeState& goal,
                                 double time_budget_s) {
  const auto t0 = std::chrono::steady_clock::now();
  time_budget_s_ = std::min(time_budget_s, limits_.max_time_s);
  SearchResult res;
  checkState(*set_, start, "start");
  checkState(*set_, goal, "goal");
  if (!checker.stateFree(start)) {
    res.status = PlanStatus::kInvalidStart;
  } else if (!checker.stateFree(goal)) {
    res.status = PlanStatus::kInvalidGoal;
  } else {
    res.status = lazy_ ? searchLazy(checker, start, goal, t0, res) : searchEager(checker, start, goal, t0, res);
  }
  res.stats.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

PlanStatus AStarSearch::searchEager(const CollisionChecker& checker, const LatticeState& start,
                                    const LatticeState& goal, std::chrono::steady_clock::time_point t0,
                                    SearchResult& res) {
  nodes_.clear();
  heap_.clear();
  const std::size_t expect = std::min<std::size_t>(limits_.max_states, 1 << 16);
  nodes_.reserve(expect);
  heap_.reserve(expect);
  map_.reset(expect);

  const std::vector<Motion>& motions = set_->motions();
  const double h0 = heuristic_->estimate(start, goal);
  if (!std::isfinite(h0)) return PlanStatus::kNoPath;  // a lower bound of +inf: unreachable
  nodes_.push_back({start, 0.0, h0, StateMap::kNone, 0, 0, StateMap::kNone, 0, false});
  map_.insert(packSearchState(start, 0), 0);
  heap_.push_back({h0, 0.0, 0});
  res.stats.generated = 1;
  const Later later;

  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const HeapEntry top = heap_.back();
    heap_.pop_back();
    Node& cur = nodes_[top.node];
    if (cur.closed || top.g != cur.g) continue;  // stale entry (lazy deletion)
    if (cur.s == goal) {
      tracePath(top.node, res);
      return PlanStatus::kFound;
    }
    if (budgetSpent(res.stats, t0)) return PlanStatus::kLimitReached;
    cur.closed = true;
    ++res.stats.expanded;
    const LatticeState s = cur.s;  // `cur` is invalidated when nodes_ grows
    const double g = cur.g;
    const uint8_t dir = cur.dir;
    const uint32_t m_end = set_->motionsEnd(s.heading, s.alpha);
    for (uint32_t m = set_->motionsBegin(s.heading, s.alpha); m < m_end; ++m) {
      const Motion& mo = motions[m];
      const uint8_t nd = mo.direction > 0 ? 1 : 2;
      const double g2 = g + mo.cost + ((dir != 0 && dir != nd) ? switch_cost_ : 0.0);
      const LatticeState ns{s.x + mo.dx, s.y + mo.dy, mo.end_heading, mo.end_alpha};
      const uint64_t key = packSearchState(ns, nd);
      const uint32_t j = map_.find(key);
      if (j != StateMap::kNone && nodes_[j].g <= g2) continue;
      ++res.stats.evaluated_edges;
      if (!checker.motionFree(s, m)) continue;
      if (j == StateMap::kNone) {
        if (nodes_.size() >= limits_.max_states) return PlanStatus::kLimitReached;
        const double h = heuristic_->estimateAfter(ns, nd, goal);
        if (!std::isfinite(h)) continue;  // provably cannot reach the goal (e.g. obstacle-distance bound)
        const uint32_t id = static_cast<uint32_t>(nodes_.size());
        nodes_.push_back({ns, g2, h, top.node, m, 0, StateMap::kNone, nd, false});
        map_.insert(key, id);
        heap_.push_back({g2 + h, g2, id});
        ++res.stats.generated;
      } else {
        Node& n = nodes_[j];
        if (n.closed) {
          n.closed = false;
          ++res.stats.reopened;
        }
        n.g = g2;
        n.parent = top.node;
        n.motion = m;
        heap_.push_back({g2 + n.h, g2, j});
      }
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
  }
  return PlanStatus::kNoPath;
}

PlanStatus AStarSearch::searchLazy(const CollisionChecker& checker, const LatticeState& start,
                                   const LatticeState& goal, std::chrono::steady_clock::time_point t0,
                                   SearchResult& res) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  nodes_.clear();
  lazy_heap_.clear();
  fcache_.clear();
  free_blocks_.clear();
  const std::size_t expect = std::min<std::size_t>(limits_.max_states, 1 << 12);
  nodes_.reserve(expect);
  lazy_heap_.reserve(16 * expect);
  map_.reset(expect);

  const std::vector<Motion>& motions = set_->motions();
  const double h0 = heuristic_->estimate(start, goal);
  if (!std::isfinite(h0)) return PlanStatus::kNoPath;
  // Nodes exist only for states some candidate into them has popped; g is the best *verified* cost.
  nodes_.push_back({start, kInf, h0, StateMap::kNone, 0, 0, StateMap::kNone, 0, false});
  map_.insert(packSearchState(start, 0), 0);
  lazy_heap_.push_back({h0, 0.0, 0, kStart, 0});
  res.stats.generated = 1;
  const Later later;

  // Partial expansion of node n (at its current g and epoch): pushes the candidates (n, motion) whose f
  // lies in (lo, hi] and, if some motion's f exceeds hi, one token keyed by the smallest such f. The first
  // pass (lo = -inf) stores every motion's f, rounded down to float, in the node's cache block; later
  // passes decide on those values and evaluate the heuristic only for the motions they push. A node
  // without a block (cache full) decides on freshly computed exact values in every pass.
  auto expand = [&](uint32_t n, double lo, double hi) {
    const LatticeState s = nodes_[n].s;
    const double g = nodes_[n].g;
    const uint8_t dir = nodes_[n].dir;
    const bool first = lo == -kInf;
    uint32_t blk = nodes_[n].cache;
    if (first && blk == StateMap::kNone) {
      if (!free_blocks_.empty()) {
        blk = free_blocks_.back();
        free_blocks_.pop_back();
      } else if (fcache_.size() + block_size_ <= max_cache_floats_) {
        blk = static_cast<uint32_t>(fcache_.size() / block_size_);
        fcache_.resize(fcache_.size() + block_size_);
      }
      nodes_[n].cache = blk;
    }
    float* fc = blk != StateMap::kNone ? fcache_.data() + static_cast<std::size_t>(blk) * block_size_ : nullptr;
    double next = kInf;
    const uint32_t m_begin = set_->motionsBegin(s.heading, s.alpha), m_end = set_->motionsEnd(s.heading, s.alpha);
    for (uint32_t m = m_begin; m < m_end; ++m) {
      const Motion& mo = motions[m];
      const uint8_t nd = mo.direction > 0 ? 1 : 2;
      const double g2 = g + mo.cost + ((dir != 0 && dir != nd) ? switch_cost_ : 0.0);
      const LatticeState ns{s.x + mo.dx, s.y + mo.dy, mo.end_heading, mo.end_alpha};
      double f = kNaN, v;  // v: the value this node's passes decide on
      if (first || !fc) {
        f = g2 + heuristic_->estimateAfter(ns, nd, goal);
        v = f;
        if (fc) v = fc[m - m_begin] = detail::floatDown(f);  // never above the exact f
      } else {
        v = fc[m - m_begin];
      }
      if (!(v > lo)) continue;  // pushed by an earlier pass (or +inf: provably no way to the goal)
      if (v > hi) {             // deferred to the token
        next = std::min(next, v);
        continue;
      }
      if (std::isnan(f)) f = g2 + heuristic_->estimateAfter(ns, nd, goal);
      lazy_heap_.push_back({f, g2, n, m, 0});
      std::push_heap(lazy_heap_.begin(), lazy_heap_.end(), later);
    }
    if (std::isfinite(next)) {
      lazy_heap_.push_back({next, hi, n, kToken, nodes_[n].epoch});  // g holds the threshold covered
      std::push_heap(lazy_heap_.begin(), lazy_heap_.end(), later);
    } else if (blk != StateMap::kNone) {
      free_blocks_.push_back(blk);  // nothing deferred: the values are not needed again
      nodes_[n].cache = StateMap::kNone;
    }
  };

  while (!lazy_heap_.empty()) {
    std::pop_heap(lazy_heap_.begin(), lazy_heap_.end(), later);
    const LazyEntry top = lazy_heap_.back();
    lazy_heap_.pop_back();
    if (top.motion == kToken) {
      if (nodes_[top.node].epoch != top.epoch) continue;  // the node was re-expanded since: stale
      ++res.stats.rescans;
      expand(top.node, top.g, top.f);
      continue;
    }
    uint32_t j = 0;  // the state the candidate reaches
    if (top.motion != kStart) {
      const LatticeState p = nodes_[top.node].s;
      const Motion& mo = motions[top.motion];
      const uint8_t nd = mo.direction > 0 ? 1 : 2;
      const LatticeState ns{p.x + mo.dx, p.y + mo.dy, mo.end_heading, mo.end_alpha};
      const uint64_t key = packSearchState(ns, nd);
      j = map_.find(key);
      if (j != StateMap::kNone && !(top.g < nodes_[j].g)) continue;  // reached at no more than this already
      ++res.stats.evaluated_edges;
      if (!checker.motionFree(p, top.motion)) continue;  // blocked: drop the candidate
      if (j == StateMap::kNone) {
        if (nodes_.size() >= limits_.max_states) return PlanStatus::kLimitReached;
        j = static_cast<uint32_t>(nodes_.size());
        nodes_.push_back({ns, kInf, top.f - top.g, StateMap::kNone, 0, 0, StateMap::kNone, nd, false});
        map_.insert(key, j);
        ++res.stats.generated;
      }
    }
    Node& cur = nodes_[j];
    if (cur.closed) ++res.stats.reopened;
    cur.g = top.g;
    cur.parent = top.motion == kStart ? StateMap::kNone : top.node;
    cur.motion = top.motion == kStart ? 0 : top.motion;
    ++cur.epoch;  // invalidates tokens of earlier expansions at a worse g
    if (cur.s == goal) {
      tracePath(j, res);
      return PlanStatus::kFound;
    }
    if (budgetSpent(res.stats, t0)) return PlanStatus::kLimitReached;
    cur.closed = true;
    ++res.stats.expanded;
    expand(j, -kInf, top.f);
  }
  return PlanStatus::kNoPath;
}

}  // namespace g2t::runtime
