#pragma once
/// @file footprint_check.hpp
/// Exact convex-polygon-against-grid tests for the refinement (independent of the runtime's swept
/// footprints): a polygon collides when it overlaps any occupied cell or leaves the grid (A*'s map
/// semantics: unknown and outside count as occupied). Cells are closed squares; overlaps thinner than
/// 1e-9 m are ignored. Also the safe boxes of the corridor constraints. Pure functions, thread-safe.
/// The tests run on OccupancyRows, the grid with per-row prefix counts of its occupied cells, so that a
/// polygon costs one lookup per grid row it covers rather than one per cell, and with a summed-area
/// table, so that a polygon whose bounding cells are all free costs one lookup.

#include <array>
#include <cstdint>
#include <vector>

#include "g2t/model/body_poses.hpp"
#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::refine::detail {

using Quad = std::array<model::Point<double>, 4>;

/// The grid with, per row, the number of occupied cells left of every column, and the summed-area table
/// of the occupied cells (8 bytes per cell together, built in one pass). Keeps a reference to the grid,
/// which must outlive it.
class OccupancyRows {
 public:
  explicit OccupancyRows(const runtime::OccupancyGrid& grid);
  const runtime::OccupancyGrid& grid() const { return *grid_; }
  /// True when a cell ix0..ix1 of row iy is occupied or outside the grid (ix0 <= ix1).
  bool anyOccupied(int iy, int ix0, int ix1) const {
    if (iy < 0 || iy >= h_ || ix0 < 0 || ix1 >= w_) return true;
    const uint32_t* r = prefix_.data() + static_cast<std::size_t>(iy) * (w_ + 1);
    return r[ix1 + 1] != r[ix0];
  }
  /// True when a cell of columns ix0..ix1 and rows iy0..iy1 is occupied or outside the grid.
  bool anyOccupied(int ix0, int iy0, int ix1, int iy1) const {
    if (iy0 < 0 || iy1 >= h_ || ix0 < 0 || ix1 >= w_) return true;
    const std::size_t W = static_cast<std::size_t>(w_) + 1;
    return area_[(iy1 + 1) * W + ix1 + 1] + area_[iy0 * W + ix0] != area_[iy0 * W + ix1 + 1] + area_[(iy1 + 1) * W + ix0];
  }

 private:
  const runtime::OccupancyGrid* grid_;
  int w_ = 0, h_ = 0;
  std::vector<uint32_t> prefix_;
  std::vector<uint32_t> area_;  ///< (h + 1) x (w + 1): occupied cells in rows < iy, columns < ix
};

/// True when the convex quadrilateral overlaps no occupied or outside cell.
bool quadFree(const Quad& q, const OccupancyRows& grid);

/// True when all three body rectangles of pose p = (x3, y3, theta3, beta3, beta2) are free.
bool poseFree(const model::VehicleParams& v, const model::Pose<double>& p, const OccupancyRows& grid);

/// An oriented box: frame origin (ox, oy), heading psi; extent [a_lo, a_hi] along psi, [b_lo, b_hi] across.
struct SafeBox {
  double ox = 0.0, oy = 0.0, psi = 0.0;
  double a_lo = 0.0, a_hi = 0.0, b_lo = 0.0, b_hi = 0.0;
};

/// The body rectangle `r` placed at `origin` with `heading`, grown side by side in steps of `step` m
/// (at most `max_growth` m per side) while it stays free. Returns false when the rectangle itself is
/// not free (then `box` is the rectangle).
bool growSafeBox(const model::BodyRect& r, const model::Point<double>& origin, double heading,
                 const OccupancyRows& grid, double step, double max_growth, SafeBox* box);

}  // namespace g2t::refine::detail
