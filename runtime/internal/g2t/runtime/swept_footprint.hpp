#pragma once
/// @file swept_footprint.hpp
/// Precomputed swept footprints: for every motion of a PrimitiveSet, the map cells that the whole
/// articulated rig (trailer, dolly and truck rectangles, model::footprintPolygons) covers while driving
/// it; and for every (heading, alpha) the cells of the rig standing still. Primitives are position
/// invariant, so one table serves every start position.
///
/// Frame and units. Offsets are integer map cells (dx, dy) from the map cell of the motion's start
/// lattice point (the cell containing it; SweptFootprints::cellX/cellY), x and y along the world axes.
///
/// Storage. Each footprint is stored once, as row runs: FootprintRun {dy, dx_begin, dx_end} is the
/// cells dx_begin <= dx < dx_end of row dy; a footprint's runs are disjoint, non-adjacent within a
/// row, and sorted by (dy, dx_begin). Swept footprints are compact regions (about one run per row): the
/// paper library's 19.6 M cells are 0.75 M runs of 6 bytes. On top of the runs, a footprint is cut into
/// blocks of B x B cells, B = block_cells (tile (floor(dx / B), floor(dy / B))): a FootprintBlock names
/// the tile's first column and the runs of its rows that meet it (clipped to the tile's columns on
/// use), its centre offset and the largest squared distance r2 from the centre to its cells, so that a
/// checker can prove a whole block free with one clearance look-up (collision_checker.hpp). Every cell
/// of a footprint lies in exactly one of its blocks.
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
///
/// The real motion. The rig really moves along eq. (1) driven by the primitive's steering profile, not
/// along the interpolated samples; the two differ by far less than the delta / 2 growth. Tested
/// (tests/e2e/test_footprint_bound.cpp, a factory library, 0.25 m cells, defaults): for the 504 motions of
/// four start headings, the real motion re-simulated independently (RK4, 2 mm steps) with its exact
/// rectangles grown by 1 cm lies in the marked cells, and a map with any one cell under the real rig
/// occupied makes motionFree false. Grown by 2 cm, 4 of the 504 motions leave the marked cells.
///
/// Symmetric reuse (SweptFootprintOptions::reuse_symmetries). When the lattice point sits on a cell
/// corner (origin phase 0 in x and y, e.g. a map origin at a multiple of the map resolution, as in the
/// paper maps), the grid's symmetries (model::gridSymmetries(): rotations by 90 degrees and reflections)
/// about the lattice point map the map's cells onto cells: cell (i, j) = [i, i + 1] x [j, j + 1] goes to
/// the cell covering its image square. A motion whose stored samples are, within 1e-9 m and 1e-9 rad per
/// component, the image under such a symmetry of an earlier motion's samples (factory::forwardPrimitive
/// makes them so) then gets that motion's cells mapped instead of being rasterised: the rig's
/// rectangles are symmetric about their long axes, and the interpolated path, its step subdivision and
/// the closed-cell touching test all commute with the symmetry. Every such motion is checked sample by
/// sample at build time; any other motion is rasterised. To stay conservative despite the 1e-9
/// tolerance, the motions' rectangles are then grown by a further margin bounding how far the tolerance
/// can move a body point (a few 1e-8 m for a full-size rig; it changed no cell of the paper library).
/// The paper library: 648 of 5160 motions rasterised, 4512 mapped.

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
