// The posing rule and its D4 reduction: counts, symmetry of the whole set, canonical round trips.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "g2t/factory/targets.hpp"

using namespace g2t::factory;

namespace {
FactoryConfig paper() { return loadConfig(std::string(G2T_SOURCE_DIR) + "/configs/paper.yaml"); }
}  // namespace

TEST(Targets, PaperLatticeHasSevenCanonicalStarts) {
  const auto lat = makeLattice(paper());
  EXPECT_EQ(lat.headingCount(), 16);
  EXPECT_EQ(lat.alphaCount(), 3);
  const auto starts = canonicalStarts(lat);
  // Heading 0 and the diagonal keep a reflection (alpha_e -> -alpha_e): 2 classes each; (2,1): 3.
  ASSERT_EQ(starts.size(), 7u);
  EXPECT_EQ(starts[0], (StartClass{0, 0}));
}

TEST(Targets, ForwardSetIsSymmetricAndEveryStartHasPrimitives) {
  const FactoryConfig c = paper();
  const auto lat = makeLattice(c);
  const ForwardPlan plan = planForward(c, lat);
  std::set<Transition> set;
  std::map<std::pair<int, int>, int> per_start;
  for (const auto& u : plan.primitives) {
    set.insert(u.transition);
    ++per_start[{u.transition.start_heading, u.transition.start_alpha}];
  }
  EXPECT_EQ(set.size(), plan.primitives.size());
  EXPECT_EQ(per_start.size(), 48u);
  for (const auto& s : g2t::model::gridSymmetries()) {
    for (const auto& t : set) EXPECT_TRUE(set.count(transform(t, s, lat))) << "set not closed under a symmetry";
  }
  // Roughly 8x fewer problems to solve than primitives (orbits of D4).
  EXPECT_LT(plan.ocps.size() * 6, plan.primitives.size());
  for (const auto& u : plan.primitives) {
    EXPECT_EQ(transform(plan.ocps[u.ocp], g2t::model::gridSymmetries()[u.symmetry], lat), u.transition);
  }
}

TEST(Targets, RuleEndsStraightMotionsOnTheHeadingLine) {
  const FactoryConfig c = paper();
  const auto lat = makeLattice(c);
  int straight = 0;
  for (const auto& t : posedTransitions(c, lat, {1, 1})) {  // heading (2,1), alpha_e = 0
    if (t.dk == 0 && t.end_alpha == 1) {  // straight to straight
      EXPECT_EQ(t.dx * 1, t.dy * 2) << "straight target off the (2,1) line";
      EXPECT_GT(t.dx, 0);
      ++straight;
    }
  }
  EXPECT_EQ(straight, static_cast<int>(c.primitives.levels.size()));  // one per level: the loop checked something
}

TEST(Targets, TighterLevelsEndCloser) {
  const FactoryConfig c = paper();
  const auto lat = makeLattice(c);
  std::map<std::pair<int, int>, std::map<int, double>> dist;  // (dk, end alpha) -> level -> distance
  for (const auto& t : posedTransitions(c, lat, {0, 1})) dist[{t.dk, t.end_alpha}][t.level] = std::hypot(t.dx, t.dy);
  // Every posed (dk, end alpha) pair of the config is there: the loop below cannot pass on nothing.
  EXPECT_EQ(dist.size(), c.primitives.heading_changes.size() * c.lattice.alpha_e.size());
  for (const auto& [k, by_level] : dist) {
    EXPECT_EQ(by_level.size(), c.primitives.levels.size()) << "levels collapsed for dk " << k.first;
    double prev = 1e9;
    for (const auto& [level, d] : by_level) {
      EXPECT_LT(d, prev) << "dk " << k.first << " level " << level;
      prev = d;
    }
  }
}
