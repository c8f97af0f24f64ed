#pragma once
// The grid the collision checker works on (internal; contract in planner.hpp, "Maps of any resolution").
// The context's swept-footprint table is built once, for cells of the checker resolution c = lattice
// resolution / n with a cell corner on every lattice point. A map at exactly that resolution and phase is
// checked as it is; any other map is turned into a checker grid by conservativeCheckerGrid().

#include <chrono>
#include <optional>

#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::runtime::detail {

/// Tolerance, in cells, within which a map cell edge counts as lying on a checker cell edge (and a map
/// origin as on the checker grid); see conservativeCheckerGrid.
constexpr double kEdgeTolerance = 1e-9;

/// Whether `map` can be checked as it is: resolution within 1e-9 (relative) of `checker_resolution_m` and
/// its origin on a multiple of it (within kEdgeTolerance cells).
bool isCheckerAligned(const OccupancyGrid& map, double checker_resolution_m);

/// The checker grid of `map`: cells [i c, (i + 1) c) x [j c, (j + 1) c) (c = checker_resolution_m, world
/// frame) covering the map's extent. A checker cell is occupied when the open intersection with it of some
/// occupied map cell, or of the outside of the map, is non-empty. Hence every point of an occupied map cell
/// or outside the map lies in a closed occupied checker cell (an interior point of the map cell lies in
/// some checker cell the map cell overlaps with positive area; a boundary point is a limit of such
/// points, and the checker cells are finitely many and closed), so a footprint that touches no occupied
/// checker cell touches no occupied map cell. Map cell edges within kEdgeTolerance checker cells of a
/// checker cell edge are taken as on it (so a map aligned with the checker grid is not grown by a cell for
/// round-off); this is the only approximation and is below 1e-9 c. The over-approximation is at most one
/// checker cell per side of an obstacle (less where the edges align). Returns nothing if `deadline`
/// passes before it is done (checked once per checker row). Cost: O(map cells + checker cells).
std::optional<OccupancyGrid> conservativeCheckerGrid(const OccupancyGrid& map, double checker_resolution_m,
                                                     std::chrono::steady_clock::time_point deadline);

}  // namespace g2t::runtime::detail
