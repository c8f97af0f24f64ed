#pragma once
/// @file swept_footprint.hpp
/// Precomputed swept footprints: for every motion of a PrimitiveSet, the map cells that the whole
/// articulated rig (trailer, dolly and truck rectangles, model::footprintPolygons) covers while driving
/// it along its interpolated samples, and for every (heading, alpha) the cells of the rig standing still.
/// Conservative: every point of the swept region lies in a marked cell (rectangles grown by delta / 2 and
/// options.margin_m, closed-cell rasterisation); the sampling bound, the storage (row runs cut into B x B
/// blocks) and the symmetric reuse are argued in runtime/README.md. Primitives are position invariant,
/// so one table serves every start position.
///
/// Frame and units: offsets are integer map cells (dx, dy) from the map cell of the motion's start
/// lattice point (SweptFootprints::cellX/cellY), x and y along the world axes. Requirements
/// (std::invalid_argument otherwise): lattice resolution / map resolution is a positive integer k; the
/// lattice origin is the world origin, the map origin anywhere (its offset inside a cell is the "phase").
/// Immutable after construction; shareable between threads.

#include <cstdint>
#include <vector>

#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/planner_options.hpp"
#include "g2t/runtime/primitive_set.hpp"

namespace g2t::runtime {

/// Cells dx_begin <= dx < dx_end of row dy, offsets in map cells.
struct FootprintRun {
  int16_t dy = 0;
  int16_t dx_begin = 0;
  int16_t dx_end = 0;
};

/// One tile of a footprint: its cells are those of the runs [run_begin, run_begin + run_count) of the
/// table clipped to columns dx_begin <= dx < dx_begin + blockCells(); all are within squared distance
/// r2 (cells^2) of the centre offset (cx, cy). The runs are all in the tile's rows; some may miss its
/// columns (they clip to nothing).
struct FootprintBlock {
  int16_t cx = 0, cy = 0;
  int32_t r2 = 0;
  uint32_t run_begin = 0;
  uint16_t run_count = 0;
  int16_t dx_begin = 0;
};

/// Extent of a footprint, cells (inclusive).
struct CellBox {
  int32_t min_dx = 0, max_dx = 0, min_dy = 0, max_dy = 0;
};

class SweptFootprints {
 public:
  /// Throws std::invalid_argument naming the bad resolution, origin or option.
  SweptFootprints(const PrimitiveSet& set, double map_resolution_m, double map_origin_x_m, double map_origin_y_m,
                  const SweptFootprintOptions& options = {});
  /// Same as above for `grid`'s resolution and origin.
  SweptFootprints(const PrimitiveSet& set, const OccupancyGrid& grid, const SweptFootprintOptions& options = {});

  /// Whether this table fits `grid` (same resolution and origin phase).
  bool compatibleWith(const OccupancyGrid& grid) const;

  double mapResolution() const { return map_resolution_; }
  /// Map cells per lattice step.
  int cellsPerLatticeStep() const { return k_; }
  /// Map cell index of lattice position x (or y) for the map origin this table was built for.
  int32_t cellX(int32_t lattice_x, const OccupancyGrid& grid) const;
  int32_t cellY(int32_t lattice_y, const OccupancyGrid& grid) const;

  /// Runs of motion m (index into PrimitiveSet::motions()).
  const FootprintRun* motionRunsBegin(uint32_t m) const { return runs_.data() + motion_runs_[m]; }
  const FootprintRun* motionRunsEnd(uint32_t m) const { return runs_.data() + motion_runs_[m + 1]; }
  const CellBox& motionBox(uint32_t m) const { return motion_box_[m]; }
  /// Runs of the rig standing at (heading, alpha).
  const FootprintRun* stateRunsBegin(int heading, int alpha) const;
  const FootprintRun* stateRunsEnd(int heading, int alpha) const;
  const CellBox& stateBox(int heading, int alpha) const;
  /// First run of the table: FootprintBlock::run_begin indexes from here.
  const FootprintRun* runs() const { return runs_.data(); }

  /// Blocks of motion m / of the standing rig, in tile order (by rows, then columns).
  const FootprintBlock* motionBlocksBegin(uint32_t m) const { return blocks_.data() + motion_blocks_[m]; }
  const FootprintBlock* motionBlocksEnd(uint32_t m) const { return blocks_.data() + motion_blocks_[m + 1]; }
  const FootprintBlock* stateBlocksBegin(int heading, int alpha) const;
  const FootprintBlock* stateBlocksEnd(int heading, int alpha) const;
  /// First block of the table (all footprints' blocks are contiguous, motions first, in index order).
  const FootprintBlock* blocks() const { return blocks_.data(); }
  int blockCells() const { return block_cells_; }

  std::size_t motionCount() const { return motion_box_.size(); }
  /// Number of cells the table represents (all motions and standing states).
  std::size_t totalCells() const { return total_cells_; }
  std::size_t totalRuns() const { return runs_.size(); }
  std::size_t totalBlocks() const { return blocks_.size(); }
  /// Heap memory of the table, bytes.
  std::size_t memoryBytes() const;
  /// Motions whose cells were mapped from a symmetric motion rather than rasterised.
  std::size_t reusedMotionCount() const { return reused_motions_; }
  const PrimitiveSet& primitiveSet() const { return *set_; }

 private:
  void build(const SweptFootprintOptions& options);

  const PrimitiveSet* set_;
  double map_resolution_ = 0.0;
  int k_ = 1;
  double phase_x_ = 0.0, phase_y_ = 0.0;  // lattice point's position inside its cell, cells in [0, 1)
  int block_cells_ = 16;
  std::vector<FootprintRun> runs_;
  std::vector<FootprintBlock> blocks_;
  std::vector<uint32_t> motion_runs_, state_runs_;      // sizes motions + 1, starts + 1
  std::vector<uint32_t> motion_blocks_, state_blocks_;  // sizes motions + 1, starts + 1
  std::vector<CellBox> motion_box_, state_box_;
  std::size_t total_cells_ = 0;
  std::size_t reused_motions_ = 0;
};

}  // namespace g2t::runtime
