// A* (through the Planner) against a plain Dijkstra over the same lattice, independent footprint checks
// of every returned path, and the failure statuses.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "g2t/runtime/lookup_heuristic.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "heuristic_table.hpp"
#include "reference.hpp"
#include "synthetic_library.hpp"
#include "untimed.hpp"

using namespace g2t::runtime;

namespace {

// width x height cells, with `blocks` random axis-aligned obstacles of 1..4 x 1..4 m (deterministic).
OccupancyGrid randomMap(int width, int height, double res, int blocks, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> cells(static_cast<std::size_t>(width) * height, 0);
  for (int b = 0; b < blocks; ++b) {
    const int w = 1 + static_cast<int>(rng() % static_cast<unsigned>(4 / res));
    const int h = 1 + static_cast<int>(rng() % static_cast<unsigned>(4 / res));
    const int x0 = static_cast<int>(rng() % static_cast<unsigned>(width - w));
    const int y0 = static_cast<int>(rng() % static_cast<unsigned>(height - h));
    for (int y = y0; y < y0 + h; ++y) {
      for (int x = x0; x < x0 + w; ++x) cells[static_cast<std::size_t>(y) * width + x] = 1;
    }
  }
  return OccupancyGrid(width, height, res, 0.0, 0.0, std::move(cells));
}

struct Shared {
  g2t::schema::Library lib = synth::makeSyntheticLibrary();
  g2t::schema::Library lib_lut = [this] {
    g2t::schema::Library l = lib;
    const PrimitiveSet set(l);
    l.heuristic = synth::buildHeuristicTable(set, 4, 16.0);
    return l;
  }();
};
Shared& shared() {
  static Shared s;
  return s;
}

LatticeState randomFreeState(std::mt19937& rng, const CollisionChecker& c, int nx, int ny) {
  for (;;) {
    const LatticeState s{static_cast<int32_t>(rng() % nx), static_cast<int32_t>(rng() % ny),
                         static_cast<int16_t>(rng() % 16), static_cast<int16_t>(rng() % 3)};
    if (c.stateFree(s)) return s;
  }
}

// Cost of a plan recomputed from its motions (primitive costs + switch costs).
double recomputedCost(const g2t::schema::Library& lib, const PlanResult& r) {
  double c = 0.0;
  for (std::size_t i = 0; i < r.motions.size(); ++i) {
    c += lib.primitives[r.motions[i].primitive].cost;
    if (i > 0 && r.motions[i].direction != r.motions[i - 1].direction) c += lib.cost.direction_switch_cost;
  }
  return c;
}

void checkPlan(const g2t::schema::Library& lib, const OccupancyGrid& grid, const PlanResult& r,
               const LatticeState& start, const LatticeState& goal) {
  ASSERT_FALSE(r.path.empty());
  EXPECT_NEAR(recomputedCost(lib, r), r.cost, 1e-9);
  ASSERT_FALSE(r.motions.empty());
  EXPECT_EQ(r.motions.front().from, start);
  EXPECT_EQ(r.motions.back().to, goal);
  for (std::size_t i = 1; i < r.motions.size(); ++i) EXPECT_EQ(r.motions[i].from, r.motions[i - 1].to);
  const double res = lib.lattice.resolution_m;
  EXPECT_NEAR(r.path.front().x3, start.x * res, 1e-9);
  EXPECT_NEAR(r.path.back().x3, goal.x * res, 1e-6);
  EXPECT_NEAR(r.path.back().y3, goal.y * res, 1e-6);
  EXPECT_NEAR(std::remainder(r.path.back().theta3 - lib.lattice.heading_angles[goal.heading], 2 * M_PI), 0, 1e-6);
  for (std::size_t i = 1; i < r.path.size(); ++i) {
    ASSERT_GE(r.path[i].s_m, r.path[i - 1].s_m);
    ASSERT_LE(std::hypot(r.path[i].x3 - r.path[i - 1].x3, r.path[i].y3 - r.path[i - 1].y3), 0.1 + 1e-9);
  }
  EXPECT_FALSE(synth::pathCollides(grid, lib.vehicle, r.path, 0.01)) << "path fails the exact 1 cm check";
}

void compareWithDijkstra(double res, int width, int blocks, unsigned seed, int starts, int goals) {
  auto& sh = shared();
  const OccupancyGrid grid = randomMap(width, width, res, blocks, seed);
  PlannerOptions base;
  base.checker_resolution_m = res;  // the collision check on the map's own cells (it is checker-aligned)
  base = g2t::test::untimed(base);  // exhaustive searches for unreachable goals, bounded by expansions
  PlannerOptions eu_opt = base;
  eu_opt.use_lookup_table = false;
  Planner eu(sh.lib, eu_opt);
  Planner lut(sh.lib_lut, base);
  PlannerOptions eager_opt = base;  // eager edge evaluation and none of the extra bounds: the plain A*
  eager_opt.lazy_edges = false;
  eager_opt.informed.heading_bound = false;
  eager_opt.informed.obstacle_distance = false;
  eager_opt.informed.directions = 0;
  eager_opt.informed.lateral_offset_cells = 0;
  Planner eager(sh.lib_lut, eager_opt);
  PlannerOptions fine_opt = base;  // the obstacle field at lattice resolution (the default is coarsened)
  fine_opt.informed.obstacle_coarsening = 1;
  Planner fine(sh.lib_lut, fine_opt);
  PlannerOptions nocache_opt = base;  // partial expansion without the f cache: every rescan recomputes
  nocache_opt.limits.expansion_cache_mb = 0.0;
  Planner nocache(sh.lib_lut, nocache_opt);
  const CollisionChecker& checker = internal::Access::checkerFor(eu, grid);
  const PrimitiveSet& set = internal::Access::primitives(eu);
  // Two collision checks written apart from the runtime's rasteriser bracket its (conservative) one: the
  // lax check (exact rectangles, interior overlap, 5 cm steps) accepts every motion the runtime accepts,
  // the strict one (rectangles grown by the runtime's delta / 2 = 1/8 cell plus half its 2 cm step,
  // touching cells count) rejects every motion the runtime rejects. So the lax Dijkstra's cost <= A*'s
  // <= the strict Dijkstra's, a lax no-path is an independent no-path, and a strict path means A* finds one.
  const synth::ReferenceFootprints lax(sh.lib, res, 0.0, 0.05, false);
  const synth::ReferenceFootprints strict(sh.lib, res, 0.25 * res / 2 + 0.01 + 1e-6, 0.02, true);
  auto refOk = [&](const synth::ReferenceFootprints& f) {
    return [&set, &grid, &f](const LatticeState& s, uint32_t m) { return f.free(grid, s, set.motions()[m].primitive); };
  };
  const int n = static_cast<int>(width * res / sh.lib.lattice.resolution_m);
  std::mt19937 rng(seed + 1);
  int found = 0, switches = 0, unreachable = 0, connected = 0, bracket_tight = 0, independent_no_path = 0;
  for (int si = 0; si < starts; ++si) {
    const LatticeState start = randomFreeState(rng, checker, n, n);
    const auto dist = synth::dijkstraAll(set, start, [&](const LatticeState& s, uint32_t m) { return checker.motionFree(s, m); }, 100000);
    const auto dist_lax = synth::dijkstraAll(set, start, refOk(lax), 100000);
    const auto dist_strict = synth::dijkstraAll(set, start, refOk(strict), 100000);
    for (int gi = 0; gi < goals; ++gi) {
      const LatticeState goal = randomFreeState(rng, checker, n, n);
      const synth::Key key{goal.x, goal.y, goal.heading, goal.alpha};
      const auto it = dist.find(key), it_lax = dist_lax.find(key), it_strict = dist_strict.find(key);
      connected += it != dist.end();
      independent_no_path += it_lax == dist_lax.end();
      bracket_tight += it_lax != dist_lax.end() && it_strict != dist_strict.end() &&
                       std::abs(it_lax->second - it_strict->second) < 1e-9;
      for (Planner* p : {&eu, &lut, &eager, &nocache, &fine}) {
        const char* name = p == &eu ? "Euclidean" : p == &lut ? "look-up table" : p == &eager ? "eager" : p == &nocache ? "uncached" : "fine field";
        const PlanResult r = p->plan(grid, start, goal);
        if (it_lax == dist_lax.end()) {
          EXPECT_EQ(r.status, PlanStatus::kNoPath) << name << ": no path even for the lax check";
        }
        if (it_strict != dist_strict.end()) {
          ASSERT_EQ(r.status, PlanStatus::kFound) << name << ": a path exists for the strict check";
          EXPECT_LE(r.cost, it_strict->second + 1e-6) << name;
        }
        if (it == dist.end()) {
          EXPECT_EQ(r.status, PlanStatus::kNoPath) << name;
          ++unreachable;
          continue;
        }
        ASSERT_EQ(r.status, PlanStatus::kFound) << toString(r.status);
        EXPECT_NEAR(r.cost, it->second, 1e-6) << name << " A* not optimal";
        ASSERT_NE(it_lax, dist_lax.end());
        EXPECT_GE(r.cost, it_lax->second - 1e-6) << name << ": cheaper than the lax check allows";
        checkPlan(sh.lib, grid, r, start, goal);
        ++found;
        for (std::size_t i = 1; i < r.motions.size(); ++i) switches += r.motions[i].direction != r.motions[i - 1].direction;
      }
    }
  }
  // Most pairs connected (found counts each of the 5 planners): the test is not vacuous. Some brackets
  // must be tight (lax = strict cost: A*'s cost pinned independently). Measured: 0.5 m map 10 of 14
  // connected pairs tight, 8 of 10 no-paths independent; 0.25 m map 2 of 7 tight, 1 of 1 (finer cells
  // than the rig's clearances widen the brackets).
  EXPECT_GT(2 * connected, starts * goals) << connected << " of " << starts * goals << " pairs connected";
  EXPECT_GT(bracket_tight, 0) << "no connected pair has lax = strict cost";
  EXPECT_EQ(found, 5 * connected);
  EXPECT_GT(switches, 0);             // direction-switch costs were exercised
  ::testing::Test::RecordProperty("bracket_tight", bracket_tight);
  ::testing::Test::RecordProperty("independent_no_path", independent_no_path);
  ::testing::Test::RecordProperty("found", found);
  ::testing::Test::RecordProperty("unreachable", unreachable);
}

}  // namespace

TEST(AStar, CostEqualsDijkstraOnRandomMapsSameResolution) { compareWithDijkstra(0.5, 40, 6, 11, 3, 8); }

TEST(AStar, CostEqualsDijkstraOnRandomMapsFinerMap) { compareWithDijkstra(0.25, 64, 5, 23, 1, 8); }

TEST(AStar, EnclosedGoalGivesNoPath) {
  auto& sh = shared();
  std::vector<uint8_t> cells(60 * 60, 0);
  // A closed ring of walls (one cell thick) around a 10 m x 10 m pocket at (15..25, 15..25) m.
  for (int i = 30; i <= 50; ++i) {
    cells[30 * 60 + i] = cells[50 * 60 + i] = cells[i * 60 + 30] = cells[i * 60 + 50] = 1;
  }
  const OccupancyGrid grid(60, 60, 0.5, 0, 0, cells);
  PlannerOptions blind = g2t::test::untimed();
  blind.informed.obstacle_distance = false;  // the search has to exhaust the reachable lattice
  Planner planner(sh.lib_lut, blind);
  const PlanResult r = planner.plan(grid, LatticeState{34, 40, 0, 1}, LatticeState{6, 10, 0, 1});
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_GT(r.stats.expanded, 10u);
  EXPECT_LT(r.stats.expanded, r.stats.evaluated_edges);
  // The obstacle-distance bound proves it up front: the goal's vertex is cut off from the start's.
  Planner informed(sh.lib_lut, g2t::test::untimed());
  const PlanResult q = informed.plan(grid, LatticeState{34, 40, 0, 1}, LatticeState{6, 10, 0, 1});
  EXPECT_EQ(q.status, PlanStatus::kNoPath);
  EXPECT_EQ(q.stats.expanded, 0u);
  EXPECT_TRUE(std::isinf(internal::Access::heuristic(informed).estimate(LatticeState{34, 40, 0, 1}, LatticeState{6, 10, 0, 1})));
}

TEST(AStar, InvalidStartAndGoal) {
  auto& sh = shared();
  std::vector<uint8_t> cells(40 * 40, 0);
  cells[20 * 40 + 23] = 1;  // under a rig at (10, 10) m heading 0 (trailer body)
  const OccupancyGrid grid(40, 40, 0.5, 0, 0, cells);
  Planner planner(sh.lib, g2t::test::untimed());
  EXPECT_EQ(planner.plan(grid, LatticeState{20, 20, 0, 1}, LatticeState{10, 30, 0, 1}).status,
            PlanStatus::kInvalidStart);
  EXPECT_EQ(planner.plan(grid, LatticeState{10, 30, 0, 1}, LatticeState{20, 20, 0, 1}).status,
            PlanStatus::kInvalidGoal);
  EXPECT_EQ(planner.plan(grid, LatticeState{1, 30, 0, 1}, LatticeState{10, 30, 0, 1}).status,
            PlanStatus::kInvalidStart) << "start partly outside the map";
  EXPECT_THROW(planner.plan(grid, LatticeState{10, 30, 16, 1}, LatticeState{10, 30, 0, 1}), std::invalid_argument);
}

TEST(AStar, LimitsGiveLimitReached) {
  auto& sh = shared();
  const OccupancyGrid grid = randomMap(60, 60, 0.5, 0, 1);
  PlannerOptions opt = g2t::test::untimed();
  opt.use_lookup_table = false;
  opt.limits.max_expansions = 50;
  Planner planner(sh.lib, opt);
  const PlanResult r = planner.plan(grid, LatticeState{15, 15, 0, 1}, LatticeState{45, 45, 8, 1});
  EXPECT_EQ(r.status, PlanStatus::kLimitReached);
  EXPECT_EQ(r.stats.expanded, 50u);
  opt.limits.max_expansions = 1'000'000;
  opt.limits.max_states = 200;
  Planner small(sh.lib, opt);
  const PlanResult m = small.plan(grid, LatticeState{15, 15, 0, 1}, LatticeState{45, 45, 8, 1});
  EXPECT_EQ(m.status, PlanStatus::kLimitReached);
  EXPECT_LE(m.stats.generated, 200u);
  opt.limits.max_states = 8'000'000;
  Planner unlimited(sh.lib, opt);
  EXPECT_EQ(unlimited.plan(grid, LatticeState{15, 15, 0, 1}, LatticeState{45, 45, 8, 1}).status, PlanStatus::kFound);
  // A budget beyond the clock's range is no deadline (it used to overflow into one in the past).
  for (const double huge : {1e12, 1e300, std::numeric_limits<double>::infinity()}) {
    opt.limits.max_time_s = huge;
    EXPECT_EQ(Planner(sh.lib, opt).plan(grid, LatticeState{15, 15, 0, 1}, LatticeState{45, 45, 8, 1}).status,
              PlanStatus::kFound) << huge;
  }
  opt.limits.expansion_cache_mb = -1.0;
  EXPECT_THROW(Planner(sh.lib, opt), std::invalid_argument);
}

TEST(AStar, StartEqualsGoalAndSnapping) {
  auto& sh = shared();
  const OccupancyGrid grid = randomMap(60, 60, 0.5, 0, 1);
  Planner planner(sh.lib, g2t::test::untimed());
  const PlanResult same = planner.plan(grid, LatticeState{20, 20, 0, 1}, LatticeState{20, 20, 0, 1});
  EXPECT_EQ(same.status, PlanStatus::kFound);
  EXPECT_EQ(same.cost, 0.0);
  EXPECT_EQ(same.path.size(), 1u);
  const PlanResult r = planner.plan(grid, ContinuousState{10.1, 9.9, 0.05, 0.0}, ContinuousState{14.0, 10.0, 0.0, 0.0});
  ASSERT_EQ(r.status, PlanStatus::kFound);
  EXPECT_EQ(r.start.state, (LatticeState{20, 20, 0, 1}));
  EXPECT_NEAR(r.start.offsets.position_m, std::hypot(0.1, 0.1), 1e-9);
  EXPECT_NEAR(r.start.offsets.heading_rad, -0.05, 1e-12);
  EXPECT_NEAR(r.cost, 4.0, 1e-9);  // two 2-step straights forward
}
