#pragma once
/// @file footprint_check.hpp
/// Exact convex-polygon-against-grid tests for the refinement (independent of the runtime's swept
/// footprints): a polygon collides when it overlaps any occupied cell or leaves the grid (A*'s map
/// semantics: unknown and outside count as occupied). Cells are closed squares; overlaps thinner than
/// 1e-9 m are ignored. Also the safe boxes of the corridor constraints. Pure functions, thread-safe.

#include <array>

#include "g2t/model/body_poses.hpp"
#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::refine::detail {

using Quad = std::array<model::Point<double>, 4>;

/// True when the convex quadrilateral overlaps no occupied or outside cell.
bool quadFree(const Quad& q, const runtime::OccupancyGrid& grid);

/// True when all three body rectangles of pose p = (x3, y3, theta3, beta3, beta2) are free.
bool poseFree(const model::VehicleParams& v, const model::Pose<double>& p, const runtime::OccupancyGrid& grid);

/// An oriented box: frame origin (ox, oy), heading psi; extent [a_lo, a_hi] along psi, [b_lo, b_hi] across.
struct SafeBox {
  double ox = 0.0, oy = 0.0, psi = 0.0;
  double a_lo = 0.0, a_hi = 0.0, b_lo = 0.0, b_hi = 0.0;
};

/// The body rectangle `r` placed at `origin` with `heading`, grown side by side in steps of `step` m
/// (at most `max_growth` m per side) while it stays free. Returns false when the rectangle itself is
/// not free (then `box` is the rectangle).
bool growSafeBox(const model::BodyRect& r, const model::Point<double>& origin, double heading,
                 const runtime::OccupancyGrid& grid, double step, double max_growth, SafeBox* box);

}  // namespace g2t::refine::detail
