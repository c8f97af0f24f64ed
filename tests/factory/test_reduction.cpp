// reducePrimitives() on the D4-closed synthetic library of the runtime tests: every removed transition
// is still reachable within m times its cost by the FINAL set (checked by an independent Dijkstra over
// the runtime's PrimitiveSet), the set stays D4-symmetric, the result does not depend on the input order,
// m = 1 removes only equal-cost replacements, and replaced_by chains are valid.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <queue>
#include <random>
#include <set>
#include <tuple>

#include "g2t/factory/reduction.hpp"
#include "g2t/model/lattice.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "synthetic_library.hpp"

namespace {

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

}  // namespace
