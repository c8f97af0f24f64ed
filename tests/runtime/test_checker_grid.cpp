// The collision checker's grid for maps of any resolution and origin (runtime/src/checker_grid.hpp):
// conservative (every point of an occupied map cell, and every point off the map, lies in an occupied
// checker cell), exact for an aligned map, and plans on such maps do not collide on the map itself.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "checker_grid.hpp"
#include "g2t/runtime/planner.hpp"
#include "reference.hpp"
#include "synthetic_library.hpp"
#include "untimed.hpp"

using namespace g2t::runtime;

namespace {

OccupancyGrid randomCells(int w, int h, double res, double ox, double oy, double fill, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> cells(static_cast<std::size_t>(w) * h);
  for (auto& c : cells) c = (rng() % 1000) < fill * 1000 ? 1 : 0;
  return OccupancyGrid(w, h, res, ox, oy, std::move(cells));
}

// The checker cell (closed squares) containing world point p: all indices whose closed cell holds it.
bool someOccupiedCheckerCellHolds(const OccupancyGrid& cg, double x, double y) {
  const double fx = (x - cg.originX()) / cg.resolution(), fy = (y - cg.originY()) / cg.resolution();
  for (int ix = static_cast<int>(std::floor(fx)) - 1; ix <= static_cast<int>(std::floor(fx)) + 1; ++ix) {
    for (int iy = static_cast<int>(std::floor(fy)) - 1; iy <= static_cast<int>(std::floor(fy)) + 1; ++iy) {
      if (fx < ix - 1e-12 || fx > ix + 1 + 1e-12 || fy < iy - 1e-12 || fy > iy + 1 + 1e-12) continue;
      if (cg.occupied(ix, iy)) return true;
    }
  }
  return false;
}

}  // namespace

TEST(CheckerGrid, EveryPointOfAnOccupiedMapCellIsInAnOccupiedCheckerCell) {
  const auto never = std::chrono::steady_clock::time_point::max();
  const struct { double res, ox, oy, c; } cases[] = {
      {0.05, 0.013, -0.021, 0.25}, {0.1, 0.0, 0.05, 0.25}, {0.07, -1.234, 3.21, 0.25},
      {0.5, 0.1, 0.2, 0.25},       {1.0, -0.3, 0.0, 0.25}, {0.025, 0.0125, 0.006, 0.125}};
  unsigned seed = 3;
  for (const auto& k : cases) {
    // About one occupied map cell in 30 checker cells' worth of area, so that free checker cells remain.
    const double fill = std::min(0.1, (k.res / k.c) * (k.res / k.c) / 30.0);
    const OccupancyGrid map = randomCells(97, 83, k.res, k.ox, k.oy, fill, seed++);
    const auto cg = detail::conservativeCheckerGrid(map, k.c, never);
    ASSERT_TRUE(cg);
    EXPECT_EQ(cg->resolution(), k.c);
    EXPECT_NEAR(cg->originX() / k.c, std::round(cg->originX() / k.c), 1e-9);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int occupied_points = 0;
    for (int iy = -2; iy < map.height() + 2; ++iy) {
      for (int ix = -2; ix < map.width() + 2; ++ix) {
        if (!map.occupied(ix, iy)) continue;
        // Corners, edge midpoints and random interior points of the (closed) cell.
        for (int s = 0; s < 12; ++s) {
          const double a = s < 3 ? 0.5 * s : u(rng), b = s < 3 ? 1.0 - 0.5 * s : (s < 6 ? 0.5 * (s - 3) : u(rng));
          const double x = map.originX() + (ix + a) * k.res, y = map.originY() + (iy + b) * k.res;
          ++occupied_points;
          ASSERT_TRUE(someOccupiedCheckerCellHolds(*cg, x, y))
              << "map cell (" << ix << ", " << iy << ") of " << k.res << " m, point (" << x << ", " << y << ")";
        }
      }
    }
    EXPECT_GT(occupied_points, 100);
    // Not everything is occupied: free checker cells exist inside the map.
    std::size_t free_cells = 0;
    for (uint8_t c : cg->cells()) free_cells += c == 0;
    EXPECT_GT(free_cells, 0u) << k.res;
  }
}

TEST(CheckerGrid, AlignedMapsAreUnchanged) {
  const auto never = std::chrono::steady_clock::time_point::max();
  const OccupancyGrid map = randomCells(40, 30, 0.25, -2.5, 1.0, 0.2, 9);
  EXPECT_TRUE(detail::isCheckerAligned(map, 0.25));
  EXPECT_FALSE(detail::isCheckerAligned(map, 0.125));
  const auto cg = detail::conservativeCheckerGrid(map, 0.25, never);
  ASSERT_TRUE(cg);
  EXPECT_EQ(cg->cells(), map.cells());
  EXPECT_EQ(cg->originX(), -2.5);
  // A 0.05 m map aligned with the checker grid: a checker cell is occupied exactly when one of its 25 cells is.
  const OccupancyGrid fine = randomCells(50, 50, 0.05, 0.0, 0.0, 0.01, 10);
  const auto cf = detail::conservativeCheckerGrid(fine, 0.25, never);
  ASSERT_TRUE(cf);
  ASSERT_EQ(cf->width(), 10);
  for (int j = 0; j < 10; ++j) {
    for (int i = 0; i < 10; ++i) {
      bool any = false;
      for (int y = 5 * j; y < 5 * j + 5; ++y) for (int x = 5 * i; x < 5 * i + 5; ++x) any = any || fine.occupied(x, y);
      EXPECT_EQ(cf->occupied(i, j), any) << i << ", " << j;
    }
  }
  // A deadline already past gives nothing.
  EXPECT_FALSE(detail::conservativeCheckerGrid(fine, 0.25, std::chrono::steady_clock::now() - std::chrono::seconds(1)));
}

TEST(CheckerGrid, PlansOnOffsetFineMapsDoNotCollideOnTheMap) {
  const g2t::schema::Library lib = synth::makeSyntheticLibrary();
  const PlanningContext context(lib);
  Planner planner(context, g2t::test::untimed());
  int found = 0;
  for (const double res : {0.05, 0.1}) {
    const int n = static_cast<int>(30.0 / res);
    std::vector<uint8_t> cells(static_cast<std::size_t>(n) * n, 0);
    // A wall with a gap, across the middle of the map (x = 14.5..15.5 m, gap at y = 12..18 m).
    for (int iy = 0; iy < n; ++iy) {
      for (int ix = 0; ix < n; ++ix) {
        const double x = (ix + 0.5) * res, y = (iy + 0.5) * res;
        if (x > 14.5 && x < 15.5 && (y < 12.0 || y > 18.0)) cells[static_cast<std::size_t>(iy) * n + ix] = 1;
      }
    }
    const OccupancyGrid grid(n, n, res, 0.037, -0.061, cells);
    const PlanResult r = planner.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
    ASSERT_EQ(r.status, PlanStatus::kFound) << res;
    ++found;
    EXPECT_FALSE(synth::pathCollides(grid, lib.vehicle, r.path, 0.01)) << "path collides on the " << res << " m map";
    // A repeated plan on the same map reuses its preparation.
    const PlanResult again = planner.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
    EXPECT_EQ(again.cost, r.cost);
    EXPECT_LT(again.map_prepare_s, r.map_prepare_s + 1e-3);
  }
  EXPECT_EQ(found, 2);
}

TEST(CheckerGrid, MaxTimeBoundsThePreparationToo) {
  // No wall-clock measurement (the preparation step's own deadline is tested above with one already
  // past): a budget of 1 ns, far below any preparation of this 4 M-cell map, must give the limit, not a
  // plan, and the same query without the budget a plan.
  const int n = 2000;  // 100 m of 0.05 m cells, off the checker grid
  const OccupancyGrid grid(n, n, 0.05, 0.01, 0.01, std::vector<uint8_t>(static_cast<std::size_t>(n) * n, 0));
  const g2t::schema::Library lib = synth::makeSyntheticLibrary();
  const PlanningContext context(lib);
  SearchOptions tight;
  tight.limits.max_time_s = 1e-9;
  Planner planner(context, tight);
  const PlanResult r = planner.plan(grid, LatticeState{20, 20, 0, 1}, LatticeState{60, 20, 0, 1});
  EXPECT_EQ(r.status, PlanStatus::kLimitReached);
  Planner patient(context, g2t::test::untimed());
  EXPECT_EQ(patient.plan(grid, LatticeState{20, 20, 0, 1}, LatticeState{60, 20, 0, 1}).status, PlanStatus::kFound);
}

TEST(SafetyMargin, ClearanceIsALowerBoundAndTheMarginKeepsItsDistance) {
  const g2t::schema::Library lib = synth::makeSyntheticLibrary();
  const auto& fp = lib.vehicle.footprint;
  const double half_width = 0.5 * std::max({fp.trailer.width, fp.dolly.width, fp.truck.width});
  // A corridor along y = 10 m: a wall whose lower edge is `gap` m beside the widest body of a rig driving
  // straight along it (trailer axle at y = 10, heading 0), on a 0.1 m map off the checker grid.
  const double gap = 1.5, res = 0.1;
  const int nx = 400, ny = 250;
  std::vector<uint8_t> cells(static_cast<std::size_t>(nx) * ny, 0);
  const double ox = 0.03, oy = 0.0, wall_y = 10.0 + half_width + gap;
  for (int iy = 0; iy < ny; ++iy) {
    if (oy + iy * res < wall_y - 1e-9) continue;
    for (int ix = 0; ix < nx; ++ix) cells[static_cast<std::size_t>(iy) * nx + ix] = 1;
  }
  const OccupancyGrid grid(nx, ny, res, ox, oy, cells);
  const LatticeState start{12, 20, 0, 1}, goal{50, 20, 0, 1};
  for (const double margin : {0.0, 1.0}) {
    PlannerOptions opt = g2t::test::untimed();
    opt.footprint.margin_m = margin;
    Planner planner(lib, opt);
    const PlanResult r = planner.plan(grid, start, goal);
    ASSERT_EQ(r.status, PlanStatus::kFound) << margin;
    // The straight plan keeps `gap` to the wall; the figure is a lower bound within 3.6 checker cells.
    const double c = planner.context().checkerResolution();
    EXPECT_LE(r.clearance_m, gap + 1e-9) << margin;
    EXPECT_GE(r.clearance_m, gap - (1.5 * std::sqrt(2.0) + 1.5) * c) << margin;
  }
  // A margin wider than the gap: the start itself is too close.
  PlannerOptions wide = g2t::test::untimed();
  wide.footprint.margin_m = gap + 0.3;
  EXPECT_EQ(Planner(lib, wide).plan(grid, start, goal).status, PlanStatus::kInvalidStart);
  wide.footprint.margin_m = -0.1;
  EXPECT_THROW(Planner(lib, wide), std::invalid_argument);
}
