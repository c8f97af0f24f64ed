// The swept-footprint collision checker against an independent exact footprint computation.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "g2t/runtime/collision_checker.hpp"
#include "reference.hpp"
#include "synthetic_library.hpp"

using namespace g2t::runtime;
namespace model = g2t::model;

namespace {

OccupancyGrid emptyGrid(int w, int h, double res, double ox = 0.0, double oy = 0.0) {
  return OccupancyGrid(w, h, res, ox, oy, std::vector<uint8_t>(static_cast<std::size_t>(w) * h, 0));
}

// Poses along a primitive placed at lattice state s, stored samples linearly interpolated every <= 1 cm.
std::vector<model::Pose<double>> finePoses(const g2t::schema::Library& lib, int prim, const LatticeState& s) {
  const auto& p = lib.primitives[prim];
  std::vector<model::Pose<double>> out;
  const double r = lib.lattice.resolution_m;
  for (std::size_t i = 0; i + 1 < p.samples(); ++i) {
    model::Pose<double> a, b;
    for (int k = 0; k < 5; ++k) {
      a(k) = p.state(i, k);
      b(k) = p.state(i + 1, k);
    }
    a(0) += s.x * r;
    b(0) += s.x * r;
    a(1) += s.y * r;
    b(1) += s.y * r;
    const double move = (b - a).head<2>().norm() + 8.0 * (b - a).tail<3>().cwiseAbs().sum();
    const int n = std::max(1, static_cast<int>(std::ceil(move / 0.01)));
    for (int k = 0; k < n; ++k) out.push_back(a + (static_cast<double>(k) / n) * (b - a));
  }
  model::Pose<double> e;
  for (int k = 0; k < 5; ++k) e(k) = p.state(p.samples() - 1, k);
  e(0) += s.x * r;
  e(1) += s.y * r;
  out.push_back(e);
  return out;
}

struct Fixture {
  g2t::schema::Library lib = synth::makeSyntheticLibrary();
  PrimitiveSet set{lib};
};

// The cells of a footprint's runs, one by one.
std::set<std::pair<int, int>> cellsOf(const FootprintRun* begin, const FootprintRun* end) {
  std::set<std::pair<int, int>> out;
  for (const FootprintRun* r = begin; r != end; ++r) {
    for (int dx = r->dx_begin; dx < r->dx_end; ++dx) out.insert({dx, r->dy});
  }
  return out;
}

}  // namespace

// Every cell the exact rig overlaps anywhere along a motion (1 cm sampling) is in the precomputed swept
// set, and the swept set is no more than one cell wider than the exact one - for map resolutions equal
// to and half the lattice's, and a map origin off the lattice.
TEST(CollisionChecker, SweptSetCoversTheExactSweptFootprint) {
  Fixture f;
  struct Case {
    double res, ox, oy;
  };
  for (const Case c : {Case{0.5, 0.0, 0.0}, Case{0.25, 0.0, 0.0}, Case{0.25, -3.1, -2.95}}) {
    const OccupancyGrid grid = emptyGrid(400, 400, c.res, c.ox, c.oy);
    const SweptFootprints fp(f.set, grid);
    const LatticeState s0{20, 17, 0, 1};
    for (uint32_t m = 0; m < f.set.size(); m += 23) {
      const Motion& mo = f.set.motions()[m];
      const LatticeState s{s0.x, s0.y, static_cast<int16_t>(f.lib.primitives[mo.primitive].start_heading),
                           static_cast<int16_t>(f.lib.primitives[mo.primitive].start_alpha)};
      const int cx = grid.cellX(s.x * 0.5 + 1e-9), cy = grid.cellY(s.y * 0.5 + 1e-9);
      ASSERT_EQ(cx, fp.cellX(s.x, grid));
      ASSERT_EQ(cy, fp.cellY(s.y, grid));
      const std::set<std::pair<int, int>> swept = cellsOf(fp.motionRunsBegin(m), fp.motionRunsEnd(m));
      std::set<std::pair<int, int>> exact;
      for (const auto& pose : finePoses(f.lib, mo.primitive, s)) {
        for (const auto& [ix, iy] : synth::exactCells(grid, f.lib.vehicle, pose)) exact.insert({ix - cx, iy - cy});
      }
      for (const auto& e : exact) {
        ASSERT_TRUE(swept.count(e)) << "motion " << m << " misses cell (" << e.first << ", " << e.second
                                    << ") at resolution " << c.res;
      }
      for (const auto& w : swept) {
        bool near = false;
        for (int dy = -1; dy <= 1 && !near; ++dy) {
          for (int dx = -1; dx <= 1 && !near; ++dx) near = exact.count({w.first + dx, w.second + dy}) > 0;
        }
        ASSERT_TRUE(near) << "motion " << m << " marks cell (" << w.first << ", " << w.second
                          << ") more than one cell from the exact footprint";
      }
    }
  }
}

// One occupied cell on the trailer axle's path, at many points along a turn and a straight, is caught;
// the same motion is free without it, and free with a cell well clear of the rig.
TEST(CollisionChecker, CatchesOneCellWallOnThePathAtEveryOffset) {
  Fixture f;
  const double res = 0.25;
  const LatticeState s{16, 16, 0, 1};
  std::vector<uint32_t> picks;
  for (uint32_t m = f.set.motionsBegin(0, 1); m < f.set.motionsEnd(0, 1); ++m) {
    const auto& p = f.lib.primitives[f.set.motions()[m].primitive];
    if ((p.end_heading == 4 || (p.end_heading == 0 && p.dx == 2)) && p.end_alpha == 1) picks.push_back(m);
  }
  ASSERT_GE(picks.size(), 2u);
  for (uint32_t m : picks) {
    const auto& p = f.lib.primitives[f.set.motions()[m].primitive];
    OccupancyGrid empty = emptyGrid(120, 120, res);
    const SweptFootprints fp(f.set, empty);
    EXPECT_TRUE(CollisionChecker(fp, empty).motionFree(s, m));
    for (double frac = 0.02; frac < 1.0; frac += 0.07) {
      const std::size_t i = static_cast<std::size_t>(frac * (p.samples() - 1));
      const double wx = s.x * 0.5 + p.state(i, 0), wy = s.y * 0.5 + p.state(i, 1);
      std::vector<uint8_t> cells(120 * 120, 0);
      // A one-cell-thick wall, three cells long, across the path (perpendicular to the local heading).
      const double th = p.state(i, 2) + M_PI / 2;
      for (int k = -1; k <= 1; ++k) {
        const int ix = empty.cellX(wx + k * res * std::cos(th)), iy = empty.cellY(wy + k * res * std::sin(th));
        cells[iy * 120 + ix] = 1;
      }
      const OccupancyGrid wall(120, 120, res, 0, 0, cells);
      EXPECT_FALSE(CollisionChecker(fp, wall).motionFree(s, m))
          << "motion to heading " << p.end_heading << " passed a wall at sample " << i;
      // A single cell exactly at the path point is caught too.
      std::vector<uint8_t> one(120 * 120, 0);
      one[empty.cellY(wy) * 120 + empty.cellX(wx)] = 1;
      const OccupancyGrid dot(120, 120, res, 0, 0, one);
      EXPECT_FALSE(CollisionChecker(fp, dot).motionFree(s, m)) << "missed a single cell at sample " << i;
    }
    std::vector<uint8_t> far(120 * 120, 0);
    far[2 * 120 + 2] = 1;  // (0.5 m, 0.5 m): clear of a rig starting at (8 m, 8 m)
    const OccupancyGrid clear(120, 120, res, 0, 0, far);
    EXPECT_TRUE(CollisionChecker(fp, clear).motionFree(s, m));
  }
}

TEST(CollisionChecker, StateFootprintAndMapBounds) {
  Fixture f;
  OccupancyGrid grid = emptyGrid(80, 80, 0.25);
  const SweptFootprints fp(f.set, grid);
  const CollisionChecker empty(fp, grid);
  EXPECT_TRUE(empty.stateFree({20, 20, 0, 1}));
  EXPECT_FALSE(empty.stateFree({0, 20, 0, 1})) << "trailer rear overhangs the map's left edge";
  EXPECT_FALSE(empty.stateFree({36, 20, 0, 1})) << "truck front (x3 + 6.5 m) beyond the map's right edge at 20 m";
  EXPECT_TRUE(empty.stateFree({36, 20, 8, 1})) << "facing -x from the same point the rig fits";
  std::vector<uint8_t> cells(80 * 80, 0);
  cells[grid.cellY(10.0) * 80 + grid.cellX(10.0 + 3.0)] = 1;  // under the dolly of a rig at (10, 10), heading 0
  const OccupancyGrid occ(80, 80, 0.25, 0, 0, cells);
  const CollisionChecker c(fp, occ);
  EXPECT_FALSE(c.stateFree({20, 20, 0, 1}));
  EXPECT_TRUE(c.stateFree({20, 30, 0, 1}));
  // Every state's cells contain the cells of its exact rectangles.
  for (int h = 0; h < 16; ++h) {
    for (int a = 0; a < 3; ++a) {
      const std::set<std::pair<int, int>> mine = cellsOf(fp.stateRunsBegin(h, a), fp.stateRunsEnd(h, a));
      model::Pose<double> p;
      p << 10.0, 10.0, f.lib.lattice.heading_angles[h], f.lib.lattice.beta3e[a], f.lib.lattice.beta2e[a];
      for (const auto& [ix, iy] : synth::exactCells(grid, f.lib.vehicle, p)) {
        EXPECT_TRUE(mine.count({ix - 40, iy - 40})) << h << " " << a;
      }
    }
  }
}

TEST(CollisionChecker, RejectsIncompatibleMaps) {
  Fixture f;
  EXPECT_THROW(SweptFootprints(f.set, 0.3, 0, 0), std::invalid_argument);   // does not divide 0.5
  EXPECT_THROW(SweptFootprints(f.set, 1.0, 0, 0), std::invalid_argument);   // coarser than the lattice
  EXPECT_THROW(SweptFootprints(f.set, -0.25, 0, 0), std::invalid_argument);
  EXPECT_THROW(SweptFootprints(f.set, 0.25, 0, 0, SweptFootprintOptions{0.0}), std::invalid_argument);
  const SweptFootprints fp(f.set, 0.25, 0.0, 0.0);
  EXPECT_THROW(CollisionChecker(fp, emptyGrid(10, 10, 0.5)), std::invalid_argument);
  EXPECT_THROW(CollisionChecker(fp, emptyGrid(10, 10, 0.25, 0.1, 0.0)), std::invalid_argument);
  EXPECT_NO_THROW(CollisionChecker(fp, emptyGrid(10, 10, 0.25, -5.0, 2.5)));  // same phase
}

// The block / clearance shortcut answers exactly what a plain scan of the footprint's cells answers, on
// cluttered random maps (where both outcomes and both code paths occur, including states near and over
// the border), and the distance transform is the brute-force one.
TEST(CollisionChecker, BlockShortcutEqualsPlainScanAndClearanceIsExact) {
  Fixture f;
  std::mt19937 rng(17);
  for (int density : {3, 30, 80}) {
    std::vector<uint8_t> cells(100 * 90, 0);
    for (int b = 0; b < density; ++b) cells[rng() % cells.size()] = 1;
    const OccupancyGrid grid(100, 90, 0.25, 0, 0, cells);
    for (int block : {1, 8, 13, 16}) {
      SweptFootprintOptions opt;
      opt.block_cells = block;
      const SweptFootprints fp(f.set, grid, opt);
      const CollisionChecker c(fp, grid);
      if (block == 8) {
        for (int k = 0; k < 300; ++k) {
          const int x = static_cast<int>(rng() % 100), y = static_cast<int>(rng() % 90);
          int64_t best = int64_t{1} << 40;
          for (int oy = -1; oy <= 90; ++oy) {
            for (int ox = -1; ox <= 100; ++ox) {
              if (!grid.occupied(ox, oy)) continue;
              best = std::min<int64_t>(best, int64_t{ox - x} * (ox - x) + int64_t{oy - y} * (oy - y));
            }
          }
          ASSERT_EQ(c.clearance2(x, y), best) << "cell (" << x << ", " << y << ")";
        }
      }
      int blocked = 0, passed = 0;
      for (int k = 0; k < 3000; ++k) {
        const LatticeState s{static_cast<int32_t>(rng() % 50), static_cast<int32_t>(rng() % 45),
                             static_cast<int16_t>(rng() % 16), static_cast<int16_t>(rng() % 3)};
        const uint32_t b = f.set.motionsBegin(s.heading, s.alpha), n = f.set.motionsEnd(s.heading, s.alpha) - b;
        const uint32_t m = b + static_cast<uint32_t>(rng() % n);
        bool plain = true;  // the reference: every cell of every run, one by one
        for (const auto& [dx, dy] : cellsOf(fp.motionRunsBegin(m), fp.motionRunsEnd(m))) {
          if (grid.occupied(s.x * 2 + dx, s.y * 2 + dy)) plain = false;
        }
        ASSERT_EQ(c.motionFree(s, m), plain) << "block size " << block;
        (plain ? passed : blocked)++;
        bool standing = true;
        const auto state_cells = cellsOf(fp.stateRunsBegin(s.heading, s.alpha), fp.stateRunsEnd(s.heading, s.alpha));
        for (const auto& [dx, dy] : state_cells) {
          if (grid.occupied(s.x * 2 + dx, s.y * 2 + dy)) standing = false;
        }
        ASSERT_EQ(c.stateFree(s), standing) << "block size " << block;
      }
      EXPECT_GT(blocked, 20);  // both answers (and both code paths) exercised
      EXPECT_GT(passed, 20);
    }
  }
}
