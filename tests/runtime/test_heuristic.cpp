// Euclidean and look-up-table heuristics; the table is built by a free-space Dijkstra in the test.
#include <gtest/gtest.h>

#include <random>

#include "g2t/runtime/lookup_heuristic.hpp"
#include "heuristic_table.hpp"
#include "reference.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;

namespace {
constexpr double kCap = 16.0;  // m, the table builder's Dijkstra cut-off
struct Shared {
  g2t::schema::Library lib = synth::makeSyntheticLibrary();
  PrimitiveSet set{lib};
  g2t::schema::HeuristicTable table = synth::buildHeuristicTable(set, 4, kCap);
};
Shared& shared() {
  static Shared s;
  return s;
}
}  // namespace

TEST(EuclideanHeuristic, IsTheScaledStraightLineDistance) {
  const EuclideanHeuristic e(0.5, 1.5);
  EXPECT_DOUBLE_EQ(e.estimate({0, 0, 0, 0}, {3, 4, 5, 1}), 2.5);
  const EuclideanHeuristic cheap_reverse(0.5, 0.5);  // backward cheaper than forward: scale by 0.5
  EXPECT_DOUBLE_EQ(cheap_reverse.estimate({1, 1, 0, 0}, {4, 5, 0, 0}), 1.25);
  EXPECT_THROW(EuclideanHeuristic(0.0, 1.0), std::invalid_argument);
  EXPECT_THROW(EuclideanHeuristic(0.5, -1.0), std::invalid_argument);
}

TEST(LookupTableHeuristic, StoresOnlyCanonicalStarts) {
  // 16 headings x 3 alpha_e under D4: orbits (0, 0), (0, +-), (1, -), (1, 0), (1, +), (2, 0), (2, +-).
  EXPECT_EQ(shared().table.start_heading.size(), 7u);
}

// For non-canonical starts the mapped table value equals a Dijkstra run directly from that start.
TEST(LookupTableHeuristic, SymmetryMappedLookUpMatchesDirectDijkstra) {
  auto& s = shared();
  const LookupTableHeuristic lut(s.lib.lattice, s.table, EuclideanHeuristic(s.lib));
  const EuclideanHeuristic eu(s.lib);
  std::mt19937 rng(7);
  int compared = 0;
  for (auto [h, a] : std::vector<std::pair<int, int>>{{5, 0}, {11, 2}, {13, 1}, {6, 2}, {9, 0}, {14, 1}}) {
    const LatticeState from{3, -2, static_cast<int16_t>(h), static_cast<int16_t>(a)};
    const auto dist = synth::dijkstraAll(s.set, from, [](const LatticeState&, uint32_t) { return true; }, 1 << 20, kCap);
    for (int k = 0; k < 200; ++k) {
      const LatticeState goal{from.x + static_cast<int>(rng() % 9) - 4, from.y + static_cast<int>(rng() % 9) - 4,
                              static_cast<int16_t>(rng() % 16), static_cast<int16_t>(rng() % 3)};
      const double t = lut.tableValue(from, goal);
      const auto it = dist.find({goal.x, goal.y, goal.heading, goal.alpha});
      if (it == dist.end()) {  // dearer than the cut-off: the table holds the cap
        EXPECT_NEAR(t, kCap, 1e-4);
        continue;
      }
      ASSERT_TRUE(std::isfinite(t));
      EXPECT_NEAR(t, it->second, 1e-4 * (1 + it->second)) << "start (" << h << ", " << a << ")";
      EXPECT_LE(lut.estimate(from, goal), it->second + 1e-9) << "inadmissible";
      EXPECT_GE(lut.estimate(from, goal), eu.estimate(from, goal));
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
}

TEST(LookupTableHeuristic, FallsBackToEuclideanOutsideTheRadius) {
  auto& s = shared();
  const LookupTableHeuristic lut(s.lib.lattice, s.table, EuclideanHeuristic(s.lib));
  const EuclideanHeuristic eu(s.lib);
  const LatticeState from{0, 0, 3, 1}, far{5, 0, 0, 1}, farther{-20, 31, 7, 2};
  EXPECT_TRUE(std::isinf(lut.tableValue(from, far)));
  EXPECT_DOUBLE_EQ(lut.estimate(from, far), eu.estimate(from, far));
  EXPECT_DOUBLE_EQ(lut.estimate(from, farther), eu.estimate(from, farther));
  // Inside the radius the table is better informed: turning around needs a long manoeuvre.
  const LatticeState behind{0, 2, 8, 1};  // 1 m to the left, facing the other way
  EXPECT_GT(lut.estimate({0, 0, 0, 1}, behind), 2.0 * eu.estimate({0, 0, 0, 1}, behind));
}

TEST(LookupTableHeuristic, RejectsMalformedTables) {
  auto& s = shared();
  const EuclideanHeuristic eu(s.lib);
  auto t = s.table;
  t.cost.pop_back();
  EXPECT_THROW(LookupTableHeuristic(s.lib.lattice, t, eu), std::invalid_argument);
  t = s.table;
  t.start_heading.erase(t.start_heading.begin() + 1);  // drop canonical start (0, +-)
  t.start_alpha.erase(t.start_alpha.begin() + 1);
  const std::size_t slab = t.cost.size() / s.table.start_heading.size();
  t.cost.erase(t.cost.begin() + slab, t.cost.begin() + 2 * slab);
  EXPECT_THROW(LookupTableHeuristic(s.lib.lattice, t, eu), std::invalid_argument);
  auto lattice = s.lib.lattice;
  lattice.alpha_e[0] = -0.1;  // no longer mirror-symmetric
  EXPECT_THROW(LookupTableHeuristic(lattice, s.table, eu), std::invalid_argument);
  g2t::schema::Library no_table = s.lib;
  EXPECT_THROW(LookupTableHeuristic{no_table}, std::invalid_argument);
}
