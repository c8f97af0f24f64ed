#include "footprint_check.hpp"

#include <algorithm>
#include <cmath>

namespace g2t::refine::detail {

namespace {
constexpr double kEps = 1e-9;

/// x-extent of the convex polygon within the horizontal band [y0, y1]; false when they do not meet.
bool bandExtent(const Quad& q, double y0, double y1, double* xmin, double* xmax) {
  double lo = INFINITY, hi = -INFINITY;
  for (int i = 0; i < 4; ++i) {
    const model::Point<double>& a = q[i];
    const model::Point<double>& b = q[(i + 1) % 4];
    const double ya = a.y, yb = b.y;
    const double smin = std::min(ya, yb), smax = std::max(ya, yb);
    if (smax < y0 || smin > y1) continue;
    if (std::abs(yb - ya) < 1e-15) {
      lo = std::min({lo, a.x, b.x});
      hi = std::max({hi, a.x, b.x});
      continue;
    }
    const double t0 = std::clamp((std::max(y0, smin) - ya) / (yb - ya), 0.0, 1.0);
    const double t1 = std::clamp((std::min(y1, smax) - ya) / (yb - ya), 0.0, 1.0);
    for (double t : {t0, t1}) {
      const double x = a.x + t * (b.x - a.x);
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  }
  if (!(lo <= hi)) return false;
  *xmin = lo;
  *xmax = hi;
  return true;
}

Quad shrink(const Quad& q, double eps) {
  double cx = 0.0, cy = 0.0;
  for (const auto& p : q) cx += 0.25 * p.x, cy += 0.25 * p.y;
  Quad r = q;
  for (auto& p : r) {
    const double dx = p.x - cx, dy = p.y - cy, d = std::hypot(dx, dy);
    if (d > eps) p.x -= eps * dx / d, p.y -= eps * dy / d;
  }
  return r;
}
}  // namespace

OccupancyRows::OccupancyRows(const runtime::OccupancyGrid& grid) : grid_(&grid), w_(grid.width()), h_(grid.height()) {
  prefix_.resize(static_cast<std::size_t>(h_) * (w_ + 1));
  const std::vector<uint8_t>& cells = grid.cells();
  for (int iy = 0; iy < h_; ++iy) {
    uint32_t* r = prefix_.data() + static_cast<std::size_t>(iy) * (w_ + 1);
    const uint8_t* c = cells.data() + static_cast<std::size_t>(iy) * w_;
    r[0] = 0;
    for (int ix = 0; ix < w_; ++ix) r[ix + 1] = r[ix] + (c[ix] != 0 ? 1u : 0u);
  }
  const std::size_t W = static_cast<std::size_t>(w_) + 1;
  area_.assign((static_cast<std::size_t>(h_) + 1) * W, 0u);
  for (int iy = 0; iy < h_; ++iy) {
    const uint32_t* r = prefix_.data() + static_cast<std::size_t>(iy) * W;
    for (std::size_t ix = 0; ix < W; ++ix) area_[(iy + 1) * W + ix] = area_[iy * W + ix] + r[ix];
  }
}

bool quadFree(const Quad& quad, const OccupancyRows& rows) {
  const runtime::OccupancyGrid& grid = rows.grid();
  const Quad q = shrink(quad, kEps);
  double xlo = INFINITY, xhi = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& p : q) xlo = std::min(xlo, p.x), xhi = std::max(xhi, p.x), ymin = std::min(ymin, p.y), ymax = std::max(ymax, p.y);
  const double r = grid.resolution(), oy = grid.originY();
  const int iy0 = grid.cellY(ymin), iy1 = grid.cellY(ymax);
  // The cells of the bounding box contain every cell the polygon overlaps: when none is occupied (or
  // outside), the polygon is free - one lookup; else the exact test row by row.
  if (!rows.anyOccupied(grid.cellX(xlo), iy0, grid.cellX(xhi), iy1)) return true;
  for (int iy = iy0; iy <= iy1; ++iy) {
    const double y0 = std::max(ymin, oy + iy * r), y1 = std::min(ymax, oy + (iy + 1) * r);
    double xmin, xmax;
    if (!bandExtent(q, y0, y1, &xmin, &xmax)) continue;
    if (rows.anyOccupied(iy, grid.cellX(xmin), grid.cellX(xmax))) return false;
  }
  return true;
}

bool poseFree(const model::VehicleParams& v, const model::Pose<double>& p, const OccupancyRows& grid) {
  const model::FootprintPolygons f = model::footprintPolygons(v, p);
  return quadFree(f.trailer, grid) && quadFree(f.dolly, grid) && quadFree(f.truck, grid);
}

namespace {
Quad boxQuad(const SafeBox& b, double a0, double a1, double b0, double b1) {
  const double c = std::cos(b.psi), s = std::sin(b.psi);
  auto at = [&](double a, double q) { return model::Point<double>{b.ox + c * a - s * q, b.oy + s * a + c * q}; };
  return {at(a0, b0), at(a1, b0), at(a1, b1), at(a0, b1)};
}
}  // namespace

bool growSafeBox(const model::BodyRect& r, const model::Point<double>& origin, double heading,
                 const OccupancyRows& grid, double step, double max_growth, SafeBox* box) {
  SafeBox b{origin.x, origin.y, heading, r.x_min, r.x_max, -0.5 * r.width, 0.5 * r.width};
  *box = b;
  if (!quadFree(boxQuad(b, b.a_lo, b.a_hi, b.b_lo, b.b_hi), grid)) return false;
  bool open[4] = {true, true, true, true};
  double grown[4] = {0.0, 0.0, 0.0, 0.0};
  for (bool any = true; any;) {
    any = false;
    // Every open side at its full growth at once: one test (one lookup per grid row), which usually
    // ends the growing away from obstacles; the box is the one the side-by-side growing reaches there.
    {
      double g[4];
      for (int side = 0; side < 4; ++side) g[side] = open[side] ? std::floor((max_growth - grown[side]) / step + 1e-9) * step : 0.0;
      if (quadFree(boxQuad(b, b.a_lo - g[0], b.a_hi + g[1], b.b_lo - g[2], b.b_hi + g[3]), grid)) {
        b.a_lo -= g[0], b.a_hi += g[1], b.b_lo -= g[2], b.b_hi += g[3];
        break;
      }
    }
    for (int side = 0; side < 4; ++side) {
      if (!open[side]) continue;
      if (grown[side] + step > max_growth + 1e-12) {
        open[side] = false;
        continue;
      }
      Quad strip;
      switch (side) {
        case 0: strip = boxQuad(b, b.a_lo - step, b.a_lo, b.b_lo, b.b_hi); break;
        case 1: strip = boxQuad(b, b.a_hi, b.a_hi + step, b.b_lo, b.b_hi); break;
        case 2: strip = boxQuad(b, b.a_lo, b.a_hi, b.b_lo - step, b.b_lo); break;
        default: strip = boxQuad(b, b.a_lo, b.a_hi, b.b_hi, b.b_hi + step); break;
      }
      if (!quadFree(strip, grid)) {
        open[side] = false;
        continue;
      }
      switch (side) {
        case 0: b.a_lo -= step; break;
        case 1: b.a_hi += step; break;
        case 2: b.b_lo -= step; break;
        default: b.b_hi += step; break;
      }
      grown[side] += step;
      any = true;
    }
  }
  *box = b;
  return true;
}

}  // namespace g2t::refine::detail
