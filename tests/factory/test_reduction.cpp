// reducePrimitives() on the D4-closed synthetic library of the runtime tests: every removed transition
// is still reachable within m times its cost by the FINAL set (checked by an independent Dijkstra over
// the runtime's PrimitiveSet), the set stays D4-symmetric, the result does not depend on the input order
// or the thread count, m = 1 removes only equal-cost replacements, and replaced_by chains are valid.
// The optimised search (extra pruning, speculative parallel batches) must reproduce the original
// sequential implementation, kept below as `reference::reduce`, exactly; with env G2T_LIBRARY set, also
// on that library file (the paper library: ~15 s).
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "g2t/factory/reduction.hpp"
#include "g2t/model/lattice.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"

namespace {

// ---------------------------------------------------------------------------------------------------
// The reduction as first written (commit f64ae07: plain A* with the straight-line heuristic, std::
// unordered_map, one search after the other), kept verbatim as the reference the optimised
// reducePrimitives() must match exactly - removed set and every replaced_by sequence.
namespace reference {
using g2t::factory::ReductionReport;
namespace schema = g2t::schema;
namespace model = g2t::model;
using schema::Direction;
using schema::Library;
using schema::Primitive;

// Relative slack on the bound m * c(p): equal-cost combinations summed in a different order must count.
constexpr double kBoundSlack = 1e-9;
// Images of one transition under D4 must cost the same up to this (relative, with a floor of 1 m).
constexpr double kSymmetryCostTol = 1e-6;

using Key = std::tuple<int, int, int, int, int, int, int>;  // sh, sa, eh, ea, dx, dy, dir

Key keyOf(const Primitive& p) {
  return {p.start_heading, p.start_alpha, p.end_heading, p.end_alpha, p.dx, p.dy, static_cast<int>(p.direction)};
}

struct Motion {  // one transition as the search sees it
  int32_t dx, dy;
  int16_t end_heading, end_alpha;
  int8_t dir;        // +1 / -1
  double cost;
  int32_t trans;     // index into the transition list
};

// The A* search of step 3 (heuristic: straight-line distance to p's end times min(1, backward_factor),
// admissible and consistent; states pruned when g + h exceeds the bound). Few states pass the bound, so
// the visited states live in a hash map that is cleared, not freed, between runs.
class BoundedSearch {
 public:
  BoundedSearch(const Library& lib, const std::vector<std::vector<Motion>>& by_start)
      : by_start_(by_start),
        A_(lib.lattice.alphaCount()),
        switch_(lib.cost.direction_switch_cost),
        per_metre_(1.0 / (lib.lattice.resolution_m * std::min(1.0, lib.cost.backward_factor))) {}

  // Cheapest sequence (transition indices) from (0, 0, sh, sa) leaving with `dir` to (dx, dy, eh, ea)
  // arriving with `dir`, using transitions whose orbit is not flagged in `absent`, of cost <= bound.
  // Returns false if there is none.
  bool run(int sh, int sa, int dx, int dy, int eh, int ea, int dir, double bound,
           const std::vector<int32_t>& orbit_of, const std::vector<char>& absent, std::vector<int32_t>& seq) {
    nodes_.clear();
    const double tx = dx, ty = dy;
    auto h = [&](int x, int y) { return std::hypot(tx - x, ty - y) / per_metre_ * (1.0 - 1e-12); };
    const int dbit = dir > 0 ? 1 : 0;
    const uint64_t seed = pack(0, 0, sh, sa, dbit), goal = pack(dx, dy, eh, ea, dbit);
    if (goal == seed) return false;
    using Entry = std::tuple<double, uint64_t, double>;  // f, state, g (ties broken by the packed state)
    std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
    nodes_[seed] = {0.0, seed, -1};
    open.emplace(h(0, 0), seed, 0.0);
    while (!open.empty()) {
      const auto [f, s, g] = open.top();
      open.pop();
      (void)f;
      if (g > nodes_[s].g) continue;
      ++expanded_;
      if (s == goal) {
        seq.clear();
        for (uint64_t v = goal; v != seed;) {
          const Node& nd = nodes_[v];
          seq.push_back(nd.via);
          v = nd.parent;
        }
        std::reverse(seq.begin(), seq.end());
        return true;
      }
      int x, y, hh, aa, db;
      unpack(s, x, y, hh, aa, db);
      const int last = db ? 1 : -1;
      for (const Motion& mo : by_start_[hh * A_ + aa]) {
        if (absent[orbit_of[mo.trans]]) continue;
        if (s == seed && mo.dir != dir) continue;  // the replacement starts with p's direction
        const int nx = x + mo.dx, ny = y + mo.dy;
        const double ng = g + mo.cost + (mo.dir != last ? switch_ : 0.0);
        const double nf = ng + h(nx, ny);
        if (nf > bound) continue;
        const uint64_t t = pack(nx, ny, mo.end_heading, mo.end_alpha, mo.dir > 0 ? 1 : 0);
        auto [it, fresh] = nodes_.try_emplace(t, Node{ng, s, mo.trans});
        if (!fresh) {
          if (it->second.g <= ng) continue;
          it->second = {ng, s, mo.trans};
        }
        open.emplace(nf, t, ng);
      }
    }
    return false;
  }

  std::size_t expanded_ = 0;  // states expanded over all runs

 private:
  struct Node {
    double g;
    uint64_t parent;
    int32_t via;  // transition that reached it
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

  const std::vector<std::vector<Motion>>& by_start_;
  int A_;
  double switch_, per_metre_;
  std::unordered_map<uint64_t, Node> nodes_;
};

struct Orbit {
  int32_t rep = -1;                 // transition index of the representative
  std::vector<int32_t> members;     // transition indices (rep first), unique
  std::vector<int8_t> sym_of;       // per member: a symmetry mapping rep onto it
  bool removed = false;
  std::vector<int32_t> replacement; // transition indices, for the representative
};

ReductionReport reduce(Library& lib, double m) {
  const auto t0 = std::chrono::steady_clock::now();
  if (!(std::isfinite(m) && m >= 1.0)) throw std::invalid_argument("reduction: m must be >= 1, got " + std::to_string(m));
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
  model::HeadingSet hs;
  hs.vectors = L.heading_vectors;
  hs.angles = L.heading_angles;
  const auto syms = model::gridSymmetries();
  std::vector<int> hmap(8 * static_cast<std::size_t>(H));
  for (int s = 0; s < 8; ++s) {
    for (int h = 0; h < H; ++h) hmap[s * H + h] = model::mapHeading(hs, syms[s], h);
  }
  auto mapKey = [&](const Key& k, int s) {
    const auto [sh, sa, eh, ea, dx, dy, dir] = k;
    const bool r = syms[s].reflects();
    const model::GridVec d = syms[s].apply({dx, dy});
    return Key{hmap[s * H + sh], r ? A - 1 - sa : sa, hmap[s * H + eh], r ? A - 1 - ea : ea, d.x, d.y, dir};
  };

  auto& P = lib.primitives;
  ReductionReport rep;
  rep.m = m;
  rep.primitives_before = P.size();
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

  // Step 1: transitions and their cheapest representative.
  std::map<Key, std::vector<int32_t>> groups;
  for (std::size_t i = 0; i < P.size(); ++i) groups[keyOf(P[i])].push_back(static_cast<int32_t>(i));
  std::vector<int32_t> trans_prim;                   // transition -> primitive index
  std::vector<Key> trans_key;
  std::map<Key, int32_t> trans_of;
  std::vector<std::pair<int32_t, int32_t>> duplicates;  // (primitive, transition)
  for (auto& [k, ids] : groups) {
    std::sort(ids.begin(), ids.end(), [&](int32_t a, int32_t b) {
      const Primitive &pa = P[a], &pb = P[b];
      return std::tie(pa.cost, pa.level, pa.T, pa.length_m, a) < std::tie(pb.cost, pb.level, pb.T, pb.length_m, b);
    });
    const int32_t t = static_cast<int32_t>(trans_prim.size());
    trans_of[k] = t;
    trans_prim.push_back(ids[0]);
    trans_key.push_back(k);
    for (std::size_t j = 1; j < ids.size(); ++j) duplicates.emplace_back(ids[j], t);
  }
  const std::size_t T = trans_prim.size();
  auto costOf = [&](int32_t t) { return P[trans_prim[t]].cost; };

  // Step 2: D4 images and orbits.
  std::vector<int32_t> image(T * 8);
  for (std::size_t t = 0; t < T; ++t) {
    for (int s = 0; s < 8; ++s) {
      const auto it = trans_of.find(mapKey(trans_key[t], s));
      const double c = costOf(static_cast<int32_t>(t));
      if (it == trans_of.end() || std::abs(costOf(it->second) - c) > kSymmetryCostTol * std::max(1.0, c)) {
        const auto [sh, sa, eh, ea, dx, dy, dir] = trans_key[t];
        std::ostringstream os;
        os << "reduction: the primitive set is not closed under grid symmetry " << s << ": transition (" << sh << ", "
           << sa << ") -> (" << dx << ", " << dy << ", " << eh << ", " << ea << "), direction " << dir
           << (it == trans_of.end() ? " has no image" : " has an image of a different cost");
        throw std::invalid_argument(os.str());
      }
      image[t * 8 + s] = it->second;
    }
  }
  // Canonical start of each start (h, a): the lowest h * A + a in its orbit.
  std::vector<int> canon_start(static_cast<std::size_t>(H) * A);
  for (int h = 0; h < H; ++h) {
    for (int a = 0; a < A; ++a) {
      int best = h * A + a;
      for (int s = 0; s < 8; ++s) best = std::min(best, hmap[s * H + h] * A + (syms[s].reflects() ? A - 1 - a : a));
      canon_start[h * A + a] = best;
    }
  }
  std::vector<int32_t> orbit_of(T, -1);
  std::vector<Orbit> orbits;
  for (std::size_t t = 0; t < T; ++t) {  // trans_key is sorted, so the first canonical-start member is the rep
    const auto& k = trans_key[t];
    const int start = std::get<0>(k) * A + std::get<1>(k);
    if (orbit_of[t] >= 0 || canon_start[start] != start) continue;
    Orbit o;
    o.rep = static_cast<int32_t>(t);
    for (int s = 0; s < 8; ++s) {
      const int32_t j = image[t * 8 + s];
      if (orbit_of[j] >= 0) continue;
      orbit_of[j] = static_cast<int32_t>(orbits.size());
      o.members.push_back(j);
      o.sym_of.push_back(static_cast<int8_t>(s));
    }
    orbits.push_back(std::move(o));
  }
  if (std::count(orbit_of.begin(), orbit_of.end(), -1) != 0) throw std::logic_error("reduction: orbit without a canonical member");

  // Step 3: the greedy pass.
  std::vector<int32_t> order(orbits.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int32_t>(i);
  std::sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    const int32_t ra = orbits[a].rep, rb = orbits[b].rep;
    return std::make_tuple(costOf(ra), trans_key[ra]) < std::make_tuple(costOf(rb), trans_key[rb]);
  });
  std::vector<std::vector<Motion>> by_start(static_cast<std::size_t>(H) * A);
  for (std::size_t t = 0; t < T; ++t) {  // in key order: canonical, independent of the input order
    const auto [sh, sa, eh, ea, dx, dy, dir] = trans_key[t];
    by_start[sh * A + sa].push_back({dx, dy, static_cast<int16_t>(eh), static_cast<int16_t>(ea),
                                     static_cast<int8_t>(dir), costOf(static_cast<int32_t>(t)),
                                     static_cast<int32_t>(t)});
  }
  BoundedSearch search(lib, by_start);
  std::vector<char> absent(orbits.size(), 0);
  auto searchFor = [&](int32_t t, std::vector<int32_t>& seq) {
    const auto [sh, sa, eh, ea, dx, dy, dir] = trans_key[t];
    ++rep.searches;
    return search.run(sh, sa, dx, dy, eh, ea, dir, m * costOf(t) * (1.0 + kBoundSlack), orbit_of, absent, seq);
  };
  std::vector<int32_t> seq;
  std::vector<std::pair<int32_t, std::vector<int32_t>>> rechecked;
  for (const int32_t oi : order) {
    Orbit& o = orbits[oi];
    absent[oi] = 1;
    bool remove = searchFor(o.rep, seq);
    if (remove) {
      std::vector<int32_t> new_seq = seq;
      rechecked.clear();
      for (std::size_t ri = 0; ri < orbits.size() && remove; ++ri) {
        const Orbit& r = orbits[ri];
        if (!r.removed) continue;
        const bool uses = std::any_of(r.replacement.begin(), r.replacement.end(),
                                      [&](int32_t t) { return orbit_of[t] == oi; });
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
        for (auto& [ri, s] : rechecked) orbits[ri].replacement = std::move(s);
        ++rep.orbits_removed;
      }
    }
    if (!o.removed) absent[oi] = 0;
  }

  // Write back: members' replacements are the representative's mapped by the member's symmetry.
  std::vector<std::vector<int32_t>> trans_repl(T);
  for (const Orbit& o : orbits) {
    if (!o.removed) continue;
    for (std::size_t k = 0; k < o.members.size(); ++k) {
      const int32_t t = o.members[k];
      const int s = o.sym_of[k];
      P[trans_prim[t]].reduced_away = true;
      auto& out = P[trans_prim[t]].replaced_by;
      for (const int32_t u : o.replacement) out.push_back(trans_prim[image[static_cast<std::size_t>(u) * 8 + s]]);
      trans_repl[t] = out;
    }
  }
  for (const auto& [i, t] : duplicates) {
    P[i].reduced_away = true;
    P[i].replaced_by = P[trans_prim[t]].reduced_away ? trans_repl[t] : std::vector<int32_t>{trans_prim[t]};
  }

  // Figures.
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
  rep.duplicates = duplicates.size();
  rep.orbits = orbits.size();
  rep.expanded = search.expanded_;
  rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return rep;
}


}  // namespace reference
// ---------------------------------------------------------------------------------------------------

using g2t::schema::Library;
using g2t::schema::Primitive;
using Key = std::tuple<int, int, int, int, int, int, int>;

Key keyOf(const Primitive& p) {
  return {p.start_heading, p.start_alpha, p.end_heading, p.end_alpha, p.dx, p.dy, static_cast<int>(p.direction)};
}

// Cheapest cost from (0, 0, p.start) to (p.dx, p.dy, p.end) over the kept primitives, first and last
// primitive of p's direction, excluding p itself; std::map Dijkstra cut off at `cap` (infinity if none).
double independentReplacementCost(const g2t::runtime::PrimitiveSet& set, const Library& lib, std::size_t pi,
                                  double cap) {
  const Primitive& p = lib.primitives[pi];
  using S = std::tuple<int, int, int, int, int>;  // x, y, heading, alpha, last direction
  const int d = static_cast<int>(p.direction);
  std::map<S, double> dist;
  std::priority_queue<std::pair<double, S>, std::vector<std::pair<double, S>>, std::greater<>> open;
  const S start{0, 0, p.start_heading, p.start_alpha, 0}, goal{p.dx, p.dy, p.end_heading, p.end_alpha, d};
  dist[start] = 0;
  open.push({0.0, start});
  while (!open.empty()) {
    const auto [g, s] = open.top();
    open.pop();
    if (g > dist[s]) continue;
    if (s == goal) return g;
    const auto [x, y, h, a, last] = s;
    for (uint32_t k = set.motionsBegin(h, a); k < set.motionsEnd(h, a); ++k) {
      const auto& mo = set.motions()[k];
      if (static_cast<std::size_t>(mo.primitive) == pi) continue;
      if (last == 0 && mo.direction != d) continue;
      const double ng = g + mo.cost + (last != 0 && mo.direction != last ? lib.cost.direction_switch_cost : 0.0);
      if (ng > cap) continue;
      const S t{x + mo.dx, y + mo.dy, mo.end_heading, mo.end_alpha, mo.direction};
      const auto it = dist.find(t);
      if (it != dist.end() && it->second <= ng) continue;
      dist[t] = ng;
      open.push({ng, t});
    }
  }
  return std::numeric_limits<double>::infinity();
}

// Cost of a replaced_by chain if it is a valid replacement of p (else -1).
double chainCost(const Library& lib, const Primitive& p) {
  if (p.replaced_by.empty()) return -1;
  int x = 0, y = 0, h = p.start_heading, a = p.start_alpha;
  double c = 0;
  int last = 0;
  for (const int32_t i : p.replaced_by) {
    if (i < 0 || static_cast<std::size_t>(i) >= lib.primitives.size()) return -1;
    const Primitive& q = lib.primitives[i];
    if (q.reduced_away || q.start_heading != h || q.start_alpha != a) return -1;
    const int dir = static_cast<int>(q.direction);
    c += q.cost + (last != 0 && dir != last ? lib.cost.direction_switch_cost : 0.0);
    last = dir;
    x += q.dx;
    y += q.dy;
    h = q.end_heading;
    a = q.end_alpha;
  }
  const int d = static_cast<int>(p.direction);
  if (x != p.dx || y != p.dy || h != p.end_heading || a != p.end_alpha) return -1;
  if (static_cast<int>(lib.primitives[p.replaced_by.front()].direction) != d || last != d) return -1;
  return c;
}

std::set<Key> removedKeys(const Library& lib) {
  std::set<Key> s;
  for (const Primitive& p : lib.primitives) {
    if (p.reduced_away) s.insert(keyOf(p));
  }
  return s;
}

// Replacement of every removed transition as a sequence of transition keys.
std::map<Key, std::vector<Key>> replacementKeys(const Library& lib) {
  std::map<Key, std::vector<Key>> r;
  for (const Primitive& p : lib.primitives) {
    if (!p.reduced_away) continue;
    std::vector<Key> seq;
    for (const int32_t i : p.replaced_by) seq.push_back(keyOf(lib.primitives[i]));
    r[keyOf(p)] = seq;
  }
  return r;
}

struct Reduced {
  Library lib = g2t::runtime::synth::makeSyntheticLibrary();
  g2t::factory::ReductionReport report;
  explicit Reduced(double m) { report = g2t::factory::reducePrimitives(lib, m); }
};

const Reduced& reduced12() {
  static const Reduced r(1.2);
  return r;
}

TEST(Reduction, ReportsFiguresAndRemovesSomething) {
  const auto& r = reduced12();
  const auto& rep = r.report;
  EXPECT_EQ(rep.primitives_before, r.lib.primitives.size());
  EXPECT_GT(rep.primitives_after, 0u);
  EXPECT_LT(rep.primitives_after, rep.primitives_before);
  EXPECT_NEAR(rep.reduction_percent,
              100.0 * (rep.primitives_before - rep.primitives_after) / static_cast<double>(rep.primitives_before), 1e-12);
  EXPECT_LE(rep.min_per_start_after, rep.min_per_start_before);
  EXPECT_LT(rep.max_per_start_after, rep.max_per_start_before);
  EXPECT_GE(rep.min_per_start_after, 1);
  EXPECT_GE(rep.searches, rep.orbits);
  std::cout << g2t::factory::toString(rep) << "\n";
}

TEST(Reduction, EveryRemovedTransitionReachableWithinMTimesItsCostByTheFinalSet) {
  const auto& r = reduced12();
  const g2t::runtime::PrimitiveSet set(r.lib);  // skips reduced_away: the final set
  int removed = 0;
  for (std::size_t i = 0; i < r.lib.primitives.size(); ++i) {
    const Primitive& p = r.lib.primitives[i];
    if (!p.reduced_away) {
      EXPECT_TRUE(p.replaced_by.empty());
      continue;
    }
    ++removed;
    const double bound = 1.2 * p.cost * (1 + 1e-9);
    const double c = independentReplacementCost(set, r.lib, i, bound + 1e-6);
    EXPECT_LE(c, bound) << "primitive " << i << " lost its replacement";
    const double chain = chainCost(r.lib, p);
    EXPECT_GE(chain, 0) << "primitive " << i << ": replaced_by is not a valid chain of kept primitives";
    EXPECT_LE(chain, bound) << "primitive " << i;
    EXPECT_GE(chain, c - 1e-9) << "a chain cannot beat the optimum";
  }
  EXPECT_GT(removed, 0);
}

// Straight motions along the 4 axis headings (alpha index 1 = alpha_e 0) of n cells at the given costs,
// closed under D4: A = 1 cell, cost 1; X = 3 cells, cost 1.4; Y = 2 cells, cost 1.5. In ascending cost
// order X is removed first, by A + Y (2.5 <= m * 1.4 for m >= 1.79); then Y (A + A = 2) would only go if X
// stays replaceable without Y: A + A + A = 3 <= m * 1.4 needs m >= 2.15.
Library straightsLibrary() {
  Library lib = g2t::runtime::synth::makeSyntheticLibrary();
  lib.primitives.clear();
  const std::pair<int, double> kinds[] = {{1, 1.0}, {3, 1.4}, {2, 1.5}};
  for (int h : {0, 4, 8, 12}) {
    const auto v = lib.lattice.heading_vectors[h];
    for (const auto& [n, c] : kinds) {
      Primitive p;
      p.start_heading = p.end_heading = h;
      p.start_alpha = p.end_alpha = 1;
      p.dx = n * v.x;
      p.dy = n * v.y;
      p.cost = p.length_m = p.T = c;
      lib.primitives.push_back(p);
    }
  }
  return lib;
}

TEST(Reduction, ReCheckKeepsAPrimitiveAnEarlierRemovalDependsOn) {
  Library lib = straightsLibrary();
  const auto rep = g2t::factory::reducePrimitives(lib, 2.0);
  EXPECT_EQ(rep.kept_by_recheck, 1u);
  EXPECT_GT(rep.searches, rep.orbits);
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const Primitive& p = lib.primitives[i];
    const int n = std::abs(p.dx + p.dy);
    EXPECT_EQ(p.reduced_away, n == 3) << "primitive " << i;
    if (!p.reduced_away) continue;
    const double c = chainCost(lib, p);
    EXPECT_NEAR(c, 2.5, 1e-12) << "X must be replaced by A + Y (both kept)";
  }
}

TEST(Reduction, ReCheckRebindsTheEarlierReplacementWhenPossible) {
  Library lib = straightsLibrary();
  const auto rep = g2t::factory::reducePrimitives(lib, 2.2);
  EXPECT_EQ(rep.kept_by_recheck, 0u);
  EXPECT_GT(rep.searches, rep.orbits);
  for (const Primitive& p : lib.primitives) {
    const int n = std::abs(p.dx + p.dy);
    EXPECT_EQ(p.reduced_away, n != 1);
    if (!p.reduced_away) continue;
    EXPECT_EQ(p.replaced_by.size(), static_cast<std::size_t>(n)) << "X and Y must now be chains of A";
    EXPECT_GE(chainCost(lib, p), 0) << "replacement uses a removed primitive";
    EXPECT_LE(chainCost(lib, p), 2.2 * p.cost);
  }
}

TEST(Reduction, KeptSetIsD4Symmetric) {
  const auto& lib = reduced12().lib;
  const int A = lib.lattice.alphaCount();
  g2t::model::HeadingSet hs;
  hs.vectors = lib.lattice.heading_vectors;
  hs.angles = lib.lattice.heading_angles;
  std::set<Key> kept;
  for (const Primitive& p : lib.primitives) {
    if (!p.reduced_away) kept.insert(keyOf(p));
  }
  for (const Key& k : kept) {
    const auto [sh, sa, eh, ea, dx, dy, dir] = k;
    for (const auto& S : g2t::model::gridSymmetries()) {
      const bool refl = S.reflects();
      const auto d = S.apply({dx, dy});
      const Key img{g2t::model::mapHeading(hs, S, sh), refl ? A - 1 - sa : sa, g2t::model::mapHeading(hs, S, eh),
                    refl ? A - 1 - ea : ea, d.x, d.y, dir};
      EXPECT_TRUE(kept.count(img)) << "kept set not closed under a grid symmetry";
    }
  }
}

TEST(Reduction, IndependentOfInputOrderAndRepeatable) {
  const auto& ref = reduced12();
  for (unsigned seed : {1u, 2u}) {
    Library lib = g2t::runtime::synth::makeSyntheticLibrary();
    std::mt19937 rng(seed);
    std::shuffle(lib.primitives.begin(), lib.primitives.end(), rng);
    const auto rep = g2t::factory::reducePrimitives(lib, 1.2);
    EXPECT_EQ(removedKeys(lib), removedKeys(ref.lib)) << "seed " << seed;
    EXPECT_EQ(replacementKeys(lib), replacementKeys(ref.lib)) << "seed " << seed;
    EXPECT_EQ(rep.primitives_after, ref.report.primitives_after);
    // Running again on the reduced library starts from scratch and gives the same result.
    g2t::factory::reducePrimitives(lib, 1.2);
    EXPECT_EQ(removedKeys(lib), removedKeys(ref.lib));
  }
}

TEST(Reduction, MEqualOneRemovesOnlyEqualCostReplacementsAndDuplicates) {
  Library lib = g2t::runtime::synth::makeSyntheticLibrary();
  const std::size_t n = lib.primitives.size();
  // An exact duplicate of every primitive and a 1 % dearer copy of every primitive: both must go.
  for (std::size_t i = 0; i < n; ++i) lib.primitives.push_back(lib.primitives[i]);
  for (std::size_t i = 0; i < n; ++i) {
    lib.primitives.push_back(lib.primitives[i]);
    lib.primitives.back().cost *= 1.01;
  }
  const auto rep = g2t::factory::reducePrimitives(lib, 1.0);
  EXPECT_GE(rep.duplicates, 2 * n);
  int beyond_duplicates = 0;
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const Primitive& p = lib.primitives[i];
    if (i >= n) {
      EXPECT_TRUE(p.reduced_away) << "copy " << i << " kept";
    }
    if (!p.reduced_away) continue;
    const double c = chainCost(lib, p);
    ASSERT_GE(c, 0) << "primitive " << i;
    EXPECT_LE(c, p.cost * (1 + 1e-9)) << "m = 1 removed a primitive with a dearer replacement";
    if (i < n) ++beyond_duplicates;  // matched or beaten by other transitions (the synthetic set has both)
  }
  // The synthetic set has 2-cell straights = two 1-cell straights at equal cost.
  EXPECT_GT(beyond_duplicates, 0);
  Library plain = g2t::runtime::synth::makeSyntheticLibrary();
  const auto rep12 = g2t::factory::reducePrimitives(plain, 1.2);
  EXPECT_GT(rep12.primitives_after, 0u);
  EXPECT_LT(static_cast<std::size_t>(beyond_duplicates), n - rep12.primitives_after)
      << "m = 1 should remove fewer originals than m = 1.2";
}

TEST(Reduction, RejectsBadInput) {
  Library lib = g2t::runtime::synth::makeSyntheticLibrary();
  EXPECT_THROW(g2t::factory::reducePrimitives(lib, 0.9), std::invalid_argument);
  lib.primitives.pop_back();  // breaks the D4 closure
  EXPECT_THROW(g2t::factory::reducePrimitives(lib, 1.2), std::invalid_argument);
}

// Removed flags and replacement sequences of two runs, primitive by primitive.
void expectSameResult(const Library& got, const Library& want, const std::string& what) {
  ASSERT_EQ(got.primitives.size(), want.primitives.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < got.primitives.size(); ++i) {
    const Primitive &a = got.primitives[i], &b = want.primitives[i];
    differ += a.reduced_away != b.reduced_away || a.replaced_by != b.replaced_by;
  }
  EXPECT_EQ(differ, 0u) << what << ": primitives whose reduction differs from the reference";
}

TEST(Reduction, MatchesTheReferenceImplementationExactly) {
  struct Case {
    std::string name;
    Library lib;
    double m;
  };
  std::vector<Case> cases;
  for (double m : {1.0, 1.2, 1.5, 2.0}) cases.push_back({"synthetic m = " + std::to_string(m), g2t::runtime::synth::makeSyntheticLibrary(), m});
  for (double m : {2.0, 2.2}) cases.push_back({"straights m = " + std::to_string(m), straightsLibrary(), m});
  {
    Library lib = g2t::runtime::synth::makeSyntheticLibrary();
    std::mt19937 rng(3);
    std::shuffle(lib.primitives.begin(), lib.primitives.end(), rng);
    const std::size_t n = lib.primitives.size();
    for (std::size_t i = 0; i < n; i += 3) lib.primitives.push_back(lib.primitives[i]);  // duplicates
    cases.push_back({"shuffled with duplicates m = 1.2", lib, 1.2});
  }
  std::size_t reruns = 0;
  for (const Case& c : cases) {
    Library want = c.lib;
    const auto ref = reference::reduce(want, c.m);
    for (int threads : {1, 2}) {
      Library got = c.lib;
      const auto rep = g2t::factory::reducePrimitives(got, c.m, threads);
      expectSameResult(got, want, c.name + ", " + std::to_string(threads) + " threads");
      EXPECT_EQ(rep.primitives_after, ref.primitives_after) << c.name;
      EXPECT_EQ(rep.orbits_removed, ref.orbits_removed) << c.name;
      EXPECT_EQ(rep.kept_by_recheck, ref.kept_by_recheck) << c.name;
      EXPECT_EQ(rep.duplicates, ref.duplicates) << c.name;
      reruns += rep.speculation_reruns;
    }
  }
  EXPECT_GT(reruns, 0u) << "no case exercises a speculative search invalidated by an earlier removal";
}

TEST(Reduction, ReportIndependentOfThreadCount) {
  Library one = g2t::runtime::synth::makeSyntheticLibrary(), two = one, dflt = one;
  const auto r1 = g2t::factory::reducePrimitives(one, 1.2, 1);
  const auto r2 = g2t::factory::reducePrimitives(two, 1.2, 2);
  const auto r0 = g2t::factory::reducePrimitives(dflt, 1.2);
  expectSameResult(two, one, "2 threads");
  expectSameResult(dflt, one, "default threads");
  for (const auto* r : {&r2, &r0}) {
    EXPECT_EQ(r->searches, r1.searches);
    EXPECT_EQ(r->speculation_reruns, r1.speculation_reruns);
    EXPECT_EQ(r->expanded, r1.expanded);
  }
  EXPECT_THROW(g2t::factory::reducePrimitives(one, 1.2, -1), std::invalid_argument);
}

TEST(Reduction, MatchesTheReferenceOnTheLibraryFileOfG2T_LIBRARY) {
  const char* path = std::getenv("G2T_LIBRARY");
  if (!path) GTEST_SKIP() << "set G2T_LIBRARY to a library file (e.g. /work/libs/paper.h5)";
  g2t::schema::ReadOptions opt;
  opt.load_trajectories = false;
  opt.load_ocps = false;
  opt.load_heuristic = false;
  const Library src = g2t::schema::readLibrary(path, opt);
  Library want = src;
  const auto ref = reference::reduce(want, 1.2);
  Library got = src;
  const auto rep = g2t::factory::reducePrimitives(got, 1.2, 2);
  expectSameResult(got, want, path);
  EXPECT_EQ(rep.primitives_after, ref.primitives_after);
  std::cout << "reference: " << ref.seconds << " s, " << ref.expanded << " expanded; now: " << rep.seconds << " s, "
            << rep.expanded << " expanded\n";
}

}  // namespace
