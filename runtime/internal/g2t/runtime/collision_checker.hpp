#pragma once
/// @file collision_checker.hpp
/// Answers "is the whole rig free standing at lattice state s?" and "is motion m from s free?" against
/// one OccupancyGrid, using a SweptFootprints table. Cells outside the grid count as occupied, so
/// leaving the map is a collision. Built once per map (O(cells) + O(blocks): the exact squared distance
/// transform and the blocks' centre offsets; 4 bytes per map cell and per block). A query's answer is
/// exactly "some footprint cell is occupied or off the grid"; the block skipping that makes it fast is
/// explained in runtime/README.md. The grid and the table must outlive the checker. Thread-safe for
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

  /// Squared clearance of map cell (ix, iy), cells^2 (see above); for tests and diagnostics.
  /// Throws std::out_of_range for a cell outside the grid.
  int32_t clearance2(int ix, int iy) const;
  /// Heap memory of the checker (distance transform and block centres), bytes; the table is not included.
  std::size_t memoryBytes() const { return (clear2_.capacity() + block_centre_.capacity()) * sizeof(int32_t); }

 private:
  bool free(int32_t cx, int32_t cy, const FootprintBlock* bb, const FootprintBlock* be, const FootprintRun* rb,
            const FootprintRun* re, const CellBox& box) const;

  const SweptFootprints* fp_;
  const OccupancyGrid* grid_;
  const uint8_t* cells_;
  const FootprintRun* runs_;     // the table's runs (FootprintBlock::run_begin indexes from here)
  int32_t width_, height_;
  int32_t k_, base_x_, base_y_;  // map cell of lattice x: x * k_ + base_x_
  int32_t block_cells_;
  std::vector<int32_t> clear2_;        // per map cell
  std::vector<int32_t> block_centre_;  // per block of the table: linear offset cy * width + cx
};

}  // namespace g2t::runtime
