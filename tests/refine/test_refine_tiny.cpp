// The refinement on a library the test builds itself (tests/data/tiny_factory.yaml: 4 headings, straight
// moves and 90-degree turns, forward and backward), so that it runs in CI without /work/libs. The same
// independent checks as test_refine_paper: RK4 re-simulation of the plan's steering profile from the
// off-lattice start ends within 1e-3 m / 1e-3 rad of the off-grid goal, bounds hold, a dense footprint
// test finds no collision; an unreachable exact goal keeps the lattice plan with status failed; two
// threads refining at once give the single-thread results.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

#include "g2t/factory/build.hpp"
#include "g2t/model/equilibrium.hpp"
#include "refine_checks.hpp"
#include "untimed.hpp"

namespace {
using namespace g2t;
using refine::testing::X;

const schema::Library& tiny() {
  static const schema::Library lib = [] {
    factory::FactoryConfig c = factory::loadConfig(std::string(G2T_SOURCE_DIR) + "/tests/data/tiny_factory.yaml");
    factory::BuildOptions o;
    o.workers = 1;
    o.worker_executable = G2T_FACTORY_EXE;
    return factory::buildLibrary(c, o);
  }();
  return lib;
}

/// An empty 100 m x 100 m yard at 0.25 m with a wall along its border; `block` adds an occupied strip.
/// (The tiny library turns by 90 degrees over 32 m x 32 m and goes straight in 6 m steps.)
runtime::OccupancyGrid yard(bool block = false) {
  const int n = 400;
  std::vector<uint8_t> cells(n * n, 0);
  for (int i = 0; i < n; ++i) cells[i] = cells[(n - 1) * n + i] = cells[i * n] = cells[i * n + n - 1] = 1;
  if (block) {  // just beside the lattice goal's trailer, on its left (its side is at x = 56.7 m)
    for (int iy = static_cast<int>(62.0 / 0.25); iy < static_cast<int>(72.0 / 0.25); ++iy)
      for (int ix = static_cast<int>(56.0 / 0.25); ix < static_cast<int>(56.5 / 0.25); ++ix) cells[iy * n + ix] = 1;
  }
  return runtime::OccupancyGrid(n, n, 0.25, 0.0, 0.0, cells);
}

runtime::VehicleState offStart(const schema::Library& lib) {
  runtime::VehicleState s = runtime::equilibriumState(lib.vehicle.geometry, 20.0, 20.0, 0.0, 0.0);
  s.x3 += 0.21, s.y3 -= 0.17, s.theta3 += 0.12, s.beta3 += 0.15, s.beta2 -= 0.1, s.alpha += 0.05;
  return s;
}
const runtime::GoalPose kGoal{58.13, 64.22, M_PI / 2 + 0.04, 0.0};

TEST(RefineTiny, OffLatticeStartToOffGridGoal) {
  const schema::Library& lib = tiny();
  const runtime::OccupancyGrid grid = yard();
  runtime::Planner planner(lib, g2t::test::untimed());
  refine::Refiner refiner(lib, refine::testing::untimed());
  const runtime::VehicleState s = offStart(lib);
  const refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, grid, s, kGoal);
  refine::testing::expectValidRefinedPlan(lib, grid, p, s, kGoal);
  EXPECT_GT(p.lattice.start.offsets.position_m + std::abs(p.lattice.start.offsets.heading_rad), 0.1);  // really off-lattice
}

TEST(RefineTiny, OnTheLatticeTheObjectiveDoesNotIncrease) {
  const schema::Library& lib = tiny();
  const runtime::OccupancyGrid grid = yard();
  runtime::Planner planner(lib, g2t::test::untimed());
  refine::Refiner refiner(lib, refine::testing::untimed());
  const runtime::VehicleState s = runtime::equilibriumState(lib.vehicle.geometry, 20.0, 20.0, 0.0, 0.0);
  const runtime::GoalPose g{58.0, 64.0, M_PI / 2, 0.0};
  const refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, grid, s, g);
  refine::testing::expectValidRefinedPlan(lib, grid, p, s, g);
  EXPECT_LE(p.refinement.refined_objective, p.refinement.lattice_objective);
  EXPECT_LE(p.refinement.refined_cost, p.lattice.cost + 1e-6);
}

TEST(RefineTiny, NoCollisionFreeRefinementKeepsTheLatticePlan) {
  const schema::Library& lib = tiny();
  const runtime::OccupancyGrid grid = yard(true);
  runtime::Planner planner(lib, g2t::test::untimed());
  refine::Refiner refiner(lib, refine::testing::untimed());
  // The exact goal 0.24 m to the left snaps back to x = 58 m, whose trailer (x >= 56.7 m) is clear of the
  // block (x < 56.5 m); the exact goal's trailer (x >= 56.46 m) overlaps it.
  const runtime::GoalPose g{57.76, 64.0, M_PI / 2, 0.0};
  const refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, grid, offStart(lib), g);
  ASSERT_EQ(p.status, "found") << p.reason;
  EXPECT_EQ(p.refinement.status, refine::RefineStatus::kFailed);
  EXPECT_FALSE(p.refinement.reason.empty());
  EXPECT_EQ(&p.path(), &p.lattice.path);
  EXPECT_FALSE(p.lattice.path.empty());
  EXPECT_NEAR(p.refinement.goal_error_m, 0.24, 1e-9);  // the offset that remains at the goal
}

TEST(RefineTiny, InvalidStatesAreRefusedWithAReason) {
  const schema::Library& lib = tiny();
  const runtime::OccupancyGrid grid = yard();
  runtime::Planner planner(lib, g2t::test::untimed());
  refine::Refiner refiner(lib, refine::testing::untimed());
  runtime::VehicleState s = offStart(lib);
  s.alpha = 1.0;
  refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, grid, s, kGoal);
  EXPECT_EQ(p.status, "invalid_start");
  EXPECT_NE(p.reason.find("alpha"), std::string::npos) << p.reason;
  s = offStart(lib);
  s.beta2 = 1.7;
  EXPECT_EQ(refine::planAndRefine(planner, &refiner, grid, s, kGoal).status, "invalid_start");
  s.beta2 = std::nan("");
  EXPECT_EQ(refine::planAndRefine(planner, &refiner, grid, s, kGoal).status, "invalid_start");
  runtime::GoalPose g = kGoal;
  g.alpha_e = 0.6;  // within alpha_max but without a circular equilibrium
  p = refine::planAndRefine(planner, &refiner, grid, offStart(lib), g);
  EXPECT_EQ(p.status, "invalid_goal");
  EXPECT_FALSE(p.reason.empty());
  // The snapping planner refuses a steering beyond the limit too (it used to snap 1.0 rad to a lattice value).
  const runtime::PlanResult r = planner.plan(grid, runtime::ContinuousState{20, 20, 0, 1.0}, runtime::ContinuousState{58, 64, M_PI / 2, 0});
  EXPECT_EQ(r.status, runtime::PlanStatus::kInvalidStart);
  EXPECT_FALSE(r.reason.empty());
}

TEST(RefineTiny, InvalidTrustRegionOptionsAreRefusedWithTheirName) {
  const schema::Library& lib = tiny();
  auto message = [&](const refine::RefineOptions& o) {
    try {
      refine::Refiner r(lib, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  refine::RefineOptions o;
  o.trust_region_start_factor = 0.5;  // narrower near the start than elsewhere
  EXPECT_NE(message(o).find("trust_region_start_factor = 0.5"), std::string::npos) << message(o);
  o = {};
  o.trust_region_start_m = -1.0;
  EXPECT_NE(message(o).find("trust_region_start_m = -1"), std::string::npos) << message(o);
  o = {};
  o.trust_region_start_taper_m = -2.0;
  EXPECT_NE(message(o).find("trust_region_start_taper_m = -2"), std::string::npos) << message(o);
  o = {};
  o.trust_region_m = 0.0;
  EXPECT_NE(message(o).find("trust_region_m = 0"), std::string::npos) << message(o);
  o = {};
  o.max_time_s = 0.0;
  EXPECT_NE(message(o).find("max_time_s = 0"), std::string::npos) << message(o);
  o.max_time_s = std::nan("");
  EXPECT_NE(message(o).find("max_time_s"), std::string::npos) << message(o);
  o.max_time_s = std::numeric_limits<double>::infinity();  // no budget
  EXPECT_EQ(message(o), "");
  o = {};
  o.step_forward_m = -0.5;
  EXPECT_NE(message(o).find("step_forward_m = -0.5"), std::string::npos) << message(o);
  EXPECT_EQ(message(refine::RefineOptions{}), "");
}

TEST(RefineTiny, AnExhaustedTimeBudgetKeepsTheLatticePlan) {
  const schema::Library& lib = tiny();
  const runtime::OccupancyGrid grid = yard();
  runtime::Planner planner(lib, g2t::test::untimed());
  refine::RefineOptions o;
  o.max_time_s = 1e-9;  // over before the first iteration
  refine::Refiner refiner(lib, o);
  const runtime::VehicleState s = offStart(lib);
  const refine::RefinedPlan p = refine::planAndRefine(planner, &refiner, grid, s, kGoal);
  ASSERT_EQ(p.status, "found") << p.reason;
  EXPECT_EQ(p.refinement.status, refine::RefineStatus::kFailed);
  EXPECT_NE(p.refinement.reason.find("time budget"), std::string::npos) << p.refinement.reason;
  EXPECT_EQ(&p.path(), &p.lattice.path);
  EXPECT_FALSE(p.lattice.path.empty());
  EXPECT_GT(p.refinement.start_error_m, 0.1);  // the offsets that remain are reported
  // A deadline given directly: one in the past fails the same way; without a budget it refines.
  refine::Refiner plain(lib, refine::testing::untimed());
  const auto past = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const refine::RefineResult late = plain.refine(grid, s, kGoal, p.lattice.motions, p.lattice.cost, past);
  EXPECT_EQ(late.status, refine::RefineStatus::kFailed);
  EXPECT_NE(late.reason.find("time budget"), std::string::npos) << late.reason;
  EXPECT_EQ(plain.refine(grid, s, kGoal, p.lattice.motions, p.lattice.cost).status, refine::RefineStatus::kRefined);
}

TEST(RefineTiny, TwoThreadsGiveTheSingleThreadResults) {
  const schema::Library& lib = tiny();
  const runtime::OccupancyGrid grid = yard();
  auto run = [&](double dy) {
    runtime::Planner planner(lib, g2t::test::untimed());
    refine::Refiner refiner(lib, refine::testing::untimed());
    runtime::VehicleState s = offStart(lib);
    s.y3 += dy;
    return refine::planAndRefine(planner, &refiner, grid, s, kGoal);
  };
  const refine::RefinedPlan a0 = run(0.0), a1 = run(0.1);
  refine::RefinedPlan b0, b1;
  std::thread t0([&] { b0 = run(0.0); }), t1([&] { b1 = run(0.1); });
  t0.join();
  t1.join();
  for (const auto& [a, b] : {std::pair{&a0, &b0}, std::pair{&a1, &b1}}) {
    ASSERT_EQ(a->refinement.status, refine::RefineStatus::kRefined) << a->refinement.reason;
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
