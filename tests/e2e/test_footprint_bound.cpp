// How well the collision checker's swept footprints cover the real motion. The table is built from the
// stored samples joined by straight lines (swept_footprint.hpp); the rig really moves along eq. (1)
// driven by the steering profile. Here every motion of the first quadrant's start headings of the e2e
// library (a factory library) is re-simulated with the independent checker's RK4 (tests/support), its
// exact body rectangles are rasterised at a spacing far finer than the stored samples, and:
//   - every cell they touch is one the table marks for the motion (FootprintCoversTheRealMotion);
//   - the checker's public answer agrees: a map with only such a cell occupied makes motionFree false
//     (MotionFreeOnlyIfTheRealMotionIsFree, on the cells at the edge of the real footprint).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/runtime/swept_footprint.hpp"
#include "plan_check.hpp"

using namespace g2t;
using test_support::CheckGrid;

namespace {

const schema::Library& library() {
  static const schema::Library lib = runtime::loadLibrary(G2T_E2E_LIBRARY);
  return lib;
}

constexpr double kRes = 0.25;       // map cell, m (the paper maps')
constexpr int kHalf = 320;          // the lattice origin is at cell (kHalf, kHalf) of a 2 kHalf square grid (+-80 m:
                                    // the e2e library's 90-degree turns reach 50 m with the truck's front)
constexpr double kPointStep = 0.02; // m: no body point moves farther between two rasterised poses

runtime::OccupancyGrid emptyGrid() {
  return runtime::OccupancyGrid(2 * kHalf, 2 * kHalf, kRes, -kHalf * kRes, -kHalf * kRes,
                                std::vector<uint8_t>(4 * kHalf * kHalf, 0));
}

using Cell = std::pair<long, long>;  // (dx, dy) from the start lattice point's cell

/// Cells touched by the re-simulated motion's rectangles grown by `grow` m (+ kPointStep / 2 so that the
/// motion between two rasterised poses is covered).
std::set<Cell> realFootprint(const runtime::Motion& m, double grow, double* max_stray = nullptr) {
  const schema::Library& lib = library();
  const schema::Primitive& p = lib.primitives[m.primitive];
  const CheckGrid grid{2 * kHalf, 2 * kHalf, kRes, -kHalf * kRes, -kHalf * kRes, {}};
  const bool backward = p.direction == schema::Direction::kBackward;
  // From the start lattice state (forward) or the end one (backward, reversed time: the stable direction).
  const std::size_t from = backward ? p.samples() - 1 : 0;
  test_support::RigPose x{backward ? p.dx * lib.lattice.resolution_m : 0.0, backward ? p.dy * lib.lattice.resolution_m : 0.0,
                          p.state(from, 2), p.state(from, 3), p.state(from, 4)};
  static std::vector<uint8_t> mask(4 * kHalf * kHalf, 0);  // touched cells of this call, cleared at its end
  std::vector<Cell> touched;
  std::vector<std::array<double, 2>> last;
  double travelled = 0.0;
  auto raster = [&](const test_support::RigPose& pose) {
    const auto c = test_support::bodyCorners(lib.vehicle, pose, grow + 0.5 * kPointStep);
    for (int b = 0; b < 3; ++b) {
      test_support::forEachTouchedCell(grid, {c[4 * b], c[4 * b + 1], c[4 * b + 2], c[4 * b + 3]},
                                       [&](long ix, long iy) {
        if (ix < 0 || iy < 0 || ix >= 2 * kHalf || iy >= 2 * kHalf) {
          ADD_FAILURE() << "primitive " << m.primitive << " leaves the test grid at cell (" << ix << ", " << iy << "): grow kHalf";
          return;
        }
        uint8_t& b = mask[static_cast<std::size_t>(iy) * 2 * kHalf + static_cast<std::size_t>(ix)];
        if (!b) {
          b = 1;
          touched.push_back({ix - kHalf, iy - kHalf});
        }
      });
    }
  };
  test_support::RigPose prev = x;
  test_support::resimulate(
      lib.vehicle.geometry, p, x, 2e-3, backward,
      [&](double, const test_support::RigPose& pose, double) {
        const auto c = test_support::bodyCorners(lib.vehicle, pose, 0.0);
        if (last.empty()) {
          raster(pose);
        } else {
          double step = 0.0;
          for (std::size_t i = 0; i < c.size(); ++i) step = std::max(step, std::hypot(c[i][0] - last[i][0], c[i][1] - last[i][1]));
          if (travelled + step > kPointStep) {
            raster(prev);
            travelled = 0.0;
          }
          travelled += step;
        }
        last = c;
        prev = pose;
      },
      [&](std::size_t i, const test_support::RigPose& pose) {
        if (max_stray) {
          const double ex = pose.x3 - (p.state(i, 0)), ey = pose.y3 - (p.state(i, 1));
          *max_stray = std::max(*max_stray, std::hypot(ex, ey));
        }
      });
  raster(prev);
  for (const Cell& c : touched) mask[static_cast<std::size_t>(c.second + kHalf) * 2 * kHalf + (c.first + kHalf)] = 0;
  return std::set<Cell>(touched.begin(), touched.end());
}

std::set<Cell> tableFootprint(const runtime::SweptFootprints& fp, uint32_t m) {
  std::set<Cell> cells;
  for (const runtime::FootprintRun* r = fp.motionRunsBegin(m); r != fp.motionRunsEnd(m); ++r) {
    for (int dx = r->dx_begin; dx < r->dx_end; ++dx) cells.insert({dx, r->dy});
  }
  return cells;
}

/// The motions tested: every motion from the start headings 0..3 (0 to 67.5 degrees; the other headings
/// are their grid-symmetry images), all alpha_e.
std::vector<uint32_t> testedMotions(const runtime::PrimitiveSet& set) {
  std::vector<uint32_t> v;
  for (int h = 0; h < 4; ++h) {
    for (int a = 0; a < set.alphaCount(); ++a) {
      for (uint32_t m = set.motionsBegin(h, a); m < set.motionsEnd(h, a); ++m) v.push_back(m);
    }
  }
  return v;
}

}  // namespace

TEST(SweptFootprintBound, FootprintCoversTheRealMotion) {
  const runtime::PrimitiveSet set(library());
  const runtime::OccupancyGrid grid = emptyGrid();
  const runtime::SweptFootprints fp(set, grid);
  ASSERT_EQ(fp.cellX(0, grid), kHalf);
  ASSERT_EQ(fp.cellY(0, grid), kHalf);
  // The largest extra growth of the real rectangles that the table still covers, from these candidates:
  // how much room the table leaves around the real motion.
  const std::vector<double> grows = {0.0, 0.01, 0.02};
  std::vector<std::size_t> uncovered_motions(grows.size(), 0);
  std::size_t tested = 0, real_cells = 0, table_cells = 0;
  for (uint32_t m : testedMotions(set)) {
    const std::set<Cell> table = tableFootprint(fp, m);
    for (std::size_t g = 0; g < grows.size(); ++g) {
      const std::set<Cell> real = realFootprint(set.motions()[m], grows[g]);
      bool covered = true;
      for (const Cell& c : real) {
        if (!table.count(c)) {
          covered = false;
          if (g == 0) ADD_FAILURE() << "motion " << m << " (primitive " << set.motions()[m].primitive << "): the real rig touches cell ("
                                    << c.first << ", " << c.second << ") that the table does not mark";
        }
      }
      if (g == 0) {
        real_cells += real.size();
        table_cells += table.size();
      }
      if (!covered) {
        ++uncovered_motions[g];
      }
      if (!covered) break;  // larger growths cover even less
    }
    ++tested;
  }
  EXPECT_GT(tested, 400u);
  EXPECT_EQ(uncovered_motions[0], 0u);
  std::printf("[ bound ] %zu motions, real rig %zu cells, table %zu cells (+%.1f %%); motions not covered when the real "
              "rectangles grow by", tested, real_cells, table_cells, 100.0 * (double(table_cells) / real_cells - 1.0));
  for (std::size_t g = 0; g < grows.size(); ++g) std::printf(" %.2f m: %zu,", grows[g], uncovered_motions[g]);
  std::printf("\n");
}

TEST(SweptFootprintBound, MotionFreeOnlyIfTheRealMotionIsFree) {
  // Public behaviour, whatever the checker's representation: occupying any single cell at the edge of the
  // real motion's footprint makes the motion not free. 6 motions spread over the tested ones, every
  // third cell of the edge.
  const runtime::PrimitiveSet set(library());
  const std::vector<uint32_t> motions = testedMotions(set);
  constexpr int kSize = 2 * kHalf;
  const runtime::LatticeState s0{0, 0, 0, 0};
  std::size_t checked = 0;
  for (std::size_t i = 0; i < motions.size(); i += motions.size() / 6) {
    const uint32_t m = motions[i];
    const runtime::Motion& mo = set.motions()[m];
    const std::set<Cell> real = realFootprint(mo, 0.0);
    const schema::Primitive& p = library().primitives[mo.primitive];
    runtime::LatticeState s = s0;
    s.heading = static_cast<int16_t>(p.start_heading);
    s.alpha = static_cast<int16_t>(p.start_alpha);
    {  // free map: free
      const runtime::OccupancyGrid grid = emptyGrid();
      const runtime::SweptFootprints fp(set, grid);
      ASSERT_TRUE(runtime::CollisionChecker(fp, grid).motionFree(s, m));
    }
    const runtime::OccupancyGrid g0 = emptyGrid();
    const runtime::SweptFootprints fp(set, g0);
    for (const Cell& c : real) {
      const bool edge = !real.count({c.first + 1, c.second}) || !real.count({c.first - 1, c.second}) ||
                        !real.count({c.first, c.second + 1}) || !real.count({c.first, c.second - 1});
      if (!edge || (c.first + c.second) % 3 != 0) continue;  // every third edge cell
      std::vector<uint8_t> cells(static_cast<std::size_t>(kSize) * kSize, 0);
      cells[static_cast<std::size_t>(c.second + kHalf) * kSize + (c.first + kHalf)] = 1;
      const runtime::OccupancyGrid grid(kSize, kSize, kRes, -kHalf * kRes, -kHalf * kRes, std::move(cells));
      EXPECT_FALSE(runtime::CollisionChecker(fp, grid).motionFree(s, m))
          << "motion " << m << ": cell (" << c.first << ", " << c.second << ") under the real rig is not seen";
      ++checked;
    }
  }
  EXPECT_GT(checked, 300u);
}
