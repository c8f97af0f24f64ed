#pragma once
// Conservative scan-line rasterisation of a convex polygon onto the unit grid (internal).
// Coordinates are in cells: cell (i, j) is the closed square [i, i + 1] x [j, j + 1]. Every cell whose
// closed square meets the closed polygon is reported (touching counts), so the result over-approximates.

#include <algorithm>
#include <cmath>

namespace g2t::runtime::detail {

/// Calls f(ix, iy) once for every cell the convex polygon (n vertices, any orientation) touches.
/// `eps` (cells) widens each row's interval against round-off.
template <int N, typename F>
void forEachTouchedCell(const double (&px)[N], const double (&py)[N], F&& f, double eps = 1e-9) {
  double ymin = py[0], ymax = py[0];
  for (int k = 1; k < N; ++k) {
    ymin = std::min(ymin, py[k]);
    ymax = std::max(ymax, py[k]);
  }
  const int row0 = static_cast<int>(std::floor(ymin - eps));
  const int row1 = static_cast<int>(std::floor(ymax + eps));
  for (int row = row0; row <= row1; ++row) {
    const double y0 = std::max(static_cast<double>(row), ymin), y1 = std::min(static_cast<double>(row + 1), ymax);
    // x-extent of polygon intersected with the strip y0 <= y <= y1: vertices inside it and the edges'
    // crossings of its two boundary lines.
    double xmin = 1e300, xmax = -1e300;
    for (int k = 0; k < N; ++k) {
      const double ax = px[k], ay = py[k], bx = px[(k + 1) % N], by = py[(k + 1) % N];
      if (ay >= y0 - eps && ay <= y1 + eps) {
        xmin = std::min(xmin, ax);
        xmax = std::max(xmax, ax);
      }
      const double lo = std::min(ay, by), hi = std::max(ay, by);
      if (hi - lo <= 0.0) continue;
      for (double yc : {y0, y1}) {
        if (yc >= lo && yc <= hi) {
          const double x = ax + (bx - ax) * (yc - ay) / (by - ay);
          xmin = std::min(xmin, x);
          xmax = std::max(xmax, x);
        }
      }
    }
    if (xmin > xmax) continue;
    const int c0 = static_cast<int>(std::floor(xmin - eps));
    const int c1 = static_cast<int>(std::floor(xmax + eps));
    for (int c = c0; c <= c1; ++c) f(c, row);
  }
}

}  // namespace g2t::runtime::detail
