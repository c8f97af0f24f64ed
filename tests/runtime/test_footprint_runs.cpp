// The swept-footprint table's run / block layout and its symmetric reuse, through the public API.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "g2t/runtime/collision_checker.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;

namespace {

using Cells = std::set<std::pair<int, int>>;

Cells cellsOf(const FootprintRun* begin, const FootprintRun* end) {
  Cells out;
  for (const FootprintRun* r = begin; r != end; ++r) {
    for (int dx = r->dx_begin; dx < r->dx_end; ++dx) out.insert({dx, r->dy});
  }
  return out;
}

int floorDiv(int a, int b) { return static_cast<int>(std::floor(static_cast<double>(a) / b)); }

// Runs sorted, non-empty, disjoint and non-adjacent within a row; the box is their extent; the blocks
// hold every cell exactly once, each within its tile and within r2 of its centre. Returns the cells.
std::size_t checkFootprint(const SweptFootprints& fp, const FootprintRun* rb, const FootprintRun* re,
                           const FootprintBlock* bb, const FootprintBlock* be, const CellBox& box) {
  EXPECT_LT(rb, re);
  CellBox ext{1 << 30, -(1 << 30), 1 << 30, -(1 << 30)};
  for (const FootprintRun* r = rb; r != re; ++r) {
    EXPECT_LT(r->dx_begin, r->dx_end);
    if (r != rb) {
      const FootprintRun& p = r[-1];
      EXPECT_TRUE(p.dy < r->dy || (p.dy == r->dy && p.dx_end < r->dx_begin)) << "unsorted or touching runs";
    }
    ext = {std::min<int32_t>(ext.min_dx, r->dx_begin), std::max<int32_t>(ext.max_dx, r->dx_end - 1),
           std::min<int32_t>(ext.min_dy, r->dy), std::max<int32_t>(ext.max_dy, r->dy)};
  }
  EXPECT_EQ(box.min_dx, ext.min_dx);
  EXPECT_EQ(box.max_dx, ext.max_dx);
  EXPECT_EQ(box.min_dy, ext.min_dy);
  EXPECT_EQ(box.max_dy, ext.max_dy);
  const Cells cells = cellsOf(rb, re);
  const int B = fp.blockCells();
  Cells seen;
  std::size_t count = 0;
  for (const FootprintBlock* b = bb; b != be; ++b) {
    const FootprintRun* first = fp.runs() + b->run_begin;
    EXPECT_GE(first, rb);
    EXPECT_LE(first + b->run_count, re);
    EXPECT_EQ(floorDiv(b->dx_begin, B) * B, b->dx_begin);
    int in_block = 0;
    for (const FootprintRun* r = first; r != first + b->run_count; ++r) {
      EXPECT_EQ(floorDiv(r->dy, B), floorDiv(b->cy, B)) << "run outside the block's rows";
      for (int dx = std::max<int>(r->dx_begin, b->dx_begin); dx < std::min<int>(r->dx_end, b->dx_begin + B); ++dx) {
        EXPECT_TRUE(seen.insert({dx, r->dy}).second) << "cell in two blocks";
        const int ex = dx - b->cx, ey = r->dy - b->cy;
        EXPECT_LE(ex * ex + ey * ey, b->r2);
        ++in_block;
        ++count;
      }
    }
    EXPECT_GT(in_block, 0) << "empty block";
  }
  EXPECT_EQ(seen, cells);
  return count;
}

g2t::schema::Library& library() {
  static g2t::schema::Library lib = synth::makeSyntheticLibrary();
  return lib;
}

}  // namespace

TEST(FootprintRuns, RunsAndBlocksDescribeEachFootprintOnce) {
  const PrimitiveSet set(library());
  for (int block : {1, 8, 13, 64}) {
    SweptFootprintOptions opt;
    opt.block_cells = block;
    const SweptFootprints fp(set, 0.25, 0.0, 0.0, opt);
    std::size_t cells = 0;
    for (uint32_t m = 0; m < fp.motionCount(); ++m) {
      cells += checkFootprint(fp, fp.motionRunsBegin(m), fp.motionRunsEnd(m), fp.motionBlocksBegin(m),
                              fp.motionBlocksEnd(m), fp.motionBox(m));
    }
    for (int h = 0; h < set.headingCount(); ++h) {
      for (int a = 0; a < set.alphaCount(); ++a) {
        cells += checkFootprint(fp, fp.stateRunsBegin(h, a), fp.stateRunsEnd(h, a), fp.stateBlocksBegin(h, a),
                                fp.stateBlocksEnd(h, a), fp.stateBox(h, a));
      }
    }
    EXPECT_EQ(cells, fp.totalCells()) << "block size " << block;
    EXPECT_LT(fp.totalRuns() * 5, fp.totalCells()) << "swept footprints are compact: few runs per cell";
    EXPECT_GT(fp.memoryBytes(), fp.totalRuns() * sizeof(FootprintRun));
  }
}

// The table does not depend on the number of build threads.
TEST(FootprintRuns, SameTableForAnyThreadCount) {
  const PrimitiveSet set(library());
  SweptFootprintOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const SweptFootprints a(set, 0.25, -1.3, 0.7, one), b(set, 0.25, -1.3, 0.7, three);
  ASSERT_EQ(a.totalRuns(), b.totalRuns());
  ASSERT_EQ(a.totalBlocks(), b.totalBlocks());
  for (uint32_t m = 0; m < a.motionCount(); ++m) {
    ASSERT_EQ(cellsOf(a.motionRunsBegin(m), a.motionRunsEnd(m)), cellsOf(b.motionRunsBegin(m), b.motionRunsEnd(m)));
  }
}

// At origin phase 0 the synthetic library (made symmetric like a factory library) has most motions'
// cells mapped from a symmetric motion, and they are the cells rasterising gives; at another phase
// nothing is mapped.
TEST(FootprintRuns, SymmetricReuseGivesTheRasterisedCells) {
  const PrimitiveSet set(library());
  SweptFootprintOptions off;
  off.reuse_symmetries = false;
  for (double res : {0.5, 0.25}) {
    const SweptFootprints reuse(set, res, 0.0, -2.0), raster(set, res, 0.0, -2.0, off);
    EXPECT_GE(reuse.reusedMotionCount() * 8, set.size() * 6) << "at most 1/4 of the motions rasterised";
    EXPECT_EQ(raster.reusedMotionCount(), 0u);
    for (uint32_t m = 0; m < set.size(); ++m) {
      ASSERT_EQ(cellsOf(reuse.motionRunsBegin(m), reuse.motionRunsEnd(m)),
                cellsOf(raster.motionRunsBegin(m), raster.motionRunsEnd(m)))
          << "motion " << m << " at resolution " << res;
    }
  }
  EXPECT_EQ(SweptFootprints(set, 0.25, 0.1, 0.0).reusedMotionCount(), 0u) << "lattice point inside a cell";
}

// A motion whose samples are not the exact image of another's is rasterised from its own samples.
TEST(FootprintRuns, InexactImageIsRasterised) {
  g2t::schema::Library lib = library();
  const PrimitiveSet plain(lib);
  const SweptFootprints before(plain, 0.25, 0.0, 0.0);
  // Find a mapped motion and bend its path in the middle by 0.3 m sideways.
  uint32_t victim = 0;
  for (uint32_t m = 0; m < plain.size(); ++m) {
    if (lib.primitives[plain.motions()[m].primitive].start_heading == 5) victim = m;
  }
  auto& p = lib.primitives[plain.motions()[victim].primitive];
  for (std::size_t i = p.samples() / 3; i < 2 * p.samples() / 3; ++i) p.states[i * 7 + 1] += 0.3;
  const PrimitiveSet bent(lib);
  SweptFootprintOptions off;
  off.reuse_symmetries = false;
  const SweptFootprints reuse(bent, 0.25, 0.0, 0.0), raster(bent, 0.25, 0.0, 0.0, off);
  EXPECT_EQ(reuse.reusedMotionCount() + 1, before.reusedMotionCount());
  const Cells bent_cells = cellsOf(reuse.motionRunsBegin(victim), reuse.motionRunsEnd(victim));
  EXPECT_EQ(bent_cells, cellsOf(raster.motionRunsBegin(victim), raster.motionRunsEnd(victim)));
  EXPECT_NE(bent_cells, cellsOf(before.motionRunsBegin(victim), before.motionRunsEnd(victim)));
}

// Occupied is any non-zero byte, also in the 8-cells-at-a-time scan.
TEST(FootprintRuns, AnyNonZeroCellIsOccupied) {
  const PrimitiveSet set(library());
  const SweptFootprints fp(set, 0.25, 0.0, 0.0);
  const LatticeState s{20, 20, 0, 1};
  const uint32_t m = set.motionsBegin(0, 1);
  std::mt19937 rng(3);
  for (int value : {1, 2, 128, 255}) {
    for (int k = 0; k < 40; ++k) {
      const FootprintRun& r = fp.motionRunsBegin(m)[rng() % (fp.motionRunsEnd(m) - fp.motionRunsBegin(m))];
      const int dx = r.dx_begin + static_cast<int>(rng() % static_cast<unsigned>(r.dx_end - r.dx_begin));
      std::vector<uint8_t> cells(100 * 100, 0);
      cells[static_cast<std::size_t>(40 + r.dy) * 100 + 40 + dx] = static_cast<uint8_t>(value);
      const OccupancyGrid grid(100, 100, 0.25, 0, 0, cells);
      EXPECT_FALSE(CollisionChecker(fp, grid).motionFree(s, m)) << "value " << value;
    }
  }
}
