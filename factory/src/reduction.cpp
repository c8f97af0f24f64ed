// reducePrimitives(): the Section IV-B reduction (see reduction.hpp for the order and the guarantee).
#include "g2t/factory/reduction.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <queue>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "g2t/model/lattice.hpp"
#include "g2t/model/thread_count.hpp"
#include "symmetry_closure.hpp"
#include "workspace_pool.hpp"

namespace g2t::factory {
namespace {

using schema::Direction;
using schema::Library;
using schema::Primitive;

// Relative slack on the bound m * c(p): equal-cost combinations summed in a different order must count.
constexpr double kBoundSlack = 1e-9;
using Key = detail::TransitionKey;  // sh, sa, eh, ea, dx, dy, dir
Key keyOf(const Primitive& p) { return detail::transitionKeyOf(p); }

struct Motion {  // one transition as the search sees it
  int32_t dx, dy;
  int16_t end_heading, end_alpha;
  int8_t dir;        // +1 / -1
  double cost;
  int32_t trans;     // index into the transition list
  int32_t orbit;     // its D4 orbit
  // cost + switch cost (after the list's last direction) - straight-line bound of the displacement: the
  // straight-line h is 1-Lipschitz, so f(child) >= f(here) + slack; lists sorted by it stop early.
  double slack;
};

// std::hypot of integer offsets (|a|, |b|) < kHypotTable, tabulated: the same values bit for bit (glibc's
// hypot is not sqrt(a^2 + b^2) in the last bit, and the search's order depends on those bits), 20x cheaper.
constexpr int kHypotTable = 512;
// Orbits decided per speculative batch (fixed, so the work done does not depend on the thread count).
constexpr std::size_t kBatch = 8;

// Admissible lower bound on the primitive costs of a path (no switch costs) from its net displacement E
// (m) and net heading change Theta (rad, wrapped to [0, pi]), valid for every subset of the primitives it
// was built from: sum c_p >= sum (a E_p + b Theta_p) >= a E + b Theta for every (a, b) >= 0 with
// a E_p + b Theta_p <= c_p for all p (triangle inequality on the displacements and on the wrapped heading
// changes). The best such (a, b) for any (E, Theta) is a vertex of that polygon: its vertices are the
// edges of the upper-right convex hull of the points (E_p / c_p, Theta_p / c_p), usually a handful.
class LinearBound {
 public:
  LinearBound() = default;
  // E_p, Theta_p, c_p of the primitives the bound must hold for (none = no path: infinite bound).
  LinearBound(const std::vector<double>& e, const std::vector<double>& th, const std::vector<double>& c) {
    if (c.empty()) {
      empty_ = true;
      return;
    }
    std::vector<std::pair<double, double>> pts;
    for (std::size_t i = 0; i < c.size(); ++i) pts.emplace_back(e[i] / c[i], th[i] / c[i]);
    std::sort(pts.begin(), pts.end());
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    // Upper hull, left to right (monotone chain), then its part from the highest to the rightmost point.
    std::vector<std::pair<double, double>> hull;
    for (const auto& q : pts) {
      while (hull.size() >= 2) {
        const auto& o = hull[hull.size() - 2];
        const auto& p = hull.back();
        const double cross = (p.first - o.first) * (q.second - o.second) - (p.second - o.second) * (q.first - o.first);
        if (cross < 0) break;  // right turn: keep
        hull.pop_back();
      }
      hull.push_back(q);
    }
    std::size_t top = 0;
    for (std::size_t i = 1; i < hull.size(); ++i) {
      if (hull[i].second >= hull[top].second) top = i;
    }
    std::vector<std::pair<double, double>> cand;
    if (hull[top].second > 0) cand.emplace_back(0.0, 1.0 / hull[top].second);
    if (hull.back().first > 0) cand.emplace_back(1.0 / hull.back().first, 0.0);
    for (std::size_t i = top; i + 1 < hull.size(); ++i) {
      const auto [u1, v1] = hull[i];
      const auto [u2, v2] = hull[i + 1];
      const double det = u1 * v2 - u2 * v1;
      if (!(det < 0)) continue;
      cand.emplace_back((v2 - v1) / det, (u1 - u2) / det);
    }
    // Make every candidate feasible whatever the rounding above, with a margin.
    for (auto [a, b] : cand) {
      if (!(a >= 0 && b >= 0 && std::isfinite(a) && std::isfinite(b))) continue;
      double scale = 1.0;
      for (std::size_t i = 0; i < c.size(); ++i) {
        const double den = a * e[i] + b * th[i];
        if (den > c[i]) scale = std::min(scale, c[i] / den);
      }
      ab_.emplace_back(a * scale * (1.0 - 1e-9), b * scale * (1.0 - 1e-9));
    }
  }
  // Whether the bound exceeds t (stops at the first vertex that shows it).
  bool exceeds(double e, double th, double t) const {
    if (empty_) return true;
    for (const auto& [a, b] : ab_) {
      if (a * e + b * th > t) return true;
    }
    return t < 0.0;
  }

 private:
  bool empty_ = false;
  std::vector<std::pair<double, double>> ab_;
};

// The A* search of step 3. Order: f = g + h with h the straight-line distance to p's end times
// min(1, backward_factor) (admissible and consistent), ties broken by the packed state; states pruned
// when f exceeds the bound. On top of that, a state is dropped when g plus a second admissible estimate
// h2 (LinearBound on displacement and heading change, plus the direction switches the rest of the path
// must make) exceeds the bound: such a state lies on no path to the goal within the bound, so it can
// never be the parent of a state on the returned path nor change the order in which those states are
// expanded - the returned sequence is exactly the one of the search without h2, only found with fewer
// expansions. Visited states live in an open-addressing table (generation-stamped, never cleared).
class BoundedSearch {
 public:
  BoundedSearch(const Library& lib, const std::vector<std::vector<Motion>>& by_last,
                const std::vector<double>& hypot_table, const LinearBound& lb_fwd, const LinearBound& lb_bwd,
                const LinearBound& lb_all)
      : by_last_(by_last),
        A_(lib.lattice.alphaCount()),
        switch_(lib.cost.direction_switch_cost),
        per_metre_(1.0 / (lib.lattice.resolution_m * std::min(1.0, lib.cost.backward_factor))),
        res_(lib.lattice.resolution_m),
        angles_(lib.lattice.heading_angles),
        hypot_(hypot_table),
        lb_fwd_(lb_fwd),
        lb_bwd_(lb_bwd),
        lb_all_(lb_all) {
    resize(1 << 12);
  }
  BoundedSearch(const BoundedSearch& o)
      : by_last_(o.by_last_), A_(o.A_), switch_(o.switch_), per_metre_(o.per_metre_), res_(o.res_),
        angles_(o.angles_), hypot_(o.hypot_), lb_fwd_(o.lb_fwd_), lb_bwd_(o.lb_bwd_), lb_all_(o.lb_all_) {
    resize(1 << 12);
  }

  // Cheapest sequence (transition indices) from (0, 0, sh, sa) leaving with `dir` to (dx, dy, eh, ea)
  // arriving with `dir`, using transitions whose orbit is neither flagged in `absent` nor `own`, of
  // cost <= bound. Returns false if there is none.
  // Speculation: if `batch_pos` is given, orbits with 0 <= batch_pos[o] < my_pos may yet be removed;
  // every such orbit whose transition actually changed the search (stored or improved a state) is listed
  // in `touched`. If none of those is removed, the run is exactly the one without them.
  bool run(int sh, int sa, int dx, int dy, int eh, int ea, int dir, double bound, const std::vector<char>& absent,
           int32_t own, const int32_t* batch_pos, int32_t my_pos, std::vector<int32_t>& touched,
           std::vector<int32_t>& seq) {
    nodes_.clear();
    if (++stamp_ == 0) {  // wrapped: really clear once
      std::fill(slots_.begin(), slots_.end(), Slot{0, 0});
      stamp_ = 1;
    }
    const int dbit = dir > 0 ? 1 : 0;
    const uint64_t seed = pack(0, 0, sh, sa, dbit), goal = pack(dx, dy, eh, ea, dbit);
    if (goal == seed) return false;
    // h2 pieces: heading change to the goal per heading; bounds for paths that stay in `dir` and for
    // paths that use the other direction too (>= 1 switch back into `dir`, >= 2 if already in `dir`).
    theta_.resize(angles_.size());
    for (std::size_t k = 0; k < angles_.size(); ++k) {
      theta_[k] = std::abs(std::remainder(angles_[eh] - angles_[k], 2.0 * M_PI));
    }
    absent_.assign(absent.begin(), absent.end());
    if (own >= 0) absent_[own] = 1;
    const LinearBound& lb_same = dir > 0 ? lb_fwd_ : lb_bwd_;
    const double slack_margin = 1e-9 * (1.0 + bound);
    const double sw_same = switch_ * (1.0 - 1e-9), sw_mixed_same = 2.0 * switch_ * (1.0 - 1e-9);
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    insert(seed, 0.0, kNone, -1);
    open.push({hypotOf(dx, dy) / per_metre_ * (1.0 - 1e-12), seed, 0.0, 0});
    while (!open.empty()) {
      const Entry top = open.top();
      open.pop();
      const uint64_t s = top.state;
      const double g = top.g;
      if (g > nodes_[top.node].g) continue;
      ++expanded_;
      if (s == goal) {
        seq.clear();
        for (uint32_t v = top.node; nodes_[v].parent != kNone; v = nodes_[v].parent) seq.push_back(nodes_[v].via);
        std::reverse(seq.begin(), seq.end());
        return true;
      }
      int x, y, hh, aa, db;
      unpack(s, x, y, hh, aa, db);
      const int last = db ? 1 : -1;
      const double reach = bound - top.f + slack_margin;
      const bool at_seed = s == seed;
      for (const Motion& mo : by_last_[(hh * A_ + aa) * 2 + db]) {
        if (mo.slack > reach) break;
        if (absent_[mo.orbit]) continue;
        if (at_seed && mo.dir != dir) continue;  // the replacement starts with p's direction
        const int nx = x + mo.dx, ny = y + mo.dy;
        const double ng = g + mo.cost + (mo.dir != last ? switch_ : 0.0);
        const double dist = hypotOf(dx - nx, dy - ny);
        const double nf = ng + dist / per_metre_ * (1.0 - 1e-12);
        if (nf > bound) continue;
        {  // h2 = min(h_same, h_mixed); drop the state if g + h2 > bound
          const double e = dist * res_, th = theta_[mo.end_heading];
          const bool in_dir = mo.dir == dir;
          const double room = bound - ng;  // g + h > bound  <=>  h > room
          if (lb_all_.exceeds(e, th, room - (in_dir ? sw_mixed_same : sw_same)) &&
              lb_same.exceeds(e, th, room - (in_dir ? 0.0 : sw_same))) {
            continue;
          }
        }
        const uint64_t t = pack(nx, ny, mo.end_heading, mo.end_alpha, mo.dir > 0 ? 1 : 0);
        const uint32_t parent = top.node;
        if (batch_pos) {
          const int32_t bp = batch_pos[mo.orbit];
          if (bp >= 0 && bp < my_pos) {
            const uint32_t* r = peek(t);
            if (!r || nodes_[*r].g > ng) touched.push_back(mo.orbit);
          }
        }
        uint32_t& ref = find(t);
        if (ref == kNone) {
          ref = static_cast<uint32_t>(nodes_.size());
          const uint32_t id = ref;  // insert() may rehash and invalidate `ref`
          insert(t, ng, parent, mo.trans);
          open.push({nf, t, ng, id});
        } else {
          Node& nd = nodes_[ref];
          if (nd.g <= ng) continue;
          nd.g = ng;
          nd.parent = parent;
          nd.via = mo.trans;
          open.push({nf, t, ng, ref});
        }
      }
    }
    return false;
  }

  std::size_t expanded_ = 0;  // states expanded over all runs

 private:
  static constexpr uint32_t kNone = 0xFFFFFFFFu;
  double hypotOf(int a, int b) const {
    const int ua = std::abs(a), ub = std::abs(b);
    return ua < kHypotTable && ub < kHypotTable ? hypot_[ua * kHypotTable + ub]
                                                : std::hypot(static_cast<double>(a), static_cast<double>(b));
  }
  struct Node {
    uint64_t key;
    double g;
    uint32_t parent;  // node index, kNone for the seed
    int32_t via;      // transition that reached it
  };
  struct Entry {  // ordered by (f, state, g) as a tuple; node only locates the state
    double f;
    uint64_t state;
    double g;
    uint32_t node;
    bool operator>(const Entry& o) const { return std::tie(f, state, g) > std::tie(o.f, o.state, o.g); }
  };
  struct Slot {
    uint32_t stamp, node;
  };
  static constexpr int kOff = 1 << 20;  // positions offset into 21 bits (|x|, |y| < 2^20 cells)
  static uint64_t pack(int x, int y, int h, int a, int dbit) {
    return (static_cast<uint64_t>(x + kOff) << 43) | (static_cast<uint64_t>(y + kOff) << 22) |
           (static_cast<uint64_t>(h) << 8) | (static_cast<uint64_t>(a) << 1) | static_cast<uint64_t>(dbit);
  }
  static void unpack(uint64_t s, int& x, int& y, int& h, int& a, int& dbit) {
    dbit = static_cast<int>(s & 1);
    a = static_cast<int>((s >> 1) & 0x7F);
    h = static_cast<int>((s >> 8) & 0x3FFF);
    y = static_cast<int>((s >> 22) & 0x1FFFFF) - kOff;
    x = static_cast<int>(s >> 43) - kOff;
  }
  std::size_t hashOf(uint64_t k) const { return static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> shift_); }
  // The node slot of `k` (kNone if absent: then the caller stores the new node's index in it).
  uint32_t& find(uint64_t k) {
    std::size_t i = hashOf(k);
    for (;; i = (i + 1) & mask_) {
      Slot& sl = slots_[i];
      if (sl.stamp != stamp_) {
        sl.stamp = stamp_;
        sl.node = kNone;
        return sl.node;
      }
      if (sl.node == kNone || nodes_[sl.node].key == k) return sl.node;
    }
  }
  const uint32_t* peek(uint64_t k) const {  // the node of `k` if stored, else nullptr
    for (std::size_t i = hashOf(k);; i = (i + 1) & mask_) {
      const Slot& sl = slots_[i];
      if (sl.stamp != stamp_ || sl.node == kNone) return nullptr;
      if (nodes_[sl.node].key == k) return &sl.node;
    }
  }
  void insert(uint64_t k, double g, uint32_t parent, int32_t via) {
    if (nodes_.empty()) {  // the seed: claim its slot
      find(k) = 0;
    }
    nodes_.push_back({k, g, parent, via});
    if (nodes_.size() * 2 > slots_.size()) {
      resize(slots_.size() * 2);
      for (uint32_t n = 0; n < nodes_.size(); ++n) find(nodes_[n].key) = n;
    }
  }
  void resize(std::size_t n) {
    slots_.assign(n, Slot{0, 0});
    stamp_ = 1;
    mask_ = n - 1;
    shift_ = 64;
    for (std::size_t v = n; v > 1; v >>= 1) --shift_;
  }

  const std::vector<std::vector<Motion>>& by_last_;  // per (heading * A + alpha) * 2 + last direction bit
  int A_;
  double switch_, per_metre_, res_;
  std::vector<double> angles_, theta_;
  std::vector<char> absent_;  // this run's: the caller's plus `own`
  const std::vector<double>& hypot_;
  const LinearBound &lb_fwd_, &lb_bwd_, &lb_all_;
  std::vector<Node> nodes_;
  std::vector<Slot> slots_;
  uint32_t stamp_ = 1;
  std::size_t mask_ = 0;
  int shift_ = 64;
};

struct Orbit {
  int32_t rep = -1;                 // transition index of the representative
  std::vector<int32_t> members;     // transition indices (rep first), unique
  std::vector<int8_t> sym_of;       // per member: a symmetry mapping rep onto it
  bool removed = false;
  std::vector<int32_t> replacement; // transition indices, for the representative
};

// The arguments checked (m, threads, the lattice, every primitive's indices and cost); clears the
// reduced_away flags and replacements.
void checkAndClear(Library& lib, double m, int threads) {
  if (!(std::isfinite(m) && m >= 1.0)) throw std::invalid_argument("reduction: m must be >= 1, got " + std::to_string(m));
  if (threads < 0) throw std::invalid_argument("reduction: threads must be >= 0");
  const auto& L = lib.lattice;
  const int H = L.headingCount(), A = L.alphaCount();
  if (H == 0 || A == 0 || H > 16383 || A > 127) {
    throw std::invalid_argument("reduction: the lattice needs 1..16383 headings and 1..127 alpha_e");
  }
  for (int a = 0; a < A; ++a) {
    if (std::abs(L.alpha_e[a] + L.alpha_e[A - 1 - a]) > 1e-9) {
      throw std::invalid_argument("reduction: alpha_e is not symmetric about zero; reflections cannot be applied");
    }
  }
  auto& P = lib.primitives;
  for (Primitive& p : P) {
    p.reduced_away = false;
    p.replaced_by.clear();
    if (std::abs(p.dx) >= (1 << 19) || std::abs(p.dy) >= (1 << 19)) {
      throw std::invalid_argument("reduction: a primitive's displacement exceeds 2^19 cells");
    }
    if (p.start_heading < 0 || p.start_heading >= H || p.end_heading < 0 || p.end_heading >= H || p.start_alpha < 0 ||
        p.start_alpha >= A || p.end_alpha < 0 || p.end_alpha >= A || !(std::isfinite(p.cost) && p.cost > 0)) {
      throw std::invalid_argument("reduction: a primitive has an out-of-range state index or a non-positive cost");
    }
  }

}

// Step 1: the distinct transitions (ascending keys) and the cheapest primitive of each; the others are
// duplicates.
struct Transitions {
  std::vector<int32_t> prim;  // transition -> its primitive
  std::vector<Key> key;       // ascending
  std::vector<std::pair<int32_t, int32_t>> duplicates;  // (primitive, transition)
};
Transitions collectTransitions(const std::vector<Primitive>& P) {
  Transitions tr;
  std::map<Key, std::vector<int32_t>> groups;
  for (std::size_t i = 0; i < P.size(); ++i) groups[keyOf(P[i])].push_back(static_cast<int32_t>(i));
  std::map<Key, int32_t> trans_of;
  for (auto& [k, ids] : groups) {
    std::sort(ids.begin(), ids.end(), [&](int32_t a, int32_t b) {
      const Primitive &pa = P[a], &pb = P[b];
      return std::tie(pa.cost, pa.level, pa.T, pa.length_m, a) < std::tie(pb.cost, pb.level, pb.T, pb.length_m, b);
    });
    const int32_t t = static_cast<int32_t>(tr.prim.size());
    trans_of[k] = t;
    tr.prim.push_back(ids[0]);
    tr.key.push_back(k);
    for (std::size_t j = 1; j < ids.size(); ++j) tr.duplicates.emplace_back(ids[j], t);
  }
  return tr;
}

// Step 2: the D4 images of every transition (the closure check) and the orbits, each represented by its
// first member from a canonical start.
struct Orbits {
  std::vector<int32_t> image;     // [t * 8 + s]: the image of transition t under symmetry s
  std::vector<int32_t> orbit_of;  // per transition
  std::vector<Orbit> list;
};
Orbits buildOrbits(const Transitions& tr, const std::vector<Primitive>& P, const schema::LatticeInfo& L) {
  const int H = L.headingCount(), A = L.alphaCount();
  const auto syms = model::gridSymmetries();
  const std::vector<int> hmap = model::headingSymmetryTable(L.headingSet());
  const std::size_t T = tr.prim.size();
  auto costOf = [&](int32_t t) { return P[tr.prim[t]].cost; };
  Orbits ob;
  // Step 2: D4 images and ob.list.
  std::vector<double> trans_cost(T);
  for (std::size_t t = 0; t < T; ++t) trans_cost[t] = costOf(static_cast<int32_t>(t));
  ob.image = detail::d4Images(tr.key, trans_cost, L, "reduction");
  // Canonical start of each start (h, a): the lowest h * A + a in its orbit.
  std::vector<int> canon_start(static_cast<std::size_t>(H) * A);
  for (int h = 0; h < H; ++h) {
    for (int a = 0; a < A; ++a) {
      int best = h * A + a;
      for (int s = 0; s < 8; ++s) best = std::min(best, hmap[s * H + h] * A + (syms[s].reflects() ? A - 1 - a : a));
      canon_start[h * A + a] = best;
    }
  }
  ob.orbit_of.assign(T, -1);
  for (std::size_t t = 0; t < T; ++t) {  // tr.key is sorted, so the first canonical-start member is the rep
    const auto& k = tr.key[t];
    const int start = std::get<0>(k) * A + std::get<1>(k);
    if (ob.orbit_of[t] >= 0 || canon_start[start] != start) continue;
    Orbit o;
    o.rep = static_cast<int32_t>(t);
    for (int s = 0; s < 8; ++s) {
      const int32_t j = ob.image[t * 8 + s];
      if (ob.orbit_of[j] >= 0) continue;
      ob.orbit_of[j] = static_cast<int32_t>(ob.list.size());
      o.members.push_back(j);
      o.sym_of.push_back(static_cast<int8_t>(s));
    }
    ob.list.push_back(std::move(o));
  }
  if (std::count(ob.orbit_of.begin(), ob.orbit_of.end(), -1) != 0) throw std::logic_error("reduction: orbit without a canonical member");

  return ob;
}

// The search's motions per (start, last direction), each list by ascending slack.
std::vector<std::vector<Motion>> motionLists(const Library& lib, const Transitions& tr, const Orbits& ob) {
  const auto& L = lib.lattice;
  const int H = L.headingCount(), A = L.alphaCount();
  const std::size_t T = tr.prim.size();
  const auto& P = lib.primitives;
  auto costOf = [&](int32_t t) { return P[tr.prim[t]].cost; };
  std::vector<std::vector<Motion>> by_start(static_cast<std::size_t>(H) * A);
  for (std::size_t t = 0; t < T; ++t) {  // in key order: canonical, independent of the input order
    const auto [sh, sa, eh, ea, dx, dy, dir] = tr.key[t];
    by_start[sh * A + sa].push_back({dx, dy, static_cast<int16_t>(eh), static_cast<int16_t>(ea),
                                     static_cast<int8_t>(dir), costOf(static_cast<int32_t>(t)),
                                     static_cast<int32_t>(t), ob.orbit_of[t], 0.0});
  }
  // The search scans a state's motions by ascending slack (the order of one state's motions does not
  // change the search: they reach distinct states, and the open list orders by (f, state, g)).
  std::vector<std::vector<Motion>> by_last(2 * by_start.size());
  {
    const double per_metre = 1.0 / (L.resolution_m * std::min(1.0, lib.cost.backward_factor));
    for (std::size_t ha = 0; ha < by_start.size(); ++ha) {
      for (int dbit = 0; dbit < 2; ++dbit) {
        auto& v = by_last[ha * 2 + dbit];
        v = by_start[ha];
        for (Motion& mo : v) {
          mo.slack = mo.cost + (mo.dir != (dbit ? 1 : -1) ? lib.cost.direction_switch_cost : 0.0) -
                     std::hypot(static_cast<double>(mo.dx), static_cast<double>(mo.dy)) / per_metre;
        }
        std::stable_sort(v.begin(), v.end(), [](const Motion& a, const Motion& b) { return a.slack < b.slack; });
      }
    }
  }
  return by_last;
}

// Lower bounds for h2 over the FULL set of transitions (the searched sets are subsets of it): forward
// only, backward only, all.
void linearBounds(const Library& lib, const Transitions& tr, LinearBound (&lb)[3]) {
  const auto& L = lib.lattice;
  const std::size_t T = tr.prim.size();
  auto costOf = [&](int32_t t) { return lib.primitives[tr.prim[t]].cost; };
  {
    std::vector<double> e[3], th[3], c[3];
    for (std::size_t t = 0; t < T; ++t) {
      const auto [sh, sa, eh, ea, dx, dy, dir] = tr.key[t];
      (void)sa;
      (void)ea;
      const double et = std::hypot(static_cast<double>(dx), static_cast<double>(dy)) * L.resolution_m;
      const double tt = std::abs(std::remainder(L.heading_angles[eh] - L.heading_angles[sh], 2.0 * M_PI));
      for (const int k : {dir > 0 ? 0 : 1, 2}) {
        e[k].push_back(et);
        th[k].push_back(tt);
        c[k].push_back(costOf(static_cast<int32_t>(t)));
      }
    }
    for (int k = 0; k < 3; ++k) lb[k] = LinearBound(e[k], th[k], c[k]);
  }
}

std::vector<double> hypotTable() {
  std::vector<double> hypot_table(static_cast<std::size_t>(kHypotTable) * kHypotTable);
  for (int a = 0; a < kHypotTable; ++a) {
    for (int b = 0; b < kHypotTable; ++b) {
      hypot_table[static_cast<std::size_t>(a) * kHypotTable + b] = std::hypot(static_cast<double>(a), static_cast<double>(b));
    }
  }
  return hypot_table;
}

// Step 3: the greedy pass over the orbits by ascending (cost, key): an orbit is removed when its
// representative has a replacement of cost <= m c in the set without it and every removed orbit whose
// replacement uses it still has one. Fills the orbits' removed / replacement and rep's counters.
void greedyPass(const Library& lib, const Transitions& tr, Orbits& ob, double m, int threads, ReductionReport& rep) {
  const auto& P = lib.primitives;
  auto costOf = [&](int32_t t) { return P[tr.prim[t]].cost; };
  std::vector<int32_t> order(ob.list.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int32_t>(i);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    const int32_t ra = ob.list[a].rep, rb = ob.list[b].rep;
    return std::make_tuple(costOf(ra), tr.key[ra]) < std::make_tuple(costOf(rb), tr.key[rb]);
  });
  const std::vector<std::vector<Motion>> by_last = motionLists(lib, tr, ob);
  LinearBound lb[3];
  linearBounds(lib, tr, lb);
  const std::vector<double> hypot_table = hypotTable();
  const BoundedSearch proto(lib, by_last, hypot_table, lb[0], lb[1], lb[2]);
  BoundedSearch search(proto);
  WorkspacePool<BoundedSearch> spec_search(proto);
  std::vector<char> absent(ob.list.size(), 0);
  std::vector<int32_t> no_touch;
  auto boundOf = [&](int32_t t) { return m * costOf(t) * (1.0 + kBoundSlack); };
  auto searchFor = [&](int32_t t, std::vector<int32_t>& seq) {
    const auto [sh, sa, eh, ea, dx, dy, dir] = tr.key[t];
    ++rep.searches;
    return search.run(sh, sa, dx, dy, eh, ea, dir, boundOf(t), absent, -1, nullptr, 0, no_touch, seq);
  };
  // Speculative batches: the searches of kBatch consecutive ob.list run in parallel against the set as it
  // is before the batch (each without its own orbit); then the ob.list are decided in order. A result
  // stands if the run is provably the one the sequential pass would make: it failed (removing more
  // transitions cannot create a path), or no orbit removed earlier in the batch changed it (`touched`).
  // Otherwise that search is run again on the current set. Re-checks always run on the current set.
  struct Spec {
    bool ok = false;
    std::vector<int32_t> seq, touched;
  };
  std::vector<Spec> spec(kBatch);
  std::vector<int32_t> batch_pos(ob.list.size(), -1);
  std::vector<int32_t> seq;
  std::vector<std::pair<int32_t, std::vector<int32_t>>> rechecked;
  auto pass = [&] {
    for (std::size_t b0 = 0; b0 < order.size(); b0 += kBatch) {
      const std::size_t nb = std::min(kBatch, order.size() - b0);
      for (std::size_t j = 0; j < nb; ++j) batch_pos[order[b0 + j]] = static_cast<int32_t>(j);
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nb, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        const auto lease = spec_search.acquire();
        BoundedSearch& bs = *lease;
        for (std::size_t j = r.begin(); j != r.end(); ++j) {
          const int32_t oi = order[b0 + j], t = ob.list[oi].rep;
          const auto [sh, sa, eh, ea, dx, dy, dir] = tr.key[t];
          Spec& sp = spec[j];
          sp.touched.clear();
          sp.ok = bs.run(sh, sa, dx, dy, eh, ea, dir, boundOf(t), absent, oi, batch_pos.data(), static_cast<int32_t>(j),
                         sp.touched, sp.seq);
        }
      }, tbb::simple_partitioner());  // one search per task: their costs differ by orders of magnitude
      rep.searches += nb;
      for (std::size_t j = 0; j < nb; ++j) {
        const int32_t oi = order[b0 + j];
        Orbit& o = ob.list[oi];
        absent[oi] = 1;
        const Spec& sp = spec[j];
        const bool valid = !sp.ok || std::none_of(sp.touched.begin(), sp.touched.end(),
                                                  [&](int32_t u) { return ob.list[u].removed; });
        bool remove;
        if (valid) {
          remove = sp.ok;
          seq = sp.seq;
        } else {
          ++rep.speculation_reruns;
          remove = searchFor(o.rep, seq);
        }
        if (remove) {
          std::vector<int32_t> new_seq = seq;
          rechecked.clear();
          for (std::size_t ri = 0; ri < ob.list.size() && remove; ++ri) {
            const Orbit& r = ob.list[ri];
            if (!r.removed) continue;
            const bool uses = std::any_of(r.replacement.begin(), r.replacement.end(),
                                          [&](int32_t t) { return ob.orbit_of[t] == oi; });
            if (!uses) continue;
            if (searchFor(r.rep, seq)) {
              rechecked.emplace_back(static_cast<int32_t>(ri), seq);
            } else {
              remove = false;
              ++rep.kept_by_recheck;
            }
          }
          if (remove) {
            o.removed = true;
            o.replacement = std::move(new_seq);
            for (auto& [ri, s] : rechecked) ob.list[ri].replacement = std::move(s);
            ++rep.orbits_removed;
          }
        }
        if (!o.removed) absent[oi] = 0;
      }
      for (std::size_t j = 0; j < nb; ++j) batch_pos[order[b0 + j]] = -1;
    }
  };
  tbb::task_arena arena(model::resolveThreadCount(threads));
  arena.execute(pass);

  rep.expanded = search.expanded_;
  spec_search.forEach([&](const BoundedSearch& bs) { rep.expanded += bs.expanded_; });
}

// Step 4: the members' replacements are the representative's mapped by the member's symmetry; a
// duplicate is replaced by its transition's primitive (or that one's replacement).
void writeBack(std::vector<Primitive>& P, const Transitions& tr, const Orbits& ob) {
  const std::size_t T = tr.prim.size();
  std::vector<std::vector<int32_t>> trans_repl(T);
  for (const Orbit& o : ob.list) {
    if (!o.removed) continue;
    for (std::size_t k = 0; k < o.members.size(); ++k) {
      const int32_t t = o.members[k];
      const int s = o.sym_of[k];
      P[tr.prim[t]].reduced_away = true;
      auto& out = P[tr.prim[t]].replaced_by;
      for (const int32_t u : o.replacement) out.push_back(tr.prim[ob.image[static_cast<std::size_t>(u) * 8 + s]]);
      trans_repl[t] = out;
    }
  }
  for (const auto& [i, t] : tr.duplicates) {
    P[i].reduced_away = true;
    P[i].replaced_by = P[tr.prim[t]].reduced_away ? trans_repl[t] : std::vector<int32_t>{tr.prim[t]};
  }

}

// The report's figures from the written-back set.
void fillFigures(const std::vector<Primitive>& P, int H, int A, const Transitions& tr, const Orbits& ob,
                 ReductionReport& rep) {
  std::vector<int> before(static_cast<std::size_t>(H) * A, 0), after(before);
  for (const Primitive& p : P) {
    ++before[p.start_heading * A + p.start_alpha];
    if (!p.reduced_away) ++after[p.start_heading * A + p.start_alpha];
  }
  rep.primitives_after = static_cast<std::size_t>(std::count_if(P.begin(), P.end(), [](const Primitive& p) {
    return !p.reduced_away;
  }));
  rep.reduction_percent =
      P.empty() ? 0.0 : 100.0 * static_cast<double>(rep.primitives_before - rep.primitives_after) / P.size();
  rep.min_per_start_before = *std::min_element(before.begin(), before.end());
  rep.max_per_start_before = *std::max_element(before.begin(), before.end());
  rep.min_per_start_after = *std::min_element(after.begin(), after.end());
  rep.max_per_start_after = *std::max_element(after.begin(), after.end());
  rep.duplicates = tr.duplicates.size();
  rep.orbits = ob.list.size();
}

}  // namespace

std::string toString(const ReductionReport& r) {
  std::ostringstream os;
  os.precision(4);
  os << "reduction m = " << r.m << ": |P| = " << r.primitives_before << " -> |P'| = " << r.primitives_after << " ("
     << r.reduction_percent << " % removed); per start " << r.min_per_start_before << "-" << r.max_per_start_before
     << " -> " << r.min_per_start_after << "-" << r.max_per_start_after << "; " << r.duplicates << " duplicates, "
     << r.orbits << " D4 orbits (" << r.orbits_removed << " removed, " << r.kept_by_recheck
     << " kept to protect earlier removals), " << r.searches << " searches (" << r.speculation_reruns
     << " speculation re-runs, " << r.expanded << " states expanded), " << r.seconds << " s";
  return os.str();
}

ReductionReport reducePrimitives(Library& lib, double m, int threads) {
  const auto t0 = std::chrono::steady_clock::now();
  checkAndClear(lib, m, threads);
  auto& P = lib.primitives;
  ReductionReport rep;
  rep.m = m;
  rep.primitives_before = P.size();
  const Transitions tr = collectTransitions(P);                  // step 1
  Orbits ob = buildOrbits(tr, P, lib.lattice);                   // step 2
  greedyPass(lib, tr, ob, m, threads, rep);                      // step 3
  writeBack(P, tr, ob);                                          // step 4
  fillFigures(P, lib.lattice.headingCount(), lib.lattice.alphaCount(), tr, ob, rep);
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}

}  // namespace g2t::factory
