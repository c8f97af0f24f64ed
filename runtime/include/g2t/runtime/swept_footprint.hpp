#pragma once
/// @file swept_footprint.hpp
/// Precomputed swept footprints: for every motion of a PrimitiveSet, the map cells that the whole
/// articulated rig (trailer, dolly and truck rectangles, model::footprintPolygons) covers while driving
/// it, as integer (dx, dy) offsets from the map cell of the motion's start lattice point; and for every
/// (heading, alpha) the cells of the rig standing still. Primitives are position invariant, so one table
/// serves every start position; checking an edge is then a loop over a small integer array.
/// Offsets are deduplicated and grouped into blocks of block_cells x block_cells offsets (block
/// (floor(dx / B), floor(dy / B))); each block stores a centre offset and the largest squared distance
/// r2 from it to its cells, so that a checker can prove a whole block free with one clearance look-up
/// (collision_checker.hpp). Within a block the cells are sorted by (dy, dx), i.e. memory order.
///
/// Built once per map resolution and origin phase. Requirements (std::invalid_argument otherwise):
/// lattice resolution / map resolution must be a positive integer k (e.g. 0.5 m lattice on a 0.25 m map:
/// k = 2), because then every lattice point sits at the same place inside its map cell. The lattice
/// origin is the world origin; the map origin may be anywhere (its offset inside a cell is the "phase").
///
/// Sampling bound (why no occupied cell can slip between samples). The checked motion is the primitive's
/// stored samples joined by linear interpolation of (x3, y3, theta3, beta3, beta2) - the same path the
/// planner outputs. Between two samples every body point travels at most
///   D = |dp3| + rho3 |dtheta3|                                   (trailer),
///       |dp3| + L3 |dtheta3| + rho2 |dtheta2|                    (dolly),
///       |dp3| + L3 |dtheta3| + L2 |dtheta2| + M1 |dtheta1| + rho1 |dtheta1|   (truck),
/// where rho is the largest distance from a body's origin to a corner of its rectangle and
/// theta2 = theta3 + beta3, theta1 = theta2 + beta2 (a point at distance rho from a rotating origin
/// moves at most rho x angle). Each sample interval is split into ceil(D / delta) equal steps, so no
/// point moves more than delta between steps; every point of the swept region is thus within delta / 2
/// of the same body point at a step, and the union of the rectangles grown by delta / 2 on every side,
/// each rasterised conservatively (every cell the closed rectangle touches), contains the whole swept
/// region. The result is exact-conservative: it can only over-approximate, by at most delta / 2 plus
/// the cell quantisation.

#include <cstdint>
#include <vector>

#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/primitive_set.hpp"

namespace g2t::runtime {

struct SweptFootprintOptions {
  /// delta above, as a fraction of the map cell size. Smaller: less over-approximation (delta / 2 per
  /// side) but more steps, i.e. slower precomputation (the table itself barely grows, cells are
  /// deduplicated). 0.25 grows the rectangles by 1/8 cell - small against the up-to-one-cell
  /// quantisation of conservative rasterisation. Measured: 576 motions of a 6 m test rig on a 0.25 m
  /// map in ~0.1 s (bench_runtime); the paper library (5160 motions, full-size rig, 19.6 M cells) takes
  /// ~10 s of CPU on a 0.25 m map (bench_paper_scenarios BM_MapPrecompute), spread over the worker
  /// threads - once per map resolution / origin phase, not per plan. Cost grows with swept area / delta.
  double max_point_step_cells = 0.25;
  /// Side of the offset blocks, cells (1..64). A block costs one clearance look-up when the map is clear
  /// within its radius (~0.7 B cells) and a scan of its cells otherwise: larger blocks need fewer
  /// look-ups in open space but fall back to scanning more often near obstacles. 8 (2 m on a 0.25 m
  /// map): a full-size swept footprint (~20 m x 4 m) is ~30 blocks instead of ~2000 cells, and most
  /// parking-lot aisles are wider than a block's radius. Does not change which cells are checked.
  int block_cells = 8;
  /// Worker threads for the build (motions are independent; the table is identical for any count).
  /// 0: std::thread::hardware_concurrency(). Set 1 when the caller runs builds in parallel itself.
  int threads = 0;
};

/// A group of a footprint's offsets: cells [begin, next block's begin) of the table, all within
/// squared distance r2 (cells^2) of the centre offset.
struct FootprintBlock {
  int16_t cx = 0, cy = 0;
  int32_t r2 = 0;
  uint32_t begin = 0;
};

/// A map-cell offset, cells.
struct CellOffset {
  int16_t dx = 0;
  int16_t dy = 0;
};

/// Extent of an offset list, cells (inclusive).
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

  /// Offsets of motion m (index into PrimitiveSet::motions()).
  const CellOffset* motionBegin(uint32_t m) const { return cells_.data() + motion_begin_[m]; }
  const CellOffset* motionEnd(uint32_t m) const { return cells_.data() + motion_begin_[m + 1]; }
  const CellBox& motionBox(uint32_t m) const { return motion_box_[m]; }
  /// Offsets of the rig standing at (heading, alpha).
  const CellOffset* stateBegin(int heading, int alpha) const;
  const CellOffset* stateEnd(int heading, int alpha) const;
  const CellBox& stateBox(int heading, int alpha) const;

  /// Blocks of motion m / of the standing rig; a block's cells end where the next block's begin
  /// (blocks of one footprint are contiguous, and the last one ends at motionEnd / stateEnd).
  const FootprintBlock* motionBlocksBegin(uint32_t m) const { return blocks_.data() + motion_blocks_[m]; }
  const FootprintBlock* motionBlocksEnd(uint32_t m) const { return blocks_.data() + motion_blocks_[m + 1]; }
  const FootprintBlock* stateBlocksBegin(int heading, int alpha) const;
  const FootprintBlock* stateBlocksEnd(int heading, int alpha) const;
  const std::vector<FootprintBlock>& blocks() const { return blocks_; }
  int blockCells() const { return block_cells_; }

  std::size_t motionCount() const { return motion_box_.size(); }
  std::size_t totalCells() const { return cells_.size(); }
  const PrimitiveSet& primitiveSet() const { return *set_; }

 private:
  void build(const SweptFootprintOptions& options);

  const PrimitiveSet* set_;
  double map_resolution_ = 0.0;
  int k_ = 1;
  double phase_x_ = 0.0, phase_y_ = 0.0;  // lattice point's position inside its cell, cells in [0, 1)
  std::vector<CellOffset> cells_;
  std::vector<uint32_t> motion_begin_, state_begin_;  // sizes motions + 1, starts + 1
  std::vector<CellBox> motion_box_, state_box_;
  int block_cells_ = 8;
  std::vector<FootprintBlock> blocks_;               // one sentinel at the end (begin = cells_.size())
  std::vector<uint32_t> motion_blocks_, state_blocks_;  // sizes motions + 1, starts + 1
};

}  // namespace g2t::runtime
