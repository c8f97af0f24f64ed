// The bounds added for cluttered yards (issue 15) against the exhaustive Dijkstra (reference.cpp) on
// small instances of the yard classes: corridors with alternating walls, gates, rooms with openings
// narrower and wider than the trailer, random rectangles. Checked: the heuristic at the start never exceeds
// the Dijkstra cost (admissibility), A* returns exactly that cost, and found / no_path agree.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "g2t/runtime/collision_checker.hpp"
#include "heuristic_table.hpp"
#include "reference.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;

namespace {

struct Shared {
  g2t::schema::Library lib = [] {
    g2t::schema::Library l = synth::makeSyntheticLibrary();
    const PrimitiveSet set(l);
    l.heuristic = synth::buildHeuristicTable(set, 4, 16.0);
    return l;
  }();
};
Shared& shared() {
  static Shared s;
  return s;
}

/// A map of w x h m at `res` m with a 0.5 m border; `fill(x0, y0, x1, y1)` marks a box in metres.
struct MapBuilder {
  int nx, ny;
  double res;
  std::vector<uint8_t> cells;
  MapBuilder(double w, double h, double r)
      : nx(static_cast<int>(std::lround(w / r))), ny(static_cast<int>(std::lround(h / r))), res(r),
        cells(static_cast<std::size_t>(nx) * ny, 0) {
    fill(0, 0, w, 0.5);
    fill(0, h - 0.5, w, h);
    fill(0, 0, 0.5, h);
    fill(w - 0.5, 0, w, h);
  }
  void fill(double x0, double y0, double x1, double y1, uint8_t v = 1) {
    for (int j = std::max(0, static_cast<int>(std::floor(y0 / res))); j < std::min(ny, static_cast<int>(std::ceil(y1 / res))); ++j) {
      for (int i = std::max(0, static_cast<int>(std::floor(x0 / res))); i < std::min(nx, static_cast<int>(std::ceil(x1 / res))); ++i) {
        cells[static_cast<std::size_t>(j) * nx + i] = v;
      }
    }
  }
  OccupancyGrid grid() const { return OccupancyGrid(nx, ny, res, 0.0, 0.0, cells); }
};

LatticeState freeState(std::mt19937& rng, const CollisionChecker& c, int x0, int x1, int y0, int y1) {
  for (;;) {
    const LatticeState s{x0 + static_cast<int32_t>(rng() % (x1 - x0)), y0 + static_cast<int32_t>(rng() % (y1 - y0)),
                         static_cast<int16_t>(rng() % 16), static_cast<int16_t>(rng() % 3)};
    if (c.stateFree(s)) return s;
  }
}

struct Counts {
  int found = 0, unreachable = 0;
};

/// For `starts` random free starts in the x-range [sx0, sx1) and `goals` goals in [gx0, gx1) (lattice
/// cells, full height): every planner's outcome and cost equal Dijkstra's, the heuristic at the start is
/// at most the cost. Counts go to `n`.
void compare(const OccupancyGrid& grid, unsigned seed, int starts, int goals, int sx0, int sx1, int gx0, int gx1,
             Counts& n) {
  auto& sh = shared();
  PlannerOptions untimed;  // no wall-clock limit: the searches are bounded by expansions, not by load
  untimed.limits.max_time_s = 1e9;
  Planner ours(sh.lib, untimed);
  PlannerOptions fine_opt = untimed;
  fine_opt.informed.obstacle_coarsening = 1;
  Planner fine(sh.lib, fine_opt);
  PlannerOptions staged_opt = untimed;  // the heading-aware obstacle bound from the first expansion on
  staged_opt.informed.heading_obstacle_after = 1;
  Planner staged(sh.lib, staged_opt);
  PlannerOptions w_opt = untimed;  // bounded-suboptimal mode
  w_opt.suboptimality_bound = 1.5;
  Planner weighted(sh.lib, w_opt);
  const CollisionChecker& checker = internal::Access::checkerFor(ours, grid);  // valid while ours plans on grid
  const double r = sh.lib.lattice.resolution_m;
  const int ny = static_cast<int>(grid.height() * grid.resolution() / r);
  std::mt19937 rng(seed);
  for (int si = 0; si < starts; ++si) {
    const LatticeState start = freeState(rng, checker, sx0, sx1, 0, ny);
    const auto dist = synth::dijkstraAll(
        internal::Access::primitives(ours), start, [&](const LatticeState& s, uint32_t m) { return checker.motionFree(s, m); }, 100000);
    for (int gi = 0; gi < goals; ++gi) {
      const LatticeState goal = freeState(rng, checker, gx0, gx1, 0, ny);
      const auto it = dist.find({goal.x, goal.y, goal.heading, goal.alpha});
      const PlanResult wr = weighted.plan(grid, start, goal);
      EXPECT_EQ(wr.suboptimality_bound, 1.5);
      if (it == dist.end()) {
        EXPECT_EQ(wr.status, PlanStatus::kNoPath);
      } else {
        ASSERT_EQ(wr.status, PlanStatus::kFound);
        EXPECT_LE(wr.cost, 1.5 * it->second + 1e-9) << "weighted A* beyond its bound";
        EXPECT_GE(wr.cost, it->second - 1e-9);
      }
      for (Planner* p : {&ours, &fine, &staged}) {
        const PlanResult res = p->plan(grid, start, goal);
        const double h = internal::Access::heuristic(*p).estimate(start, goal);
        if (it == dist.end()) {
          EXPECT_EQ(res.status, PlanStatus::kNoPath) << "seed " << seed;
          ++n.unreachable;
          continue;
        }
        ASSERT_EQ(res.status, PlanStatus::kFound) << toString(res.status) << " seed " << seed;
        EXPECT_NEAR(res.cost, it->second, 1e-6) << (p == &ours ? "default" : p == &fine ? "fine field" : "heading bound") << " A* not optimal";
        EXPECT_LE(h, it->second + 1e-9) << "heuristic not admissible at the start";
        EXPECT_EQ(res.suboptimality_bound, 1.0);
        ++n.found;
      }
    }
  }
}

}  // namespace

// Walls from alternating sides, each reaching 40 % across a 12 m corridor: the rig has to swing.
TEST(YardBounds, CorridorWithAlternatingWallsEqualsDijkstra) {
  MapBuilder m(36.0, 12.0, 0.25);
  for (int k = 0; k < 3; ++k) {
    const double x = 9.0 + 8.0 * k;
    if (k % 2 == 0) m.fill(x, 0, x + 0.5, 4.8);
    else m.fill(x, 7.2, x + 0.5, 12.0);
  }
  Counts n;
  compare(m.grid(), 5, 1, 8, 2, 14, 56, 70, n);
  EXPECT_GT(n.found, 8);
}

// A wall across the map with a 2 m gate (the synthetic trailer is 1.2 m wide).
TEST(YardBounds, GateEqualsDijkstra) {
  MapBuilder m(30.0, 16.0, 0.25);
  m.fill(14.5, 0, 15.5, 7.0);
  m.fill(14.5, 9.0, 15.5, 16.0);
  Counts n;
  compare(m.grid(), 7, 2, 6, 2, 24, 36, 58, n);
  EXPECT_GT(n.found, 4);
}

// Random rectangles (about 10 % of a 20 m x 20 m map).
TEST(YardBounds, RandomRectanglesEqualsDijkstra) {
  MapBuilder m(20.0, 20.0, 0.25);
  std::mt19937 rng(3);
  for (int b = 0; b < 10; ++b) {
    const double w = 1.0 + (rng() % 8) * 0.25, h = 1.0 + (rng() % 8) * 0.25;
    const double x = 1.0 + (rng() % 64) * 0.25, y = 1.0 + (rng() % 64) * 0.25;
    m.fill(x, y, x + w, y + h);
  }
  Counts n;
  compare(m.grid(), 21, 2, 6, 2, 38, 2, 38, n);
  EXPECT_GT(n.found, 8);
}

// A room whose only opening (0.9 m) is narrower than the 1.2 m trailer: the axle-clearance components
// prove every goal inside unreachable without expanding a state; a 2.5 m opening lets the rig in, and
// A* then agrees with Dijkstra.
TEST(YardBounds, RoomBehindNarrowOpeningIsNoPathAtOnce) {
  auto& sh = shared();
  for (const double gap : {0.9, 2.5}) {
    MapBuilder m(30.0, 14.0, 0.25);
    m.fill(15.0, 0, 15.5, 14.0);      // wall between the open half and the room
    m.fill(15.0, 6.0, 15.5, 6.0 + gap, 0);  // its opening
    const OccupancyGrid grid = m.grid();
    PlannerOptions untimed;  // no wall-clock limit (see compare())
    untimed.limits.max_time_s = 1e9;
    Planner ours(sh.lib, untimed);
    const CollisionChecker& checker = internal::Access::checkerFor(ours, grid);  // valid while ours plans on grid
    std::mt19937 rng(13);
    const LatticeState start = freeState(rng, checker, 2, 26, 0, 28);
    const auto dist = synth::dijkstraAll(
        internal::Access::primitives(ours), start, [&](const LatticeState& s, uint32_t mo) { return checker.motionFree(s, mo); }, 100000);
    int unreachable = 0, found = 0;
    for (int gi = 0; gi < 6; ++gi) {
      const LatticeState goal = freeState(rng, checker, 34, 58, 0, 28);
      const auto it = dist.find({goal.x, goal.y, goal.heading, goal.alpha});
      const PlanResult r = ours.plan(grid, start, goal);
      if (it == dist.end()) {
        EXPECT_EQ(r.status, PlanStatus::kNoPath);
        if (gap < 1.2) {
          EXPECT_EQ(r.stats.expanded, 0u) << "not proved up front";
        }
        ++unreachable;
      } else {
        ASSERT_EQ(r.status, PlanStatus::kFound);
        EXPECT_NEAR(r.cost, it->second, 1e-6);
        ++found;
      }
    }
    if (gap < 1.2) {
      EXPECT_EQ(unreachable, 6);
    } else {
      EXPECT_GT(found, 0);
    }
  }
}

TEST(YardBounds, SuboptimalityBoundIsChecked) {
  for (const double w : {0.99, 0.0, -1.0, std::nan(""), HUGE_VAL}) {
    PlannerOptions o;
    o.limits.max_time_s = 1e9;
    o.suboptimality_bound = w;
    EXPECT_THROW(Planner(shared().lib, o), std::invalid_argument) << w;
  }
}
