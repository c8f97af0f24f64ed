// The heading-aware obstacle bound (runtime/src/heading_obstacle_bound.hpp, issue 15) against the
// exhaustive Dijkstra (reference.cpp) on small yard maps: for every pair of a Dijkstra source s and a goal
// g, the bound built for g (guided towards one start, with a full and a tiny node budget) never exceeds
// the Dijkstra cost from s to g (also for s reached by a forward / backward motion), and is +infinity only where Dijkstra finds no way. The planner with the
// bound forced on from the first expansion (heading_obstacle_after = 1) is covered by test_yard_bounds.
// Also the staged search's other no_path proof, the goal's backward-reachable set (backward_reach.hpp),
// against the same Dijkstra.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <random>

#include "axle_clearance.hpp"
#include "backward_reach.hpp"
#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "heading_obstacle_bound.hpp"
#include "reference.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;

namespace {

const g2t::schema::Library& library() {
  static const g2t::schema::Library lib = g2t::runtime::synth::makeSyntheticLibrary();
  return lib;
}

OccupancyGrid corridor() {
  // 36 m x 12 m at 0.25 m, 0.5 m border; walls from alternating sides reaching 40 % across: the rig swings.
  const double res = 0.25;
  const int nx = 144, ny = 48;
  std::vector<uint8_t> c(static_cast<std::size_t>(nx) * ny, 0);
  auto fill = [&](double x0, double y0, double x1, double y1) {
    for (int j = static_cast<int>(y0 / res); j < static_cast<int>(std::ceil(y1 / res)) && j < ny; ++j)
      for (int i = static_cast<int>(x0 / res); i < static_cast<int>(std::ceil(x1 / res)) && i < nx; ++i)
        c[static_cast<std::size_t>(j) * nx + i] = 1;
  };
  fill(0, 0, 36, 0.5);
  fill(0, 11.5, 36, 12);
  fill(0, 0, 0.5, 12);
  fill(35.5, 0, 36, 12);
  const double reach = 4.8;
  for (int k = 0; k < 3; ++k) {
    const double x = 9.0 + 8.0 * k;
    if (k % 2 == 0) fill(x, 0, x + 0.5, reach);
    else fill(x, 12.0 - reach, x + 0.5, 12.0);
  }
  return OccupancyGrid(nx, ny, res, 0.0, 0.0, c);
}

// 30 m x 20 m: an open room (x < 14 m) joined to a goal room (x > 22 m, y > 14 m) only by a 1.6 m wide
// corridor with a right-angle corner - wider than the 1.2 m trailer (the axle's eroded map stays connected)
// but far too narrow to turn the 4 m trailer through the corner.
OccupancyGrid cornerRooms() {
  const double res = 0.25;
  const int nx = 120, ny = 80;
  std::vector<uint8_t> c(static_cast<std::size_t>(nx) * ny, 1);
  auto clear = [&](double x0, double y0, double x1, double y1) {
    for (int j = static_cast<int>(std::lround(y0 / res)); j < static_cast<int>(std::lround(y1 / res)); ++j)
      for (int i = static_cast<int>(std::lround(x0 / res)); i < static_cast<int>(std::lround(x1 / res)); ++i)
        c[static_cast<std::size_t>(j) * nx + i] = 0;
  };
  clear(0.5, 0.5, 14.0, 19.5);   // start room
  clear(14.0, 9.25, 25.5, 10.75);  // corridor along x (1.5 m of free cells, 1.6 m between wall faces at most)
  clear(24.0, 9.25, 25.5, 14.0);   // corridor along y
  clear(22.0, 14.0, 29.5, 19.5);   // goal room
  return OccupancyGrid(nx, ny, res, 0.0, 0.0, c);
}

LatticeState freeState(std::mt19937& rng, const CollisionChecker& c, int x0, int x1, int y0, int y1) {
  for (;;) {
    const LatticeState s{x0 + static_cast<int32_t>(rng() % (x1 - x0)), y0 + static_cast<int32_t>(rng() % (y1 - y0)),
                         static_cast<int16_t>(rng() % 16), static_cast<int16_t>(rng() % 3)};
    if (c.stateFree(s)) return s;
  }
}

struct Tally {
  int finite = 0, infinite = 0, infinite_full = 0, tight = 0;  // infinite_full: with the full budget
};

struct Region {
  int x0, x1, y0, y1;  // lattice cells, half-open
};

void check(const OccupancyGrid& grid, unsigned seed, Region from, Region to, Tally& t) {
  const g2t::schema::Library& lib = library();
  PlannerOptions o;
  o.limits.max_time_s = 1e9;
  Planner planner(lib, o);
  const CollisionChecker& checker = internal::Access::checkerFor(planner, grid);
  const PrimitiveSet& set = internal::Access::primitives(planner);
  detail::AxleClearanceMap clearance(lib.vehicle.footprint.trailer);
  ASSERT_GT(clearance.radius(), 0.0);
  const OccupancyGrid& eroded = clearance.prepare(checker);
  const double scale = std::min(1.0, lib.cost.backward_factor);
  // With the corner disks on a second eroded map, as the planner builds it.
  detail::AxleClearanceMap corner_map(detail::kCornerDiskRadius_m);
  const OccupancyGrid& corners = corner_map.prepare(checker);
  detail::HeadingObstacleBound bound(set, lib.vehicle.footprint.trailer, clearance.radius(), scale,
                                     detail::kCornerDiskRadius_m);
  ASSERT_GT(bound.cornerRadius(), 0.0) << "the corner disks should fit the synthetic rig's bodies";
  std::mt19937 rng(seed);
  std::vector<LatticeState> sources;
  std::vector<std::map<synth::Key, double>> dist;
  const auto free = [&](const LatticeState& s, uint32_t m) { return checker.motionFree(s, m); };
  for (int i = 0; i < 3; ++i) {
    sources.push_back(freeState(rng, checker, from.x0, from.x1, from.y0, from.y1));
    dist.push_back(synth::dijkstraAll(set, sources.back(), free, 100000));
  }
  // Source 1 reached by a forward / a backward motion (the bound's nodes carry the last direction: a
  // first motion the other way pays the switch).
  std::vector<std::map<synth::Key, double>> dist_after;
  for (int last = 1; last <= 2; ++last) dist_after.push_back(synth::dijkstraAll(set, sources[1], free, 100000, 1e300, last));
  for (int gi = 0; gi < 6; ++gi) {
    const LatticeState goal = freeState(rng, checker, to.x0, to.x1, to.y0, to.y1);
    for (const std::size_t budget : {std::size_t{1'000'000}, std::size_t{4}}) {
      ASSERT_TRUE(bound.compute(eroded, sources[0], goal, budget, std::chrono::steady_clock::time_point::max(), &corners));
      for (std::size_t si = 0; si < sources.size(); ++si) {
        const auto it = dist[si].find({goal.x, goal.y, goal.heading, goal.alpha});
        const double b = bound.lowerBound(sources[si]);
        if (it == dist[si].end()) {
          if (std::isinf(b)) {
            ++t.infinite;
            if (budget > 4) ++t.infinite_full;
          }
          continue;
        }
        ++t.finite;
        EXPECT_LE(b, it->second + 1e-9) << "seed " << seed << " goal " << gi << " source " << si << " budget "
                                        << budget;
        if (b >= 0.8 * it->second) ++t.tight;
      }
      for (int last = 1; last <= 2; ++last) {
        const auto it = dist_after[last - 1].find({goal.x, goal.y, goal.heading, goal.alpha});
        if (it == dist_after[last - 1].end()) continue;
        ++t.finite;
        EXPECT_LE(bound.lowerBound(sources[1], last), it->second + 1e-9)
            << "seed " << seed << " goal " << gi << " after direction " << last << " budget " << budget;
      }
      // Sources 1 and 2 are not the start the search was guided to: they read the frontier part of the
      // bound (F - h) unless settled. The goal itself is 0.
      EXPECT_EQ(bound.lowerBound(goal), 0.0);
    }
  }
}

}  // namespace

TEST(YardHeadingBound, NeverExceedsDijkstraInCorridor) {
  Tally t;
  check(corridor(), 3, {2, 16, 1, 23}, {2, 70, 1, 23}, t);
  EXPECT_GT(t.finite, 5);
  EXPECT_GT(t.tight, 0) << "the bound never came near the cost";
}

TEST(YardHeadingBound, ProvesTightCornerUnreachable) {
  Tally t;
  check(cornerRooms(), 5, {2, 26, 2, 38}, {46, 58, 30, 38}, t);
  EXPECT_EQ(t.finite, 0) << "the goal room should be out of reach for the rig";
  // With the full budget the backward search runs dry: every goal proved unreachable. (A tiny budget may
  // prove it too: the goal room leaves the relaxed lattice few motions.)
  EXPECT_EQ(t.infinite_full, 18) << "the bound should prove every goal in the far room unreachable";
  EXPECT_GE(t.infinite, t.infinite_full);
  // The planner's staged search builds it after heading_obstacle_after expansions and stops there; without
  // it A* would exhaust the start room (~50 k states).
  PlannerOptions o;
  o.limits.max_time_s = 1e9;
  Planner planner(library(), o);
  const OccupancyGrid grid = cornerRooms();
  const CollisionChecker& checker = internal::Access::checkerFor(planner, grid);
  std::mt19937 rng(11);
  const LatticeState start = freeState(rng, checker, 2, 26, 2, 38), goal = freeState(rng, checker, 46, 58, 30, 38);
  const PlanResult r = planner.plan(grid, start, goal);
  EXPECT_EQ(r.status, PlanStatus::kNoPath);
  EXPECT_LE(r.stats.expanded, o.informed.heading_obstacle_after);
}

TEST(YardHeadingBound, OffWithoutErosionRadius) {
  const g2t::schema::Library& lib = library();
  const PrimitiveSet set(lib);
  detail::HeadingObstacleBound bound(set, lib.vehicle.footprint.trailer, 0.0, 1.0);
  const OccupancyGrid grid = corridor();
  EXPECT_FALSE(bound.compute(grid, {4, 4, 0, 0}, {60, 4, 0, 0}, 1000));
  EXPECT_EQ(bound.lowerBound({4, 4, 0, 0}), 0.0);
}

TEST(YardHeadingBound, RefusesMapWhoseCellsDoNotDivideTheLattice) {
  // The disk centres are kept only as offsets into the map's cells, which needs lattice resolution / cell
  // size to be an integer (the planner's checker grid always is); any other map gets no bound (0), not a
  // wrong one.
  const g2t::schema::Library& lib = library();
  const PrimitiveSet set(lib);
  detail::HeadingObstacleBound bound(set, lib.vehicle.footprint.trailer, 0.6, 1.0);
  const double res = 0.3;
  ASSERT_GT(std::abs(lib.lattice.resolution_m / res - std::round(lib.lattice.resolution_m / res)), 1e-6);
  const OccupancyGrid free_map(120, 60, res, 0.0, 0.0, std::vector<uint8_t>(120 * 60, 0));
  const LatticeState start{4, 4, 0, 0}, goal{40, 4, 0, 0};
  EXPECT_FALSE(bound.compute(free_map, start, goal, 1000));
  EXPECT_FALSE(bound.valid());
  EXPECT_EQ(bound.lowerBound(start), 0.0);
  // The same map at 0.25 m cells is taken.
  const OccupancyGrid aligned(144, 72, 0.25, 0.0, 0.0, std::vector<uint8_t>(144 * 72, 0));
  EXPECT_TRUE(bound.compute(aligned, start, goal, 1000));
}

namespace {

// backwardReach against the forward Dijkstra from three sources to six goals: with a budget above the
// region's states it says kReached exactly where Dijkstra reaches the goal and kSealed elsewhere; with a
// tiny budget it never claims kSealed for a reachable goal. Returns the numbers of reached and sealed pairs.
std::pair<int, int> checkBackwardReach(const OccupancyGrid& grid, unsigned seed, Region from, Region to) {
  PlannerOptions o;
  o.limits.max_time_s = 1e9;
  Planner planner(library(), o);
  const CollisionChecker& checker = internal::Access::checkerFor(planner, grid);
  const PrimitiveSet& set = internal::Access::primitives(planner);
  const auto free = [&](const LatticeState& s, uint32_t m) { return checker.motionFree(s, m); };
  const auto never = std::chrono::steady_clock::time_point::max();
  std::mt19937 rng(seed);
  int sealed = 0, reached = 0;
  for (int si = 0; si < 3; ++si) {
    const LatticeState source = freeState(rng, checker, from.x0, from.x1, from.y0, from.y1);
    const auto dist = synth::dijkstraAll(set, source, free, 100000);
    for (int gi = 0; gi < 6; ++gi) {
      const LatticeState goal = freeState(rng, checker, to.x0, to.x1, to.y0, to.y1);
      const bool reachable = dist.count({goal.x, goal.y, goal.heading, goal.alpha}) != 0 || source == goal;
      std::size_t found = 0;
      const detail::BackwardReach full = detail::backwardReach(set, checker, source, goal, 10'000'000, never, &found);
      EXPECT_EQ(full, reachable ? detail::BackwardReach::kReached : detail::BackwardReach::kSealed)
          << "seed " << seed << " source " << si << " goal " << gi << " (" << found << " states)";
      if (full == detail::BackwardReach::kSealed) ++sealed;
      if (full == detail::BackwardReach::kReached) ++reached;
      const detail::BackwardReach tiny = detail::backwardReach(set, checker, source, goal, 3, never);
      if (reachable) {
        EXPECT_NE(tiny, detail::BackwardReach::kSealed) << "seed " << seed << " goal " << gi;
      }
      EXPECT_EQ(detail::backwardReach(set, checker, goal, goal, 1, never), detail::BackwardReach::kReached)
          << "the empty plan from the goal itself";
    }
  }
  return {reached, sealed};
}

}  // namespace

TEST(YardBackwardReach, AgreesWithDijkstraInCorridor) {
  const auto [reached, sealed] = checkBackwardReach(corridor(), 7, {2, 16, 1, 23}, {2, 70, 1, 23});
  EXPECT_GT(reached, 5);
  EXPECT_EQ(reached + sealed, 18);
}

TEST(YardBackwardReach, SealsTheGoalRoomBehindTheTightCorner) {
  EXPECT_EQ(checkBackwardReach(cornerRooms(), 5, {2, 26, 2, 38}, {46, 58, 30, 38}), std::make_pair(0, 18));
}

TEST(YardBackwardReach, PlannerDecidesSealedGoalAfterTheFirstStage) {
  // A sealed corridor goal that the search without the check rejects only after more than the first
  // stage's expansions (with the heading-aware bound and without); with the check, budget above the goal's
  // backward-reachable set, the staged search decides no_path at the trigger.
  const OccupancyGrid grid = corridor();
  PlannerOptions o;
  o.limits.max_time_s = 1e9;
  o.informed.heading_obstacle_after = 50;
  o.informed.backward_reach_states = 1'000'000;
  o.informed.backward_reach_first = 0;  // the check before the search: PlannerDecidesSealedGoalAtOnce
  PlannerOptions off = o;
  off.informed.backward_reach_states = 0;
  off.informed.heading_obstacle_nodes = 0;
  PlannerOptions bound_only = o;
  bound_only.informed.backward_reach_states = 0;
  Planner planner(library(), o), plain(library(), off), with_bound(library(), bound_only);
  const CollisionChecker& checker = internal::Access::checkerFor(planner, grid);
  const PrimitiveSet& set = internal::Access::primitives(planner);
  std::mt19937 rng(7);
  int decided = 0;
  for (int tried = 0; tried < 200 && decided == 0; ++tried) {
    const LatticeState start = freeState(rng, checker, 2, 16, 1, 23), goal = freeState(rng, checker, 2, 70, 1, 23);
    if (detail::backwardReach(set, checker, start, goal, 1'000'000, std::chrono::steady_clock::time_point::max()) !=
        detail::BackwardReach::kSealed) {
      continue;
    }
    const PlanResult p = plain.plan(grid, start, goal);
    ASSERT_EQ(p.status, PlanStatus::kNoPath);
    const PlanResult b = with_bound.plan(grid, start, goal);
    ASSERT_EQ(b.status, PlanStatus::kNoPath);
    // Decided without a long search, or by the heading-aware bound: not this check's case.
    if (p.stats.expanded <= o.informed.heading_obstacle_after || b.stats.expanded <= o.informed.heading_obstacle_after) {
      continue;
    }
    const PlanResult r = planner.plan(grid, start, goal);
    EXPECT_EQ(r.status, PlanStatus::kNoPath);
    EXPECT_EQ(r.stats.expanded, o.informed.heading_obstacle_after);
    ++decided;
  }
  EXPECT_EQ(decided, 1) << "no sealed goal needed a search to be rejected";
}

TEST(YardBackwardReach, PlannerDecidesSealedGoalAtOnce) {
  // The default planner checks the goal's backward-reachable set before searching: every sealed corridor
  // pair whose set fits backward_reach_first is no_path with no expansion; the same pairs without the
  // checks (and without the heading-aware bound) are no_path too, after a search.
  const OccupancyGrid grid = corridor();
  PlannerOptions o;
  o.limits.max_time_s = 1e9;
  PlannerOptions off = o;
  off.informed.backward_reach_first = 0;
  off.informed.backward_reach_states = 0;
  off.informed.heading_obstacle_nodes = 0;
  Planner planner(library(), o), plain(library(), off);
  const CollisionChecker& checker = internal::Access::checkerFor(planner, grid);
  const PrimitiveSet& set = internal::Access::primitives(planner);
  std::mt19937 rng(7);
  int at_once = 0;
  for (int tried = 0; tried < 60; ++tried) {
    const LatticeState start = freeState(rng, checker, 2, 16, 1, 23), goal = freeState(rng, checker, 2, 70, 1, 23);
    std::size_t found = 0;
    const detail::BackwardReach br = detail::backwardReach(set, checker, start, goal, o.informed.backward_reach_first,
                                                           std::chrono::steady_clock::time_point::max(), &found);
    const PlanResult r = planner.plan(grid, start, goal), p = plain.plan(grid, start, goal);
    EXPECT_EQ(r.status, p.status) << "pair " << tried;
    if (br != detail::BackwardReach::kSealed) continue;
    EXPECT_EQ(r.status, PlanStatus::kNoPath);
    EXPECT_EQ(r.stats.expanded, 0u);
    EXPECT_EQ(planner.plan(grid, goal, goal).status, PlanStatus::kFound) << "a sealed goal is its own plan";
    if (p.stats.expanded > 0) ++at_once;
  }
  EXPECT_GT(at_once, 0) << "no sealed pair needed a search without the check";
}
