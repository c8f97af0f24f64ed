#pragma once
/// @file collision_checker.hpp
/// Answers "is the whole rig free standing at lattice state s?" and "is motion m from s free?" against
/// one OccupancyGrid, using a SweptFootprints table (see swept_footprint.hpp for the conservative
/// sampling bound). Cells outside the grid count as occupied, so leaving the map is a collision.
///
/// On construction (once per map: O(cells) plus O(table size)) the table's (dx, dy) offsets are turned
/// into linear offsets dy * width + dx for this grid, and the exact squared Euclidean distance transform
/// of the map is computed (clearance2 of a cell: squared distance, cells^2, from its centre to the
/// nearest occupied or off-map cell centre). An edge check whose bounding box lies inside the grid walks
/// the footprint's blocks (swept_footprint.hpp): a block whose centre cell has clearance2 > r2 holds no
/// occupied cell (all its cells are within sqrt(r2) of the centre, every occupied cell farther), so it
/// is skipped with one look-up; otherwise its cells are scanned (int32 offsets, no bounds tests). The
/// answer is exactly "some footprint cell is occupied", as a plain scan would give. Near the border it
/// falls back to per-cell bounds tests. The grid and the table must outlive the checker. Thread-safe for
/// concurrent queries (const, no caches).

#include <cstdint>
#include <vector>

#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/swept_footprint.hpp"

namespace g2t::runtime {

class CollisionChecker {
 public:
  /// Throws std::invalid_argument if the table was built for another resolution or origin phase.
  CollisionChecker(const SweptFootprints& footprints, const OccupancyGrid& grid);

  /// The rig standing at s (its exact rectangles, rasterised conservatively) touches no occupied cell.
  bool stateFree(const LatticeState& s) const;
  /// The rig's swept footprint along motion m (index into PrimitiveSet::motions()) started at s touches
  /// no occupied cell. m must be a motion of s's (heading, alpha); not checked here (hot path).
  bool motionFree(const LatticeState& s, uint32_t m) const;

  const OccupancyGrid& grid() const { return *grid_; }
  const SweptFootprints& footprints() const { return *fp_; }

 private:
  bool free(int32_t cx, int32_t cy, const FootprintBlock* bb, const FootprintBlock* be, const CellBox& box) const;

 public:
  /// Squared clearance of map cell (ix, iy), cells^2 (see above); for tests and diagnostics.
  int32_t clearance2(int ix, int iy) const { return clear2_[static_cast<std::size_t>(iy) * width_ + ix]; }

 private:

  const SweptFootprints* fp_;
  const OccupancyGrid* grid_;
  const uint8_t* cells_;
  int32_t width_, height_;
  int32_t k_, base_x_, base_y_;  // map cell of lattice x: x * k_ + base_x_
  std::vector<int32_t> linear_;  // one per CellOffset of the table, same indexing
  std::vector<int32_t> block_centre_;  // linear offset of each block's centre, same indexing as blocks()
  std::vector<int32_t> clear2_;  // per map cell
};

}  // namespace g2t::runtime
