#pragma once
// Conservative scan-line rasterisation of a convex polygon onto the unit grid (internal).
// Coordinates are in cells: cell (i, j) is the closed square [i, i + 1] x [j, j + 1]. Every cell whose
// closed square meets the closed polygon is reported (touching counts), so the result over-approximates.

#include <algorithm>
#include <cmath>

namespace g2t::runtime::detail {

/// Calls f(row, c0, c1) once per grid row the convex polygon (N vertices, any orientation) touches,
/// with the inclusive range c0..c1 of the cells it touches in that row: row j's x-extent is the
/// polygon's x-extent over the strip j <= y <= j + 1, i.e. over its vertices inside the strip and its
/// edges' crossings of the strip's two lines. Each line y = j strictly inside the polygon's y-range is
/// intersected once and shared by rows j - 1 and j; a strip clipped at the polygon's lowest or highest
/// y takes that end from the vertices. `eps` (cells) widens the vertex test and each row's interval
/// against round-off.
template <int N, typename F>
void forEachRowSpan(const double (&px)[N], const double (&py)[N], F&& f, double eps = 1e-9) {
  double ymin = py[0], ymax = py[0];
  for (int k = 1; k < N; ++k) {
    ymin = std::min(ymin, py[k]);
    ymax = std::max(ymax, py[k]);
  }
  // x of the polygon's crossings of the line y = c, for ymin < c < ymax (a convex polygon crosses it
  // exactly twice; both edges that do are found because the test is on closed y-ranges).
  auto lineExtent = [&](double c, double& lo, double& hi) {
    for (int k = 0; k < N; ++k) {
      const int k1 = k + 1 == N ? 0 : k + 1;
      const double ay = py[k], by = py[k1];
      if (ay == by || c < std::min(ay, by) || c > std::max(ay, by)) continue;
      const double x = px[k] + (px[k1] - px[k]) * (c - ay) / (by - ay);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  };
  const int row0 = static_cast<int>(std::floor(ymin - eps));
  const int row1 = static_cast<int>(std::floor(ymax + eps));
  double below_lo = 1e300, below_hi = -1e300;  // extent on the current row's lower line, if inside
  for (int row = row0; row <= row1; ++row) {
    const double y0 = std::max(static_cast<double>(row), ymin), y1 = std::min(static_cast<double>(row + 1), ymax);
    double lo = below_lo, hi = below_hi;
    below_lo = 1e300;
    below_hi = -1e300;
    const double top = static_cast<double>(row + 1);
    if (top > ymin && top < ymax) {
      lineExtent(top, below_lo, below_hi);  // the next row's lower line
      lo = std::min(lo, below_lo);
      hi = std::max(hi, below_hi);
    }
    for (int k = 0; k < N; ++k) {
      if (py[k] >= y0 - eps && py[k] <= y1 + eps) {
        lo = std::min(lo, px[k]);
        hi = std::max(hi, px[k]);
      }
    }
    if (lo > hi) continue;
    f(row, static_cast<int>(std::floor(lo - eps)), static_cast<int>(std::floor(hi + eps)));
  }
}

}  // namespace g2t::runtime::detail
