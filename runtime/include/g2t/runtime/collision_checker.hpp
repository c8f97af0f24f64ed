#pragma once
/// @file collision_checker.hpp
/// Answers "is the whole rig free standing at lattice state s?" and "is motion m from s free?" against
/// one OccupancyGrid, using a SweptFootprints table (see swept_footprint.hpp for the conservative
/// sampling bound). Cells outside the grid count as occupied, so leaving the map is a collision.
///
/// On construction the table's (dx, dy) offsets are turned into linear offsets dy * width + dx for this
/// grid, so an edge check whose bounding box lies inside the grid is one loop over int32 offsets with no
/// bounds test; near the border it falls back to per-cell bounds tests. The grid and the table must
/// outlive the checker. Thread-safe for concurrent queries (const, no caches).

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
  bool free(int32_t cx, int32_t cy, const CellOffset* b, const CellOffset* e, const int32_t* lin,
            const CellBox& box) const;

  const SweptFootprints* fp_;
  const OccupancyGrid* grid_;
  const uint8_t* cells_;
  int32_t width_, height_;
  int32_t k_, base_x_, base_y_;  // map cell of lattice x: x * k_ + base_x_
  std::vector<int32_t> linear_;  // one per CellOffset of the table, same indexing
};

}  // namespace g2t::runtime
