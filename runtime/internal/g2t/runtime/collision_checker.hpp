#pragma once
/// @file collision_checker.hpp
/// Answers "is the whole rig free standing at lattice state s?" and "is motion m from s free?" against
/// one OccupancyGrid, using a SweptFootprints table (see swept_footprint.hpp for the conservative
/// sampling bound). Cells outside the grid count as occupied, so leaving the map is a collision.
///
/// On construction (once per map: O(cells) plus O(blocks)) the exact squared Euclidean distance
/// transform of the map is computed (clearance2 of a cell: squared distance, cells^2, from its centre
/// to the nearest occupied or off-map cell centre) and each block's centre is turned into a linear
/// offset cy * width + cx for this grid; the table's runs are used as they are, not copied. Memory:
/// 4 bytes per map cell and per block (paper library and parking-lot map: 2.1 MB).
///
/// An edge check whose bounding box lies inside the grid walks the footprint's blocks
/// (swept_footprint.hpp): a block whose centre cell has clearance2 > r2 holds no occupied cell (all its
/// cells are within sqrt(r2) of the centre, every occupied cell farther), so it is skipped with one
/// look-up; otherwise its runs, clipped to the block's columns, are scanned 8 cells per load (row
/// offset dy * width computed per run, no bounds tests). Near the border it scans every run with bounds
/// tests instead. Either way the answer is exactly "some footprint cell is occupied" (a non-zero cell,
/// or one off the grid), as a plain scan of the cells would give. The grid and the table must outlive
/// the checker. Thread-safe for concurrent queries (const, no caches).
///
/// Measured (bench_runtime, 2-core shared machine): one motionFree on the paper maps with the paper
/// library, mean over random free start states, median of 5 repetitions: 120-160 ns (open area,
/// reverse parking), 170-180 ns (parking lot) (BM_PaperMotionFree); the synthetic test rig in open
/// space: 14-20 ns (BM_MotionCollisionCheck). Construction for a paper map: 2-15 ms.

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
