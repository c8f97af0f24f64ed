#include "checker_grid.hpp"

#include <cmath>
#include <vector>

#include "footprint_scan.hpp"

namespace g2t::runtime::detail {

namespace {

/// floor(v), but a v within kEdgeTolerance above an integer counts as that integer.
long long floorTol(double v) { return static_cast<long long>(std::floor(v + kEdgeTolerance)); }
/// ceil(v), but a v within kEdgeTolerance below an integer counts as that integer.
long long ceilTol(double v) { return static_cast<long long>(std::ceil(v - kEdgeTolerance)); }

/// For each checker index i in [first, first + count): the map cells [lo, hi] (inclusive, may reach
/// outside [0, n)) whose open extent meets the checker cell's open extent, on one axis. Map cell k spans
/// [o + k r, o + (k + 1) r]; checker cell i spans [i c, (i + 1) c].
void overlapRanges(long long first, int count, double c, double o, double r, std::vector<long long>& lo,
                   std::vector<long long>& hi) {
  lo.resize(count);
  hi.resize(count);
  for (int i = 0; i < count; ++i) {
    const double a = (static_cast<double>(first + i) * c - o) / r, b = (static_cast<double>(first + i + 1) * c - o) / r;
    lo[i] = floorTol(a);
    hi[i] = ceilTol(b) - 1;
    if (hi[i] < lo[i]) hi[i] = lo[i];  // cannot happen for b > a; kept for safety against round-off
  }
}

}  // namespace

bool isCheckerAligned(const OccupancyGrid& map, double c) {
  if (std::abs(map.resolution() - c) > 1e-9 * c) return false;
  for (double o : {map.originX(), map.originY()}) {
    const double f = o / c;
    if (std::abs(f - std::round(f)) > kEdgeTolerance) return false;
  }
  return true;
}

std::optional<OccupancyGrid> conservativeCheckerGrid(const OccupancyGrid& map, double c,
                                                     std::chrono::steady_clock::time_point deadline) {
  const double r = map.resolution(), ox = map.originX(), oy = map.originY();
  const int W = map.width(), H = map.height();
  // Checker cells meeting the map's extent with positive area.
  const long long x0 = floorTol(ox / c), x1 = ceilTol((ox + W * r) / c);
  const long long y0 = floorTol(oy / c), y1 = ceilTol((oy + H * r) / c);
  const long long nx = x1 - x0, ny = y1 - y0;
  if (nx <= 0 || ny <= 0 || nx * ny > (1LL << 31)) {
    throw std::invalid_argument("collision checker grid: the map (" + std::to_string(W) + " x " + std::to_string(H) +
                                " cells of " + std::to_string(r) + " m) gives " + std::to_string(nx) + " x " +
                                std::to_string(ny) + " checker cells of " + std::to_string(c) + " m");
  }
  std::vector<long long> col_lo, col_hi, row_lo, row_hi;
  overlapRanges(x0, static_cast<int>(nx), c, ox, r, col_lo, col_hi);
  overlapRanges(y0, static_cast<int>(ny), c, oy, r, row_lo, row_hi);
  std::vector<uint8_t> out(static_cast<std::size_t>(nx) * ny, 0);
  std::vector<uint8_t> rowmask(W);
  const uint8_t* cells = map.cells().data();
  for (long long j = 0; j < ny; ++j) {
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    uint8_t* dst = out.data() + static_cast<std::size_t>(j) * nx;
    if (row_lo[j] < 0 || row_hi[j] >= H) {  // meets the outside of the map
      std::fill(dst, dst + nx, uint8_t{1});
      continue;
    }
    // rowmask = OR of the map rows the checker row overlaps.
    std::copy(cells + row_lo[j] * W, cells + (row_lo[j] + 1) * W, rowmask.begin());
    for (long long y = row_lo[j] + 1; y <= row_hi[j]; ++y) {
      const uint8_t* src = cells + y * W;
      for (int x = 0; x < W; ++x) rowmask[x] |= src[x];
    }
    for (long long i = 0; i < nx; ++i) {
      if (col_lo[i] < 0 || col_hi[i] >= W) {
        dst[i] = 1;
      } else {
        dst[i] = anyOccupied(rowmask.data() + col_lo[i], static_cast<int>(col_hi[i] - col_lo[i] + 1)) ? 1 : 0;
      }
    }
  }
  return OccupancyGrid(static_cast<int>(nx), static_cast<int>(ny), c, static_cast<double>(x0) * c,
                       static_cast<double>(y0) * c, std::move(out));
}

}  // namespace g2t::runtime::detail
