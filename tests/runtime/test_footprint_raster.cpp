// The swept-footprint build's internal pieces against brute force: polygon rasterisation to row spans,
// the per-row union, mapping runs by a grid symmetry, and the 8-bytes-at-a-time occupancy scan.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include "footprint_rows.hpp"
#include "footprint_scan.hpp"
#include "footprint_symmetry.hpp"
#include "g2t/model/lattice.hpp"
#include "rasterize.hpp"

using namespace g2t::runtime;
using Cells = std::set<std::pair<int, int>>;

namespace {

Cells rasterise(const double (&x)[4], const double (&y)[4]) {
  Cells out;
  detail::forEachRowSpan<4>(x, y, [&](int row, int c0, int c1) {
    EXPECT_LE(c0, c1);
    for (int c = c0; c <= c1; ++c) EXPECT_TRUE(out.insert({c, row}).second) << "cell reported twice";
  });
  return out;
}

// Signed overlap of the closed convex quad and the closed cell [i, i + 1] x [j, j + 1] along the
// separating axes (cell axes and quad edge normals): > 0 overlap, < 0 a gap of that width.
double overlap(const double (&x)[4], const double (&y)[4], int i, int j) {
  const double cx[4] = {double(i), i + 1.0, i + 1.0, double(i)}, cy[4] = {double(j), double(j), j + 1.0, j + 1.0};
  double worst = 1e300;
  auto axis = [&](double ax, double ay) {
    const double n = std::hypot(ax, ay);
    double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
    for (int k = 0; k < 4; ++k) {
      const double p = (x[k] * ax + y[k] * ay) / n, q = (cx[k] * ax + cy[k] * ay) / n;
      a0 = std::min(a0, p), a1 = std::max(a1, p), b0 = std::min(b0, q), b1 = std::max(b1, q);
    }
    worst = std::min(worst, std::min(a1, b1) - std::max(a0, b0));
  };
  axis(1, 0);
  axis(0, 1);
  for (int k = 0; k < 4; ++k) axis(-(y[(k + 1) % 4] - y[k]), x[(k + 1) % 4] - x[k]);
  return worst;
}

}  // namespace

// Random rectangles: every cell the rectangle overlaps is reported, and none that is clear of it.
TEST(FootprintRaster, RowSpansAreTheTouchedCells) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int n = 0; n < 2000; ++n) {
    const double ox = 20 * u(rng) - 10, oy = 20 * u(rng) - 10, th = 2 * M_PI * u(rng);
    const double len = 0.05 + 12 * u(rng), wid = 0.05 + 4 * u(rng);
    const double c = std::cos(th), s = std::sin(th);
    double x[4], y[4];
    const double bx[4] = {0, len, len, 0}, by[4] = {-wid / 2, -wid / 2, wid / 2, wid / 2};
    for (int k = 0; k < 4; ++k) {
      x[k] = ox + c * bx[k] - s * by[k];
      y[k] = oy + s * bx[k] + c * by[k];
    }
    const Cells got = rasterise(x, y);
    for (int j = -30; j <= 30; ++j) {
      for (int i = -30; i <= 30; ++i) {
        const double o = overlap(x, y, i, j);
        if (o > 1e-7) {
          ASSERT_TRUE(got.count({i, j})) << "missed cell (" << i << ", " << j << "), rectangle " << n;
        }
        if (o < -1e-7) {
          ASSERT_FALSE(got.count({i, j})) << "extra cell (" << i << ", " << j << "), rectangle " << n;
        }
      }
    }
  }
}

// Touching counts: an axis-aligned rectangle on cell lines touches the ring of cells around it.
TEST(FootprintRaster, TouchingCellsAreReported) {
  const double x[4] = {1, 3, 3, 1}, y[4] = {1, 1, 2, 2};
  Cells want;
  for (int j = 0; j <= 2; ++j) {
    for (int i = 0; i <= 3; ++i) want.insert({i, j});
  }
  EXPECT_EQ(rasterise(x, y), want);
  // A diamond in cell (0, 0) whose corners touch the four neighbours' sides.
  const double dx[4] = {0.5, 1.0, 0.5, 0.0}, dy[4] = {0.0, 0.5, 1.0, 0.5};
  EXPECT_EQ(rasterise(dx, dy), (Cells{{0, 0}, {0, -1}, {-1, 0}, {1, 0}, {0, 1}}));
  const double ix[4] = {0.5, 0.9, 0.5, 0.1}, iy[4] = {0.1, 0.5, 0.9, 0.5};  // strictly inside
  EXPECT_EQ(rasterise(ix, iy), (Cells{{0, 0}}));
}

TEST(FootprintRaster, RowUnionMergesOverlappingAndAdjacentSpans) {
  std::mt19937 rng(11);
  detail::RowSpans rows;
  for (int n = 0; n < 300; ++n) {
    rows.reset(-5, 5);
    Cells want;
    for (int k = 0; k < 1 + n % 30; ++k) {
      const int row = static_cast<int>(rng() % 10) - 5, c0 = static_cast<int>(rng() % 60) - 30;
      const int c1 = c0 + static_cast<int>(rng() % 6);
      rows.add(row, c0, c1);
      for (int c = c0; c <= c1; ++c) want.insert({c, row});
    }
    std::vector<FootprintRun> runs;
    rows.emit(runs);
    Cells got;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      if (i > 0) {
        ASSERT_TRUE(runs[i - 1].dy < runs[i].dy || runs[i - 1].dx_end < runs[i].dx_begin) << "unmerged";
      }
      for (int c = runs[i].dx_begin; c < runs[i].dx_end; ++c) got.insert({c, runs[i].dy});
    }
    ASSERT_EQ(got, want);
  }
  EXPECT_THROW(rows.reset(3, 2), std::invalid_argument);
}

// Runs mapped by each grid symmetry are the cell-by-cell images: cell (i, j) = [i, i + 1] x [j, j + 1]
// goes to the cell covering the image of its square.
TEST(FootprintRaster, MappedRunsAreTheImageCells) {
  std::mt19937 rng(5);
  detail::RowSpans rows;
  const auto syms = g2t::model::gridSymmetries();
  for (int n = 0; n < 50; ++n) {
    rows.reset(-12, 12);
    for (int k = 0; k < 20; ++k) {
      const int row = static_cast<int>(rng() % 24) - 12, c0 = static_cast<int>(rng() % 30) - 15;
      rows.add(row, c0, c0 + static_cast<int>(rng() % 8));
    }
    std::vector<FootprintRun> runs;
    rows.emit(runs);
    for (const auto& s : syms) {
      Cells want;
      for (const FootprintRun& r : runs) {
        for (int i = r.dx_begin; i < r.dx_end; ++i) {
          // Image of the cell's centre (i + 0.5, j + 0.5), floored.
          const double cx = i + 0.5, cy = r.dy + 0.5;
          want.insert({static_cast<int>(std::floor(s.m00 * cx + s.m01 * cy)),
                       static_cast<int>(std::floor(s.m10 * cx + s.m11 * cy))});
        }
      }
      std::vector<FootprintRun> mapped;
      detail::RowSpans scratch;
      detail::mapRuns(runs.data(), runs.data() + runs.size(), s, scratch, mapped);
      Cells got;
      for (const FootprintRun& r : mapped) {
        for (int i = r.dx_begin; i < r.dx_end; ++i) got.insert({i, r.dy});
      }
      ASSERT_EQ(got, want);
    }
  }
}

// The word-wise scan finds a non-zero byte at every position of every length, and reads nothing outside
// the range (checked by the sanitizer build: the range ends at the end of an exactly sized buffer).
TEST(FootprintRaster, WordScanFindsEveryOccupiedCell) {
  for (int n = 1; n <= 40; ++n) {
    std::vector<uint8_t> buf(static_cast<std::size_t>(n), 0);
    EXPECT_FALSE(detail::anyOccupied(buf.data(), n));
    for (int at = 0; at < n; ++at) {
      buf.assign(static_cast<std::size_t>(n), 0);
      buf[static_cast<std::size_t>(at)] = 1;
      EXPECT_TRUE(detail::anyOccupied(buf.data(), n)) << "length " << n << " at " << at;
    }
  }
}
