// Grid-aligned heading sets and the D4 symmetry group of the grid.
#include <gtest/gtest.h>

#include "g2t/model/lattice.hpp"

using namespace g2t::model;

TEST(Lattice, SixteenHeadingsAreThePapersSet) {
  const HeadingSet h = gridAlignedHeadings(16);
  ASSERT_EQ(h.size(), 16);
  const GridVec first[5] = {{1, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 1}};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(h.vectors[k], first[k]) << k;
  EXPECT_EQ(h.vectors[8], (GridVec{-1, 0}));
  EXPECT_EQ(h.vectors[15], (GridVec{2, -1}));
  for (int k = 1; k < 16; ++k) {
    const double step = std::remainder(h.angles[k] - h.angles[k - 1], 2 * M_PI);
    EXPECT_GT(step, 0.0) << "headings must be counter-clockwise";
  }
}

TEST(Lattice, OtherCounts) {
  EXPECT_EQ(gridAlignedHeadings(8).vectors[1], (GridVec{1, 1}));
  const HeadingSet h32 = gridAlignedHeadings(32);
  ASSERT_EQ(h32.size(), 32);
  EXPECT_EQ(h32.vectors[1], (GridVec{4, 1}));
  EXPECT_EQ(h32.vectors[4], (GridVec{1, 1}));
  EXPECT_EQ(gridAlignedHeadings(4).vectors[1], (GridVec{0, 1}));
  EXPECT_THROW(gridAlignedHeadings(12), std::invalid_argument);
  EXPECT_THROW(gridAlignedHeadings(0), std::invalid_argument);
}

TEST(Lattice, NearestHeading) {
  const HeadingSet h = gridAlignedHeadings(16);
  EXPECT_EQ(h.nearest(0.01), 0);
  EXPECT_EQ(h.nearest(2 * M_PI - 0.01), 0);
  EXPECT_EQ(h.nearest(M_PI), 8);
  EXPECT_EQ(h.nearest(-M_PI / 2), 12);
}

TEST(Lattice, SymmetriesMapHeadingSetOntoItself) {
  for (int count : {4, 8, 16, 32}) {
    const HeadingSet h = gridAlignedHeadings(count);
    for (const GridSymmetry& s : gridSymmetries()) {
      std::vector<bool> hit(count, false);
      for (int k = 0; k < count; ++k) {
        const int j = mapHeading(h, s, k);
        hit[j] = true;
        EXPECT_NEAR(std::remainder(s.applyAngle(h.angles[k]) - h.angles[j], 2 * M_PI), 0.0, 1e-12);
        EXPECT_EQ(mapHeading(h, s.inverse(), j), k);
      }
      for (bool b : hit) EXPECT_TRUE(b) << "not a bijection";
    }
  }
}

TEST(Lattice, GroupStructure) {
  const auto g = gridSymmetries();
  int reflections = 0;
  for (const auto& s : g) {
    reflections += s.reflects();
    const GridSymmetry id = s.compose(s.inverse());
    EXPECT_EQ(id.m00, 1);
    EXPECT_EQ(id.m11, 1);
    EXPECT_EQ(id.m01, 0);
    EXPECT_EQ(id.m10, 0);
  }
  EXPECT_EQ(reflections, 4);
  EXPECT_FALSE(g[0].reflects());
}
