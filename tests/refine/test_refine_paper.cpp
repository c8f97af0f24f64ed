// The refinement on the paper's maps with the paper library (G2T_LIBRARY or /work/libs/paper.h5; the
// tests skip with a message when it is absent - test_refine_tiny covers the same properties in CI).
// Every refined path is checked independently (refine_checks.hpp): RK4 re-simulation of its own
// steering profile from the start reaches the goal within 1e-3 m / 1e-3 rad and respects every bound,
// and a dense footprint test finds no collision.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "g2t/io/map_loader.hpp"
#include "g2t/io/scenario_loader.hpp"
#include "g2t/model/equilibrium.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "refine_checks.hpp"
#include "untimed.hpp"

namespace {
using namespace g2t;
using refine::testing::X;

std::string libraryPath() {
  const char* env = std::getenv("G2T_LIBRARY");
  return env && *env ? env : "/work/libs/paper.h5";
}

struct Paper {
  schema::Library lib;
  io::Scenario sc[3];
  runtime::OccupancyGrid grid[3];
};

const Paper* paper() {
  static std::unique_ptr<Paper> p = [] {
    std::unique_ptr<Paper> q;
    if (!std::filesystem::exists(libraryPath())) return q;
    q = std::make_unique<Paper>();
    q->lib = runtime::loadLibrary(libraryPath());
    const char* names[3] = {"open_area", "reverse_parking", "parking_lot"};
    for (int i = 0; i < 3; ++i) {
      q->sc[i] = io::loadScenario(std::string(G2T_SOURCE_DIR) + "/configs/scenarios/" + names[i] + ".scenario.yaml");
      q->grid[i] = io::loadMap(q->sc[i].map_path);
    }
    return q;
  }();
  return p.get();
}

#define REQUIRE_PAPER()                                                                               \
  const Paper* P = paper();                                                                           \
  if (!P) GTEST_SKIP() << "paper library " << libraryPath() << " not found (set G2T_LIBRARY); the tiny-library " \
                          "tests cover the refinement in CI"

runtime::VehicleState startOf(const schema::Library& lib, const io::ScenarioState& s) {
  return runtime::equilibriumState(lib.vehicle.geometry, s.x, s.y, s.heading, s.steering);
}
runtime::GoalPose goalOf(const io::ScenarioState& s) { return {s.x, s.y, s.heading, s.steering}; }

TEST(RefinePaper, OffLatticeStartsReachTheExactGoal) {
  REQUIRE_PAPER();
  runtime::Planner planner(P->lib, g2t::test::untimed());
  refine::Refiner refiner(P->lib, refine::testing::untimed());
  struct Offset {
    double dx, dy, dth, db3, db2, dalpha;
  };
  // Off-grid, between headings, joints up to 0.15 rad off their equilibrium, steering off. The third
  // start did not converge from the nearest lattice state on open_area (refine/README.md: lattice
  // candidates ahead of and behind the vehicle).
  const Offset offsets[] = {{0.23, -0.31, -0.19, 0.15, -0.15, 0.05}, {-0.4, 0.12, -0.1, -0.12, 0.1, -0.08},
                            {0.23, -0.31, 0.19, 0.15, -0.15, 0.05}};
  for (int i = 0; i < 3; ++i) {
    for (const Offset& o : offsets) {
      runtime::VehicleState s = startOf(P->lib, P->sc[i].start);
      s.x3 += o.dx, s.y3 += o.dy, s.theta3 += o.dth, s.beta3 += o.db3, s.beta2 += o.db2, s.alpha += o.dalpha;
      const runtime::GoalPose g = goalOf(P->sc[i].goal);
      SCOPED_TRACE(P->sc[i].name);
      const refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, P->grid[i], s, g);
      refine::testing::expectValidRefinedPlan(P->lib, P->grid[i], p, s, g);
      EXPECT_LT(p.refinement.start_error_m, 1e-6);
    }
  }
}

TEST(RefinePaper, OffGridGoal) {
  REQUIRE_PAPER();
  runtime::Planner planner(P->lib, g2t::test::untimed());
  refine::Refiner refiner(P->lib, refine::testing::untimed());
  for (int i : {0, 2}) {
    const runtime::VehicleState s = startOf(P->lib, P->sc[i].start);
    runtime::GoalPose g = goalOf(P->sc[i].goal);
    g.x3 += 0.21, g.y3 -= 0.17, g.theta3 += 0.07;
    SCOPED_TRACE(P->sc[i].name);
    refine::testing::expectValidRefinedPlan(P->lib, P->grid[i], refine::planAndRefine(planner, &refiner, P->grid[i], s, g), s, g);
  }
}

TEST(RefinePaper, OnTheLatticeTheObjectiveDoesNotIncrease) {
  REQUIRE_PAPER();
  runtime::Planner planner(P->lib, g2t::test::untimed());
  refine::Refiner refiner(P->lib, refine::testing::untimed());
  for (int i = 0; i < 3; ++i) {
    const runtime::VehicleState s = startOf(P->lib, P->sc[i].start);
    const runtime::GoalPose g = goalOf(P->sc[i].goal);
    const refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, P->grid[i], s, g);
    SCOPED_TRACE(P->sc[i].name);
    refine::testing::expectValidRefinedPlan(P->lib, P->grid[i], p, s, g);
    EXPECT_LE(p.refinement.refined_objective, p.refinement.lattice_objective);
    EXPECT_LE(p.refinement.refined_cost, p.lattice.cost + 1e-6);
  }
}

TEST(RefinePaper, NoCollisionFreeRefinementKeepsTheLatticePlan) {
  REQUIRE_PAPER();
  runtime::Planner planner(P->lib, g2t::test::untimed());
  refine::Refiner refiner(P->lib, refine::testing::untimed());
  // Reverse parking with a post beside the slot: the lattice goal's trailer (x <= 61.3 m) is clear of it
  // (x >= 61.5 m), the exact goal 0.24 m to the right (it snaps back to x = 60 m) would overlap it.
  const runtime::OccupancyGrid& base = P->grid[1];
  std::vector<uint8_t> cells = base.cells();
  for (int iy = base.cellY(77.0); iy <= base.cellY(86.0); ++iy)
    for (int ix = base.cellX(61.5); ix <= base.cellX(61.7); ++ix) cells[static_cast<std::size_t>(iy) * base.width() + ix] = 1;
  const runtime::OccupancyGrid grid(base.width(), base.height(), base.resolution(), base.originX(), base.originY(), cells);
  const runtime::VehicleState s = startOf(P->lib, P->sc[1].start);
  runtime::GoalPose g = goalOf(P->sc[1].goal);
  g.x3 += 0.24;
  const refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, grid, s, g);
  ASSERT_EQ(p.status, "found") << p.reason;
  EXPECT_EQ(p.refinement.status, refine::RefineStatus::kFailed);
  EXPECT_FALSE(p.refinement.reason.empty());
  EXPECT_EQ(&p.path(), &p.lattice.path);  // the lattice plan is what is returned
  EXPECT_FALSE(p.lattice.path.empty());
  EXPECT_NEAR(p.refinement.goal_error_m, 0.24, 1e-6);  // the offset that remains at the goal
}

TEST(RefinePaper, TwoThreadsGiveTheSingleThreadResults) {
  REQUIRE_PAPER();
  auto run = [&](int i) {
    runtime::Planner planner(P->lib, g2t::test::untimed());
    refine::Refiner refiner(P->lib, refine::testing::untimed());
    runtime::VehicleState s = startOf(P->lib, P->sc[i].start);
    s.x3 += 0.2, s.beta3 += 0.05;
    return refine::planAndRefine(planner, &refiner, P->grid[i], s, goalOf(P->sc[i].goal));
  };
  const refine::RefinedPlan a0 = run(0), a1 = run(1);
  refine::RefinedPlan b0, b1;
  std::thread t0([&] { b0 = run(0); }), t1([&] { b1 = run(1); });
  t0.join();
  t1.join();
  for (const auto& [a, b] : {std::pair{&a0, &b0}, std::pair{&a1, &b1}}) {
    ASSERT_EQ(a->refinement.status, b->refinement.status);
    ASSERT_EQ(a->refinement.controls.size(), b->refinement.controls.size());
    for (std::size_t k = 0; k < a->refinement.controls.size(); ++k) {
      EXPECT_EQ(a->refinement.controls[k].u, b->refinement.controls[k].u);
      EXPECT_EQ(a->refinement.controls[k].duration_m, b->refinement.controls[k].duration_m);
    }
    EXPECT_EQ(a->refinement.iterations, b->refinement.iterations);
  }
}

}  // namespace

// The start noted in refine/README.md: from the nearest lattice state the interior point stalls (iteration
// limit, violation ~5e-5); planAndRefine then tries lattice states ahead of / behind the vehicle, and the
// refined plan starts from one of them.
TEST(RefinePaper, LatticeCandidatesRescueANonConvergingStart) {
  REQUIRE_PAPER();
  runtime::Planner planner(P->lib, g2t::test::untimed());
  refine::RefineOptions no_candidates = refine::testing::untimed();
  no_candidates.lattice_candidates = 0;
  refine::Refiner nearest_only(P->lib, no_candidates), refiner(P->lib, refine::testing::untimed());
  runtime::VehicleState s = startOf(P->lib, P->sc[0].start);
  s.x3 += 0.23, s.y3 -= 0.31, s.theta3 += 0.19, s.beta3 += 0.15, s.beta2 -= 0.15, s.alpha += 0.05;
  const runtime::GoalPose g = goalOf(P->sc[0].goal);
  const refine::RefinedPlan a = refine::planAndRefine(planner, &nearest_only, P->grid[0], s, g);
  const refine::RefinedPlan b = refine::planAndRefine(planner, &refiner, P->grid[0], s, g);
  refine::testing::expectValidRefinedPlan(P->lib, P->grid[0], b, s, g);
  ASSERT_FALSE(a.lattice.motions.empty());
  if (a.refinement.status != refine::RefineStatus::kRefined) {
    EXPECT_NE(a.lattice.motions.front().from, b.lattice.motions.front().from) << "refined from another lattice start";
    EXPECT_GT(b.refinement.iterations, a.refinement.iterations) << "the failed attempt counts";
  } else {
    EXPECT_EQ(a.lattice.motions.front().from, b.lattice.motions.front().from) << "no candidate needed";
  }
}
