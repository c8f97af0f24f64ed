// Snapping continuous states onto the lattice and packing search states.
#include <gtest/gtest.h>

#include <set>

#include "g2t/runtime/astar.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;

TEST(LatticeState, SnapsToNearestStateAndReportsOffsets) {
  const auto lib = synth::makeSyntheticLibrary();
  const auto& L = lib.lattice;
  const SnapResult r = snapToLattice(L, {1.12, -0.8, 0.40, 0.05});
  EXPECT_EQ(r.state.x, 2);
  EXPECT_EQ(r.state.y, -2);
  EXPECT_EQ(r.state.heading, 1);  // (2, 1) at 0.4636 rad is nearest to 0.40
  EXPECT_EQ(r.state.alpha, 1);    // alpha_e = 0
  EXPECT_NEAR(r.offsets.position_m, std::hypot(0.12, 0.2), 1e-12);
  EXPECT_NEAR(r.offsets.heading_rad, L.heading_angles[1] - 0.40, 1e-12);
  EXPECT_NEAR(r.offsets.alpha_rad, -0.05, 1e-12);
}

TEST(LatticeState, HeadingWrapsAround) {
  const auto lib = synth::makeSyntheticLibrary();
  const SnapResult r = snapToLattice(lib.lattice, {0, 0, 2 * M_PI - 0.05, 0});
  EXPECT_EQ(r.state.heading, 0);
  EXPECT_NEAR(r.offsets.heading_rad, 0.05, 1e-12);
  const SnapResult b = snapToLattice(lib.lattice, {0, 0, -M_PI + 0.01, 0});
  EXPECT_EQ(b.state.heading, 8);
}

TEST(LatticeState, SnapRoundTripsLatticeStates) {
  const auto lib = synth::makeSyntheticLibrary();
  for (int h = 0; h < 16; ++h) {
    for (int a = 0; a < 3; ++a) {
      const LatticeState s{-7, 11, static_cast<int16_t>(h), static_cast<int16_t>(a)};
      const SnapResult r = snapToLattice(lib.lattice, toContinuous(lib.lattice, s));
      EXPECT_EQ(r.state, s);
      EXPECT_NEAR(r.offsets.position_m, 0.0, 1e-12);
    }
  }
}

TEST(LatticeState, RejectsBadInput) {
  const auto lib = synth::makeSyntheticLibrary();
  EXPECT_THROW(snapToLattice(lib.lattice, {NAN, 0, 0, 0}), std::invalid_argument);
  EXPECT_THROW(snapToLattice(lib.lattice, {0, 0, INFINITY, 0}), std::invalid_argument);
  EXPECT_THROW(snapToLattice(lib.lattice, {1e9, 0, 0, 0}), std::invalid_argument);
  g2t::schema::LatticeInfo empty;
  EXPECT_THROW(snapToLattice(empty, {0, 0, 0, 0}), std::invalid_argument);
}

TEST(LatticeState, PackedKeysAreDistinct) {
  std::set<uint64_t> keys;
  int n = 0;
  for (int x : {-(1 << 23) + 1, -5, 0, 3, (1 << 23) - 1}) {
    for (int y : {-(1 << 23) + 1, -1, 0, 7, (1 << 23) - 1}) {
      for (int h : {0, 15, 255}) {
        for (int a : {0, 2, 63}) {
          for (unsigned d : {0u, 1u, 2u}) {
            keys.insert(packSearchState({x, y, static_cast<int16_t>(h), static_cast<int16_t>(a)}, d));
            ++n;
          }
        }
      }
    }
  }
  EXPECT_EQ(static_cast<int>(keys.size()), n);
  EXPECT_EQ(keys.count(StateMap::kEmpty), 0u);
}
