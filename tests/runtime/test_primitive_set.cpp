// Building the search's primitive set from a library, and the runtime's consistency validation.
#include <gtest/gtest.h>

#include "g2t/runtime/primitive_set.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;
using g2t::schema::Direction;

namespace {
// Expects construction to throw std::invalid_argument whose message contains `needle`.
void expectRejected(const g2t::schema::Library& lib, const std::string& needle) {
  try {
    PrimitiveSet set(lib);
    FAIL() << "accepted a library that should fail with '" << needle << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(PrimitiveSet, GroupsEveryApplicablePrimitiveByStart) {
  const auto lib = synth::makeSyntheticLibrary();
  const PrimitiveSet set(lib);
  EXPECT_EQ(set.size(), lib.primitives.size());
  std::size_t total = 0;
  for (int h = 0; h < 16; ++h) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(set.motionsEnd(h, a), set.motionsBegin(h, a)) << "no motion from " << h << ", " << a;
      for (uint32_t m = set.motionsBegin(h, a); m < set.motionsEnd(h, a); ++m) {
        const auto& p = lib.primitives[set.motions()[m].primitive];
        EXPECT_EQ(p.start_heading, h);
        EXPECT_EQ(p.start_alpha, a);
        const Motion& mo = set.motions()[m];
        EXPECT_EQ(mo.dx, p.dx);
        EXPECT_EQ(mo.dy, p.dy);
        EXPECT_EQ(mo.end_heading, p.end_heading);
        EXPECT_EQ(mo.end_alpha, p.end_alpha);
        EXPECT_EQ(mo.direction, static_cast<int>(p.direction));
        EXPECT_EQ(mo.cost, p.cost);
        ++total;
      }
    }
  }
  EXPECT_EQ(total, set.size());
  // Each primitive appears exactly once.
  std::vector<int> seen(lib.primitives.size(), 0);
  for (const Motion& m : set.motions()) ++seen.at(static_cast<std::size_t>(m.primitive));
  for (std::size_t i = 0; i < seen.size(); ++i) EXPECT_EQ(seen[i], 1) << "primitive " << i;
}

TEST(PrimitiveSet, SkipsReducedAway) {
  auto lib = synth::makeSyntheticLibrary();
  lib.primitives[0].reduced_away = true;
  lib.primitives[5].reduced_away = true;
  const PrimitiveSet set(lib);
  EXPECT_EQ(set.size(), lib.primitives.size() - 2);
  for (const Motion& m : set.motions()) {
    EXPECT_NE(m.primitive, 0);
    EXPECT_NE(m.primitive, 5);
  }
}

TEST(PrimitiveSet, RejectsEndStateOffTheLattice) {
  auto lib = synth::makeSyntheticLibrary();
  auto& p = lib.primitives[3];
  p.states[(p.samples() - 1) * 7 + 0] += 0.01;
  expectRejected(lib, "primitive 3");
  lib = synth::makeSyntheticLibrary();
  lib.primitives[4].dx += 1;
  expectRejected(lib, "(primitive 4): x3 = ");
  lib = synth::makeSyntheticLibrary();
  lib.primitives[4].end_heading = (lib.primitives[4].end_heading + 1) % 16;
  expectRejected(lib, "(primitive 4): theta3 = ");
  lib = synth::makeSyntheticLibrary();
  auto& q = lib.primitives[7];
  q.states[(q.samples() - 1) * 7 + 3] += 0.1;
  expectRejected(lib, "(primitive 7): beta3 = ");
}

TEST(PrimitiveSet, RejectsIndicesSizesAndNonFiniteSamples) {
  auto lib = synth::makeSyntheticLibrary();
  lib.primitives[2].start_heading = 16;
  expectRejected(lib, "start_heading[2]: value 16 is out of range");
  lib = synth::makeSyntheticLibrary();
  lib.primitives[2].end_alpha = -1;
  expectRejected(lib, "end_alpha[2]: value -1 is out of range");
  lib = synth::makeSyntheticLibrary();
  lib.primitives[2].states.pop_back();
  expectRejected(lib, "state values for");
  lib = synth::makeSyntheticLibrary();
  lib.primitives[2].states[7 * 3 + 4] = NAN;
  expectRejected(lib, "not finite");
  lib = synth::makeSyntheticLibrary();
  lib.primitives[2].direction = static_cast<Direction>(0);
  expectRejected(lib, "direction");
}

TEST(PrimitiveSet, RejectsInconsistentCosts) {
  auto lib = synth::makeSyntheticLibrary();
  lib.primitives[1].cost *= 1.01;
  expectRejected(lib, "cost");
  lib = synth::makeSyntheticLibrary();
  lib.primitives[1].length_m = 0.1;  // shorter than the displacement: breaks the Euclidean heuristic
  lib.primitives[1].cost = 0.1;
  expectRejected(lib, "shorter than the displacement");
  lib = synth::makeSyntheticLibrary();
  lib.cost.direction_switch_cost = -1.0;
  expectRejected(lib, "direction_switch_cost");
}

TEST(PrimitiveSet, RejectsBadLattice) {
  auto lib = synth::makeSyntheticLibrary();
  lib.lattice.heading_angles[3] += 0.1;
  expectRejected(lib, "heading_angles[3]");
  lib = synth::makeSyntheticLibrary();
  std::swap(lib.lattice.alpha_e[0], lib.lattice.alpha_e[2]);
  expectRejected(lib, "ascending");
  lib = synth::makeSyntheticLibrary();
  lib.lattice.resolution_m = 0.0;
  expectRejected(lib, "resolution_m");
}

TEST(PrimitiveSet, IndexesEveryMotionByItsEndState) {
  auto lib = synth::makeSyntheticLibrary();
  lib.primitives[4].reduced_away = true;
  const PrimitiveSet set(lib);
  std::vector<int> listed(set.size(), 0);
  for (int h = 0; h < set.headingCount(); ++h) {
    for (int a = 0; a < set.alphaCount(); ++a) {
      uint32_t previous = 0;
      for (const uint32_t* it = set.intoBegin(h, a); it != set.intoEnd(h, a); ++it) {
        ASSERT_LT(*it, set.size());
        const Motion& mo = set.motions()[*it];
        EXPECT_EQ(mo.end_heading, h);
        EXPECT_EQ(mo.end_alpha, a);
        EXPECT_EQ(set.endIndexOf(mo), set.startIndex(h, a));
        if (it != set.intoBegin(h, a)) {
          EXPECT_LT(previous, *it) << "not ascending";
        }
        previous = *it;
        ++listed[*it];
      }
    }
  }
  for (std::size_t m = 0; m < set.size(); ++m) {
    EXPECT_EQ(listed[m], 1) << "motion " << m;
    const auto& p = lib.primitives[set.motions()[m].primitive];
    EXPECT_EQ(set.startIndexOf(static_cast<uint32_t>(m)), set.startIndex(p.start_heading, p.start_alpha));
  }
}
