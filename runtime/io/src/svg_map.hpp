#pragma once
/// @file svg_map.hpp
/// (private) Draws an occupancy grid into an SVG: free background, light metre grid, occupied cells as
/// merged rectangles (runs per row, and identical runs of consecutive rows joined) so files stay small.

#include "g2t/runtime/occupancy_grid.hpp"
#include "svg_builder.hpp"

namespace g2t::io::detail {

/// Returns the number of <rect> elements used for the occupied cells.
int drawMap(SvgBuilder& svg, const runtime::OccupancyGrid& map, const SvgFrame& frame);

/// A "nice" length (1, 2 or 5 times a power of ten) close to `approx` (> 0).
double niceStep(double approx);

}  // namespace g2t::io::detail
