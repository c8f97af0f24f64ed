// One PlanningContext shared by several planning threads: every thread's plans must equal the plans of a
// single planner, exactly (status, cost, motions, expansions). Run under ThreadSanitizer by the CI's TSan
// stage (ctest label `threaded`).
#include <gtest/gtest.h>

#include <memory>
#include <random>
#include <thread>

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "heuristic_table.hpp"
#include "synthetic_library.hpp"
#include "untimed.hpp"

using namespace g2t::runtime;

namespace {

struct Scenario {
  OccupancyGrid grid;
  LatticeState start, goal;
};

// Random obstacles on a map of `res` m whose origin is offset by (ox, oy) m.
OccupancyGrid randomMap(double size_m, double res, double ox, double oy, int blocks, unsigned seed) {
  const int n = static_cast<int>(size_m / res);
  std::mt19937 rng(seed);
  std::vector<uint8_t> cells(static_cast<std::size_t>(n) * n, 0);
  const int w_max = static_cast<int>(3.0 / res);
  for (int b = 0; b < blocks; ++b) {
    const int w = 1 + static_cast<int>(rng() % w_max), h = 1 + static_cast<int>(rng() % w_max);
    const int x0 = static_cast<int>(rng() % static_cast<unsigned>(n - w)), y0 = static_cast<int>(rng() % static_cast<unsigned>(n - h));
    for (int y = y0; y < y0 + h; ++y) {
      for (int x = x0; x < x0 + w; ++x) cells[static_cast<std::size_t>(y) * n + x] = 1;
    }
  }
  return OccupancyGrid(n, n, res, ox, oy, std::move(cells));
}

struct Shared {
  g2t::schema::Library lib = [] {
    g2t::schema::Library l = synth::makeSyntheticLibrary();
    const PrimitiveSet set(l);
    l.heuristic = synth::buildHeuristicTable(set, 4, 16.0);
    return l;
  }();
  PlanningContext context{lib};
  std::vector<Scenario> scenarios;
  Shared() {
    // Maps of several resolutions and origin offsets (checker-aligned and derived checker grids).
    const struct { double res, ox, oy; } maps[] = {{0.25, 0, 0}, {0.5, 0, 0}, {0.1, 0.03, -0.07}, {0.2, 0.13, 0.05}};
    Planner probe(context, g2t::test::untimed());
    unsigned seed = 1;
    for (const auto& m : maps) {
      const OccupancyGrid grid = randomMap(30.0, m.res, m.ox, m.oy, 8, seed++);
      const CollisionChecker& checker = internal::Access::checkerFor(probe, grid);
      std::mt19937 rng(seed * 7);
      auto freeState = [&] {
        for (;;) {
          const LatticeState s{static_cast<int32_t>(4 + rng() % 52), static_cast<int32_t>(4 + rng() % 52),
                               static_cast<int16_t>(rng() % 16), 1};
          if (checker.stateFree(s)) return s;
        }
      };
      for (int q = 0; q < 3; ++q) {
        const LatticeState s = freeState(), g = freeState();
        scenarios.push_back({grid, s, g});
      }
    }
  }
};
Shared& shared() {
  static Shared s;
  return s;
}

void expectSame(const PlanResult& a, const PlanResult& b, std::size_t i) {
  EXPECT_EQ(a.status, b.status) << "scenario " << i;
  EXPECT_EQ(a.cost, b.cost) << "scenario " << i;
  EXPECT_EQ(a.stats.expanded, b.stats.expanded) << "scenario " << i;
  EXPECT_EQ(a.stats.evaluated_edges, b.stats.evaluated_edges) << "scenario " << i;
  ASSERT_EQ(a.motions.size(), b.motions.size()) << "scenario " << i;
  for (std::size_t k = 0; k < a.motions.size(); ++k) {
    EXPECT_EQ(a.motions[k].primitive, b.motions[k].primitive) << "scenario " << i;
    EXPECT_EQ(a.motions[k].from, b.motions[k].from) << "scenario " << i;
  }
}

void planConcurrently(int threads) {
  Shared& sh = shared();
  const std::size_t n = sh.scenarios.size();
  std::vector<PlanResult> reference(n);
  {
    Planner single(sh.context, g2t::test::untimed());
    for (std::size_t i = 0; i < n; ++i) reference[i] = single.plan(sh.scenarios[i].grid, sh.scenarios[i].start, sh.scenarios[i].goal);
  }
  int found = 0;
  for (const PlanResult& r : reference) found += r.status == PlanStatus::kFound;
  ASSERT_GE(found, static_cast<int>(n) / 2) << "too few plans found for the test to mean much";
  // Every thread plans every scenario, each starting at another one (so threads plan different maps at
  // once), twice round (the second round hits the per-map caches).
  std::vector<std::vector<PlanResult>> got(threads, std::vector<PlanResult>(2 * n));
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    pool.emplace_back([&, t] {
      Planner planner(sh.context, g2t::test::untimed());
      for (std::size_t k = 0; k < 2 * n; ++k) {
        const std::size_t i = (k + static_cast<std::size_t>(t) * 3) % n;
        got[t][k] = planner.plan(sh.scenarios[i].grid, sh.scenarios[i].start, sh.scenarios[i].goal);
      }
    });
  }
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < threads; ++t) {
    for (std::size_t k = 0; k < 2 * n; ++k) expectSame(got[t][k], reference[(k + static_cast<std::size_t>(t) * 3) % n], k);
  }
}

}  // namespace

TEST(SharedContext, TwoThreadsGiveTheSingleThreadPlans) { planConcurrently(2); }
TEST(SharedContext, FourThreadsGiveTheSingleThreadPlans) { planConcurrently(4); }

TEST(SharedContext, OwnsASharedLibraryAndOutlivesTheCallersCopy) {
  const Scenario& sc = shared().scenarios.front();
  auto lib = std::make_shared<const g2t::schema::Library>(shared().lib);
  const PlanningContext owning(lib);
  lib.reset();  // the context keeps it alive
  Planner a(owning, g2t::test::untimed()), b(shared().context, g2t::test::untimed());
  const PlanResult ra = a.plan(sc.grid, sc.start, sc.goal), rb = b.plan(sc.grid, sc.start, sc.goal);
  expectSame(ra, rb, 0);
  EXPECT_THROW(PlanningContext(std::shared_ptr<const g2t::schema::Library>()), std::invalid_argument);
  ContextOptions bad;
  bad.checker_resolution_m = 0.3;  // does not divide the 0.5 m lattice
  EXPECT_THROW(PlanningContext(shared().lib, bad), std::invalid_argument);
}
