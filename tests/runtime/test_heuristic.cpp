// Euclidean and look-up-table heuristics; the table is built by a free-space Dijkstra in the test.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <random>

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/informed_heuristic.hpp"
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

TEST(LookupTableHeuristic, ReferenceTableHasTheCanonicalStarts) {
  // The reference table of these tests (tests/runtime/heuristic_table.cpp, not the factory's: that one is
  // checked in tests/e2e, E2ELibrary.HeuristicTableStoresOneStartPerSymmetryOrbit) has one slab per orbit:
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

// ---- InformedHeuristic: every bound against exact Dijkstra costs ----

namespace {
// Random blocks on a width x width grid (deterministic).
OccupancyGrid blocksMap(int width, double res, int blocks, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> cells(static_cast<std::size_t>(width) * width, 0);
  for (int b = 0; b < blocks; ++b) {
    const int w = 1 + static_cast<int>(rng() % 8), h = 1 + static_cast<int>(rng() % 8);
    const int x0 = static_cast<int>(rng() % (width - w)), y0 = static_cast<int>(rng() % (width - h));
    for (int y = y0; y < y0 + h; ++y) {
      for (int x = x0; x < x0 + w; ++x) cells[static_cast<std::size_t>(y) * width + x] = 1;
    }
  }
  return OccupancyGrid(width, width, res, 0.0, 0.0, std::move(cells));
}
}  // namespace

TEST(InformedHeuristic, HeadingAndDirectionalBoundsAreAdmissibleInFreeSpace) {
  for (double bf : {1.5, 0.6}) {  // backward dearer and cheaper than forward (scale = min(1, bf))
    synth::SyntheticOptions o;
    o.backward_factor = bf;
    o.direction_switch_cost = 3.0;
    const g2t::schema::Library lib = synth::makeSyntheticLibrary(o);
    const PrimitiveSet set(lib);
    const EuclideanHeuristic eu(lib);
    const InformedHeuristic h(set, eu);
    ASSERT_GT(h.headingRate(), 0.0);
    int compared = 0, better = 0;
    for (const LatticeState from : {LatticeState{0, 0, 0, 1}, LatticeState{0, 0, 3, 0}, LatticeState{0, 0, 6, 2}}) {
      const auto dist = synth::dijkstraAll(set, from, [](const LatticeState&, uint32_t) { return true; }, 30, 18.0);
      for (const auto& [k, c] : dist) {
        const LatticeState goal{std::get<0>(k), std::get<1>(k), static_cast<int16_t>(std::get<2>(k)),
                                static_cast<int16_t>(std::get<3>(k))};
        const double e = h.estimate(from, goal);
        ASSERT_LE(e, c + 1e-9) << "inadmissible, backward_factor " << bf << " goal (" << goal.x << ", " << goal.y
                               << ", " << goal.heading << ", " << goal.alpha << ")";
        ++compared;
        if (e > eu.estimate(from, goal) + 0.5) ++better;
      }
    }
    EXPECT_GT(compared, 2000);
    EXPECT_GT(better, compared / 4) << "the bounds should beat Euclid on many states";
    // Reached by a forward (backward) motion: a path leaving backward (forward) pays the switch, which
    // estimateAfter may charge - still never above the exact cost from that state and direction.
    int charged = 0;
    for (const int last : {1, 2}) {
      const LatticeState from{0, 0, 3, 1};
      const auto dist = synth::dijkstraAll(set, from, [](const LatticeState&, uint32_t) { return true; }, 30, 18.0,
                                           last == 1 ? 1 : -1);
      for (const auto& [k, c] : dist) {
        const LatticeState goal{std::get<0>(k), std::get<1>(k), static_cast<int16_t>(std::get<2>(k)),
                                static_cast<int16_t>(std::get<3>(k))};
        const double e = h.estimateAfter(from, last, goal);
        ASSERT_LE(e, c + 1e-9) << "inadmissible after direction " << last << ", backward_factor " << bf
                               << " goal (" << goal.x << ", " << goal.y << ", " << goal.heading << ", "
                               << goal.alpha << ")";
        EXPECT_GE(e, h.estimate(from, goal) - 1e-9) << "knowing the last direction cannot weaken the bound";
        if (e > h.estimate(from, goal) + 1.0) ++charged;
      }
    }
    EXPECT_GT(charged, 50) << "the switch after the last direction should be charged on many states";
  }
}

TEST(InformedHeuristic, DirectionalBoundSeesTurningAroundFarFromTheTable) {
  auto& s = shared();
  const EuclideanHeuristic eu(s.lib);
  InformedHeuristicOptions only_dir;
  only_dir.heading_bound = false;
  only_dir.obstacle_distance = false;
  const InformedHeuristic h(s.set, eu, only_dir);
  // Facing away (heading 8 = pi) from a goal 30 m ahead in +x with the goal heading 0: far outside any
  // table, Euclid says 30 m; turning around costs extra on top of the distance.
  const LatticeState from{0, 0, 8, 1}, goal{60, 0, 0, 1};
  EXPECT_GT(h.estimate(from, goal), eu.estimate(from, goal) + 3.0);
}

TEST(InformedHeuristic, ObstacleDistanceIsAdmissibleOnRandomMaps) {
  auto& s = shared();
  const EuclideanHeuristic eu(s.lib);
  InformedHeuristicOptions only_obs;
  only_obs.heading_bound = false;
  only_obs.directions = 0;
  only_obs.lateral_offset_cells = 0;
  only_obs.obstacle_coarsening = 1;
  InformedHeuristic h(s.set, eu, only_obs);
  // Coarser fields (vertices every 2nd / 3rd lattice point): still below every exact cost.
  only_obs.obstacle_coarsening = 2;
  InformedHeuristic h2(s.set, eu, only_obs);
  only_obs.obstacle_coarsening = 3;
  InformedHeuristic h3(s.set, eu, only_obs);
  int compared = 0, better = 0;
  for (unsigned seed : {3u, 4u}) {
    const OccupancyGrid grid = blocksMap(80, 0.25, 25, seed);
    const SweptFootprints fp(s.set, grid);
    const CollisionChecker checker(fp, grid);
    std::mt19937 rng(seed);
    LatticeState start{};
    do {
      start = {static_cast<int32_t>(rng() % 40), static_cast<int32_t>(rng() % 40), static_cast<int16_t>(rng() % 16), 1};
    } while (!checker.stateFree(start));
    const auto dist = synth::dijkstraAll(
        s.set, start, [&](const LatticeState& f, uint32_t m) { return checker.motionFree(f, m); }, 100000);
    std::vector<std::pair<LatticeState, double>> reached;
    for (const auto& [k, c] : dist) {
      reached.push_back({{std::get<0>(k), std::get<1>(k), static_cast<int16_t>(std::get<2>(k)),
                          static_cast<int16_t>(std::get<3>(k))}, c});
    }
    ASSERT_GT(reached.size(), 100u);
    // The field bounds cost(start -> goal) from the start's side for each sampled goal.
    for (int i = 0; i < 40; ++i) {
      const auto& [goal, c] = reached[rng() % reached.size()];
      h.prepare(grid, goal);
      const double e = h.estimate(start, goal);
      ASSERT_LE(e, c + 1e-9) << "obstacle distance inadmissible";
      ++compared;
      if (e > eu.estimate(start, goal) + 0.25) ++better;
      for (InformedHeuristic* hc : {&h2, &h3}) {
        hc->prepare(grid, goal);
        const double ec = hc->estimate(start, goal);
        ASSERT_LE(ec, c + 1e-9) << "coarse obstacle distance inadmissible, coarsening " << hc->field().coarsening()
                                << ", start (" << start.x << ", " << start.y << "), goal (" << goal.x << ", "
                                << goal.y << ")";
      }
    }
    // A goal sealed off by a ring of obstacles is +infinity away.
    // The wall is two map cells thick and aligned with the lattice's 0.5 m cells: the field works on those
    // (a coarse cell is passable if any of its map cells is free), so a one-cell wall would not seal it.
    std::vector<uint8_t> cells = grid.cells();
    for (int i = 60; i <= 77; ++i) {
      for (int t = 0; t < 2; ++t) {
        cells[(60 + t) * 80 + i] = cells[(76 + t) * 80 + i] = cells[i * 80 + 60 + t] = cells[i * 80 + 76 + t] = 1;
      }
    }
    for (int y = 62; y < 76; ++y) {
      for (int x = 62; x < 76; ++x) cells[y * 80 + x] = 0;
    }
    const OccupancyGrid sealed(80, 80, 0.25, 0.0, 0.0, cells);
    h.prepare(sealed, LatticeState{34, 34, 0, 1});  // (17 m, 17 m): inside the ring
    EXPECT_TRUE(std::isinf(h.estimate(LatticeState{4, 4, 0, 1}, LatticeState{34, 34, 0, 1})));
  }
  EXPECT_GT(better, 0) << "obstacles should lengthen some bound";
  ::testing::Test::RecordProperty("compared", compared);
}

namespace {
// Reference for ObstacleDistanceField on a square grid of 0.25 m cells and a 0.5 m lattice: coarse cell
// (i, j) = map cells [2i, 2i + 2) x [2j, 2j + 2), passable if one is free; a plain 8-connected Dijkstra
// from vertex (gx, gy) over vertices 0..n, n = width / 2; metres of cost as the field reports them.
std::vector<double> referenceField(const OccupancyGrid& grid, int gx, int gy, double res, double scale) {
  const int n = grid.width() / 2;
  auto passable = [&](int i, int j) {
    if (i < 0 || j < 0 || i >= n || j >= n) return false;
    for (int y = 2 * j; y < 2 * j + 2; ++y)
      for (int x = 2 * i; x < 2 * i + 2; ++x)
        if (!grid.occupied(x, y)) return true;
    return false;
  };
  std::vector<double> d((n + 1) * (n + 1), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  d[gy * (n + 1) + gx] = 0.0;
  open.push({0.0, gy * (n + 1) + gx});
  while (!open.empty()) {
    const auto [dv, v] = open.top();
    open.pop();
    if (dv != d[v]) continue;
    const int x = v % (n + 1), y = v / (n + 1);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx > n || ny > n) continue;
        bool ok;
        if (dx && dy) ok = passable(std::min(x, nx), std::min(y, ny));
        else if (dx) ok = passable(std::min(x, nx), y) || passable(std::min(x, nx), y - 1);
        else ok = passable(x, std::min(y, ny)) || passable(x - 1, std::min(y, ny));
        const double c = dv + ((dx && dy) ? M_SQRT2 : 1.0);
        if (ok && c < d[ny * (n + 1) + nx]) {
          d[ny * (n + 1) + nx] = c;
          open.push({c, ny * (n + 1) + nx});
        }
      }
    }
  }
  const double to_m = scale * res / std::sqrt(4.0 - 2.0 * std::sqrt(2.0));
  for (double& v : d) v *= to_m;
  return d;
}

// Compares the field with the reference at every vertex; returns how many are finite.
int expectFieldMatches(const ObstacleDistanceField& f, const std::vector<double>& want, int n) {
  int finite = 0;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x) {
      const double w = want[y * (n + 1) + x], got = f.lowerBound(x, y);
      if (std::isinf(w)) {
        EXPECT_TRUE(std::isinf(got)) << "(" << x << ", " << y << ")";
        continue;
      }
      ++finite;
      EXPECT_NEAR(got, w, 1e-5 * (1.0 + w)) << "(" << x << ", " << y << ")";
      EXPECT_LE(got, w);
    }
  }
  return finite;
}
}  // namespace

// The field against a direct computation: with the goal seeded, every lattice point's bound is
// scale r / 1.0824 times the octile Dijkstra distance over the passable coarse cells; obstacles only ever
// lengthen it beyond the straight line.
TEST(ObstacleDistanceField, MatchesAPlainDijkstraAndNeverBeatsTheStraightLine) {
  const double res = 0.5, scale = 0.8;
  const OccupancyGrid grid = blocksMap(60, 0.25, 18, 11);  // 15 m x 15 m, 0.25 m cells: 2 x 2 per coarse cell
  ObstacleDistanceField f;
  ASSERT_TRUE(f.compute(grid, res, scale, 10, 12));
  EXPECT_GT(f.sweeps(), 0) << "an open map converges in sweeps";
  const std::vector<double> want = referenceField(grid, 10, 12, res, scale);
  EXPECT_GT(expectFieldMatches(f, want, 30), 500);
  int longer = 0;
  for (int y = 0; y <= 30; ++y) {
    for (int x = 0; x <= 30; ++x) {
      if (std::isfinite(want[y * 31 + x]) && f.lowerBound(x, y) > scale * res * std::hypot(x - 10, y - 12) + 1e-6) ++longer;
    }
  }
  EXPECT_GT(longer, 0) << "the blocks should lengthen some distances";
  EXPECT_EQ(f.lowerBound(-5, 3), 0.0);  // off the field: no information
  EXPECT_THROW(f.compute(grid, 0.0, scale, 0, 0), std::invalid_argument);
  EXPECT_THROW(f.compute(grid, res, 1.5, 0, 0), std::invalid_argument);
  EXPECT_FALSE(f.compute(grid, res, scale, 500, 500));  // goal off the map
}

// A serpentine corridor needs more sweeps than the field allows: the Dijkstra fallback must give the same.
TEST(ObstacleDistanceField, SerpentineFallsBackToDijkstraWithTheSameValues) {
  const int W = 160;  // 40 m, 0.25 m cells; 39 walls need ~26 sweeps, more than the field's 16
  std::vector<uint8_t> cells(W * W, 0);
  for (int wall = 0; wall < 39; ++wall) {
    const int y = 4 * wall + 2;  // two-cell walls on even rows, i.e. whole coarse rows
    const bool gap_left = wall % 2 == 0;
    for (int x = 0; x < W; ++x) {
      if ((gap_left && x < 4) || (!gap_left && x >= W - 4)) continue;
      cells[y * W + x] = cells[(y + 1) * W + x] = 1;
    }
  }
  const OccupancyGrid grid(W, W, 0.25, 0.0, 0.0, cells);
  ObstacleDistanceField f;
  ASSERT_TRUE(f.compute(grid, 0.5, 1.0, 40, 0));
  EXPECT_EQ(f.sweeps(), 0) << "expected the Dijkstra fallback";
  EXPECT_GT(expectFieldMatches(f, referenceField(grid, 40, 0, 0.5, 1.0), 80), 3000);
}

// Coarse fields: a 3 m thick wall across most of the map forces a detour that every coarsening sees; a
// ring of walls seals its inside at coarsening 2 whether they are thick (1 m cells see them) or thin (the
// components at lattice resolution see them). Admissibility against exact plan costs:
// ObstacleDistanceIsAdmissibleOnRandomMaps.
TEST(ObstacleDistanceField, CoarseFieldsSeeThickWallsAndSealedRegions) {
  const int W = 160;  // 40 m x 40 m, 0.25 m cells
  std::vector<uint8_t> cells(W * W, 0);
  for (int y = 78; y < 90; ++y) {
    for (int x = 0; x < 120; ++x) cells[y * W + x] = 1;  // y in [19.5, 22.5) m, x in [0, 30) m
  }
  const OccupancyGrid wall(W, W, 0.25, 0.0, 0.0, cells);
  const int32_t gx = 20, gy = 60;  // (10 m, 30 m); the query point (10 m, 10 m) is 20 m away in a line
  for (int c : {1, 2, 3, 4}) {
    ObstacleDistanceField f;
    ASSERT_TRUE(f.compute(wall, 0.5, 1.0, gx, gy, c));
    EXPECT_EQ(f.coarsening(), c);
    // Around the wall's end at x = 30 m: hypot(20, 9.5) + 3 + hypot(20, 7.5) = 46.5 m; the octile metric
    // (/ 1.0824) and the coarsening (up to c r / sqrt 2 at each end) take some of it back.
    EXPECT_GT(f.lowerBound(20, 20), 34.0) << "coarsening " << c;
    EXPECT_LE(f.lowerBound(20, 20), 46.5) << "coarsening " << c;
    EXPECT_NEAR(f.lowerBound(gx, gy), 0.0, 1e-6);
  }
  std::vector<uint8_t> ring(W * W, 0);
  for (int i = 40; i < 120; ++i) {
    for (int t = 0; t < 4; ++t) {  // 1 m thick, on 1 m boundaries: x, y in [10, 11) and [29, 30) m
      ring[(40 + t) * W + i] = ring[(116 + t) * W + i] = ring[i * W + 40 + t] = ring[i * W + 116 + t] = 1;
    }
  }
  const OccupancyGrid sealed(W, W, 0.25, 0.0, 0.0, ring);
  ObstacleDistanceField f;
  ASSERT_TRUE(f.compute(sealed, 0.5, 1.0, 40, 40, 2));  // (20 m, 20 m), inside the ring
  EXPECT_TRUE(std::isinf(f.lowerBound(4, 4)));
  EXPECT_TRUE(std::isinf(f.lowerBound(9, 5)));  // between vertices of the coarse grid too
  EXPECT_FALSE(std::isinf(f.lowerBound(30, 31)));
  // A 0.5 m ring (thinner than the 1 m cells) sealed by the lattice-resolution components instead.
  std::vector<uint8_t> thin(W * W, 0);
  for (int i = 40; i < 120; ++i) {
    for (int t = 0; t < 2; ++t) thin[(40 + t) * W + i] = thin[(118 + t) * W + i] = thin[i * W + 40 + t] = thin[i * W + 118 + t] = 1;
  }
  const OccupancyGrid thin_ring(W, W, 0.25, 0.0, 0.0, thin);
  ASSERT_TRUE(f.compute(thin_ring, 0.5, 1.0, 40, 40, 2));
  EXPECT_TRUE(std::isinf(f.lowerBound(4, 4)));
  EXPECT_FALSE(std::isinf(f.lowerBound(30, 31)));
  EXPECT_THROW(f.compute(sealed, 0.5, 1.0, 40, 40, 0), std::invalid_argument);
  EXPECT_THROW(f.compute(sealed, 0.5, 1.0, 40, 40, 65), std::invalid_argument);
}

// A goal at the end of a dead-end pocket (open to the south, rig facing south, rear to the north wall) can
// only be entered backward: prepare() with the checker sees that no forward motion into it is free, and
// the directional bound over paths ending backward is tighter - and still below the true costs. Closing
// the pocket makes every motion into the goal collide: +infinity from everywhere but the goal itself.
TEST(InformedHeuristic, GoalInADeadEndIsEnteredBackwardOnly) {
  auto& s = shared();
  const EuclideanHeuristic eu(s.lib);
  // The lateral bound (not arrival-restricted) already sees much of this pocket; without it the test
  // isolates what the arrival restriction adds. `full` (all bounds) is checked for admissibility too.
  InformedHeuristicOptions no_lateral;
  no_lateral.lateral_offset_cells = 0;
  no_lateral.obstacle_coarsening = 1;  // the pocket's 0.5 m walls; coarser fields would not see them
  InformedHeuristic h(s.set, eu, no_lateral);
  InformedHeuristic full(s.set, eu);
  const int W = 80;  // 20 m x 20 m, 0.25 m cells
  auto box = [&](std::vector<uint8_t>& c, double x0, double x1, double y0, double y1) {
    for (int y = static_cast<int>(y0 / 0.25); y < static_cast<int>(y1 / 0.25); ++y)
      for (int x = static_cast<int>(x0 / 0.25); x < static_cast<int>(x1 / 0.25); ++x) c[y * W + x] = 1;
  };
  std::vector<uint8_t> cells(W * W, 0);
  box(cells, 8.5, 11.5, 13.0, 14.0);  // north wall
  box(cells, 8.5, 9.0, 9.0, 14.0);    // west wall
  box(cells, 11.0, 11.5, 9.0, 14.0);  // east wall
  const OccupancyGrid grid(W, W, 0.25, 0.0, 0.0, cells);
  const SweptFootprints fp(s.set, grid);
  const CollisionChecker checker(fp, grid);
  const LatticeState goal{20, 24, 12, 1};  // (10 m, 12 m), heading -pi/2, alpha_e = 0
  ASSERT_TRUE(checker.stateFree(goal));
  int compared = 0, tighter = 0;
  for (const LatticeState start : {LatticeState{20, 6, 4, 1}, LatticeState{8, 8, 0, 1}, LatticeState{32, 10, 8, 1},
                                   LatticeState{20, 10, 4, 1}, LatticeState{6, 30, 12, 1}, LatticeState{24, 34, 8, 1}}) {
    if (!checker.stateFree(start)) continue;
    const auto dist = synth::dijkstraAll(
        s.set, start, [&](const LatticeState& f, uint32_t m) { return checker.motionFree(f, m); }, 400000);
    const auto it = dist.find({goal.x, goal.y, goal.heading, goal.alpha});
    ASSERT_NE(it, dist.end());
    h.prepare(grid, goal);  // without the checker: no arrival restriction
    const double plain = h.estimate(start, goal);
    h.prepare(grid, goal, &checker);
    const double restricted = h.estimate(start, goal);
    EXPECT_LE(restricted, it->second + 1e-9) << "inadmissible from (" << start.x << ", " << start.y << ")";
    full.prepare(grid, goal, &checker);
    EXPECT_LE(full.estimate(start, goal), it->second + 1e-9) << "all bounds: inadmissible from (" << start.x << ", "
                                                              << start.y << ")";
    EXPECT_GE(restricted, plain);
    ++compared;
    if (restricted > plain + 0.5) ++tighter;
  }
  EXPECT_GE(compared, 4);
  EXPECT_GT(tighter, 0) << "entering backward only should cost more than the free-space bounds say";
  EXPECT_EQ(h.estimate(goal, goal), 0.0);
  box(cells, 8.5, 11.5, 4.0, 4.5);  // close the pocket well south of the parked rig
  box(cells, 8.5, 9.0, 4.0, 9.0);
  box(cells, 11.0, 11.5, 4.0, 9.0);
  const OccupancyGrid closed(W, W, 0.25, 0.0, 0.0, cells);
  const CollisionChecker closed_checker(fp, closed);
  ASSERT_TRUE(closed_checker.stateFree(goal));
  h.prepare(closed, goal, &closed_checker);
  EXPECT_TRUE(std::isinf(h.estimate(LatticeState{20, 2, 4, 1}, goal)));
  EXPECT_EQ(h.estimate(goal, goal), 0.0);
  ::testing::Test::RecordProperty("compared", compared);
}
