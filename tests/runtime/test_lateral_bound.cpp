// LateralBound against exact free-space Dijkstra costs, from every start direction.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "g2t/runtime/heuristic.hpp"
#include "g2t/runtime/informed_heuristic.hpp"
#include "g2t/runtime/lateral_bound.hpp"
#include "reference.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;

namespace {

struct Counts {
  int compared = 0, above_euclid = 0;
};

// Every state within 14 m of cost of `from` (reached after `last`): no bound exceeds the exact cost.
void expectAdmissible(const PrimitiveSet& set, const std::vector<const LateralBound*>& bounds, const LatticeState& from,
                      int last, std::vector<Counts>& n) {
  const EuclideanHeuristic eu(set.library());
  const auto dist = synth::dijkstraAll(set, from, [](const LatticeState&, uint32_t) { return true; }, 30, 14.0,
                                       last == 0 ? 0 : (last == 1 ? 1 : -1));
  for (const auto& [k, c] : dist) {
    const LatticeState goal{std::get<0>(k), std::get<1>(k), static_cast<int16_t>(std::get<2>(k)),
                            static_cast<int16_t>(std::get<3>(k))};
    for (std::size_t i = 0; i < bounds.size(); ++i) {
      const double e = bounds[i]->estimate(from, last, goal);
      ASSERT_LE(e, c + 1e-9) << "inadmissible: P " << bounds[i]->maxOffset() << ", last " << last << ", from ("
                             << from.x << ", " << from.y << ", " << from.heading << ", " << from.alpha << ") to ("
                             << goal.x << ", " << goal.y << ", " << goal.heading << ", " << goal.alpha << "), exact "
                             << c;
      ++n[i].compared;
      if (e > eu.estimate(from, goal) + 0.5) ++n[i].above_euclid;
    }
  }
}

}  // namespace

TEST(LateralBound, AdmissibleFromEveryDirectionIncludingOffsetsBeyondP) {
  for (double bf : {1.5, 0.6}) {
    synth::SyntheticOptions o;
    o.backward_factor = bf;
    o.direction_switch_cost = 3.0;
    const g2t::schema::Library lib = synth::makeSyntheticLibrary(o);
    const PrimitiveSet set(lib);
    // P = 2 puts most reachable offsets beyond P (the boundary nodes' fan-out); 40 covers them all.
    const LateralBound narrow(set, 2), wide(set, 40);
    EXPECT_TRUE(narrow.symmetric());
    std::vector<Counts> n(2);
    for (const LatticeState from : {LatticeState{0, 0, 0, 1}, LatticeState{0, 0, 3, 0}, LatticeState{0, 0, 6, 2}}) {
      for (int last : {0, 1, 2}) expectAdmissible(set, {&narrow, &wide}, from, last, n);
    }
    for (const Counts& c : n) {
      EXPECT_GT(c.compared, 5000);
      EXPECT_GT(c.above_euclid, c.compared / 4) << "the bound should beat Euclid on many states";
    }
  }
}

TEST(LateralBound, AsymmetricSetUsesOneTablePerDirectionAndStaysAdmissible) {
  g2t::schema::Library lib = synth::makeSyntheticLibrary();
  int dropped = 0;
  for (auto& p : lib.primitives) {  // drop the turns out of heading 0 to the left: no longer rotation-closed
    if (!p.reduced_away && p.start_heading == 0 && p.end_heading == 1) {
      p.reduced_away = true;
      ++dropped;
    }
  }
  ASSERT_GT(dropped, 0);
  const PrimitiveSet set(lib);
  const LateralBound b(set, 8);
  EXPECT_FALSE(b.symmetric());
  std::vector<Counts> n(1);
  for (const LatticeState from : {LatticeState{0, 0, 0, 1}, LatticeState{0, 0, 4, 1}, LatticeState{0, 0, 12, 1}}) {
    for (int last : {0, 1, 2}) expectAdmissible(set, {&b}, from, last, n);
  }
  EXPECT_GT(n[0].compared, 3000);
}

TEST(LateralBound, ChargesTheLaneChangeThatTheDirectionalBoundMisses) {
  const g2t::schema::Library lib = synth::makeSyntheticLibrary();
  const PrimitiveSet set(lib);
  const LateralBound b(set, 40);
  const DirectionalBound d(set, 16);
  // Heading 0 (+x), straight, 4 m beside a goal 30 m ahead with the same heading: the trailer must turn
  // away and back. Far outside any look-up table.
  const LatticeState from{0, 0, 0, 1}, goal{60, 8, 0, 1};
  const double lat = b.estimate(from, 0, goal), dir = d.estimate(from, goal);
  EXPECT_GT(lat, dir + 0.2) << "lateral " << lat << " vs directional " << dir;
  // Same offset reached by a lateral-free path: no lane change, both bounds see the straight 30 m.
  EXPECT_NEAR(b.estimate(from, 0, LatticeState{60, 0, 0, 1}), 30.0, 1e-3);
}

TEST(LateralBound, SameBoundsForAnyThreadCount) {
  const g2t::schema::Library lib = synth::makeSyntheticLibrary();
  const PrimitiveSet set(lib);
  const LateralBound one(set, 12, 1), two(set, 12, 2);
  const DirectionalBound d1(set, 16, 1), d2(set, 16, 2);  // its construction is threaded the same way
  int finite = 0;
  for (int h = 0; h < set.headingCount(); h += 3) {
    for (int gh = 0; gh < set.headingCount(); gh += 5) {
      for (int x = -30; x <= 30; x += 7) {
        for (int y = -30; y <= 30; y += 5) {
          for (int last : {0, 1, 2}) {
            const LatticeState from{0, 0, static_cast<int16_t>(h), 0}, goal{x, y, static_cast<int16_t>(gh), 2};
            const double a = one.estimate(from, last, goal), b = two.estimate(from, last, goal);
            ASSERT_EQ(a, b) << "heading " << h << " -> " << gh << " at (" << x << ", " << y << "), last " << last;
            ASSERT_EQ(d1.estimate(from, goal, 0, last), d2.estimate(from, goal, 0, last));
            finite += std::isfinite(a) ? 1 : 0;
          }
        }
      }
    }
  }
  EXPECT_GT(finite, 1000);
}

TEST(LateralBound, RejectsBadOffsetRange) {
  const g2t::schema::Library lib = synth::makeSyntheticLibrary();
  const PrimitiveSet set(lib);
  EXPECT_THROW(LateralBound(set, 0), std::invalid_argument);
  EXPECT_THROW(LateralBound(set, 5000), std::invalid_argument);
}
