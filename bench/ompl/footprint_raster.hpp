#pragma once
/// @file footprint_raster.hpp
/// Benchmark-only collision test of one rig configuration against an OccupancyGrid: the three body
/// rectangles of model::footprintPolygons (trailer, dolly, truck), each rasterised conservatively - every
/// map cell the closed rectangle touches - and looked up with OccupancyGrid::occupied (cells outside the
/// grid count as occupied, so leaving the map is a collision). This is the same footprint and the same
/// "touched cell is occupied" rule as the runtime's standing-rig check (CollisionChecker::stateFree), but
/// evaluated at an arbitrary continuous pose, which is what a sampling-based planner needs; the runtime's
/// table-based checker only answers for lattice states and library motions.
///
/// Units and frames: poses p = (x3, y3, theta3, beta3, beta2) in metres / radians, world frame of the
/// grid (see occupancy_grid.hpp for the cell convention).

#include <algorithm>
#include <array>
#include <cmath>

#include "g2t/model/body_poses.hpp"
#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::bench {

/// True when no map cell touched by the closed convex quadrilateral `quad` (world frame, m) is occupied.
/// Row by row: the quad is clipped to the horizontal slab of cell row iy and every cell between the
/// clipped part's smallest and largest x is tested - exact for a convex polygon, up to cells that only
/// touch it along an edge (counted as touched: conservative).
inline bool quadFree(const runtime::OccupancyGrid& grid, const std::array<model::Point<double>, 4>& quad) {
  const double inv = 1.0 / grid.resolution();
  std::array<double, 4> u{}, v{};  // corners in cell units
  double v_min = INFINITY, v_max = -INFINITY;
  for (int i = 0; i < 4; ++i) {
    u[i] = (quad[i].x - grid.originX()) * inv;
    v[i] = (quad[i].y - grid.originY()) * inv;
    v_min = std::min(v_min, v[i]);
    v_max = std::max(v_max, v[i]);
  }
  const int row_lo = static_cast<int>(std::floor(v_min)), row_hi = static_cast<int>(std::floor(v_max));
  for (int iy = row_lo; iy <= row_hi; ++iy) {
    const double lo = std::max(static_cast<double>(iy), v_min), hi = std::min(static_cast<double>(iy + 1), v_max);
    double x_lo = INFINITY, x_hi = -INFINITY;
    for (int i = 0; i < 4; ++i) {
      const int j = (i + 1) & 3;
      const double va = v[i], vb = v[j];
      // Parameter interval of edge i -> j inside the slab [lo, hi].
      double t0 = 0.0, t1 = 1.0;
      if (va == vb) {
        if (va < lo || va > hi) continue;
      } else {
        double ta = (lo - va) / (vb - va), tb = (hi - va) / (vb - va);
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
        if (t0 > t1) continue;
      }
      const double xa = u[i] + t0 * (u[j] - u[i]), xb = u[i] + t1 * (u[j] - u[i]);
      x_lo = std::min({x_lo, xa, xb});
      x_hi = std::max({x_hi, xa, xb});
    }
    if (!(x_lo <= x_hi)) continue;
    const int ix_hi = static_cast<int>(std::floor(x_hi));
    for (int ix = static_cast<int>(std::floor(x_lo)); ix <= ix_hi; ++ix) {
      if (grid.occupied(ix, iy)) return false;
    }
  }
  return true;
}

/// The whole rig standing at pose p touches no occupied (or off-map) cell.
inline bool rigFree(const runtime::OccupancyGrid& grid, const model::VehicleParams& vehicle, const model::Pose<double>& p) {
  const model::FootprintPolygons f = model::footprintPolygons(vehicle, p);
  return quadFree(grid, f.trailer) && quadFree(grid, f.dolly) && quadFree(grid, f.truck);
}

}  // namespace g2t::bench
