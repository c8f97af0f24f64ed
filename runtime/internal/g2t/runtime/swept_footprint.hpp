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
#include <memory>
#include <vector>

#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/planner_options.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

/// The table's records are the library format's (schema/README.md, /footprints), so that a stored table
/// is used in place: FootprintRun (cells dx_begin <= dx < dx_end of row dy), FootprintBlock (one B x B
/// tile: runs [run_begin, run_begin + run_count) clipped to columns [dx_begin, dx_begin + B), all within
/// squared distance r2 of the centre (cx, cy)), CellBox (extent, inclusive).
using FootprintRun = schema::FootprintRun;
using FootprintBlock = schema::FootprintBlock;
using CellBox = schema::CellBox;

/// Layout version of the table as stored in a library (schema::FootprintTable::version); bump when what
/// the table holds or how it is built changes, so that stored tables of older builds are not used.
/// 2: the key covers the trajectories' records, no longer their samples (samples read on demand).
constexpr int32_t kFootprintTableVersion = 2;

/// Hash of every input of the table for `set` at map resolution `map_resolution_m` with a lattice point on
/// a cell corner: the layout version, the options, the vehicle, the lattice, and per motion its record
/// with its trajectory's record (sample count, T, length_m, cost, verify errors) - not the samples it is
/// rasterised from, so that a planner reading samples on demand needs none of them (a file whose samples
/// were edited while every record was kept is not noticed here; `lattice-factory verify` rebuilds the
/// table from the samples). O(motions).
uint64_t footprintTableKey(const PrimitiveSet& set, double map_resolution_m, const SweptFootprintOptions& options);

class SweptFootprints;

/// The table for `set` at map resolution `map_resolution_m` with a lattice point on a cell corner: the
/// library's stored one (schema::Library::footprints, used in place) when its version, resolution and key
/// are those of `options`, else built here. Throws what the constructors throw.
std::unique_ptr<const SweptFootprints> footprintTableFor(const PrimitiveSet& set, double map_resolution_m,
                                                         const SweptFootprintOptions& options);

class SweptFootprints {
 public:
  /// Throws std::invalid_argument naming the bad resolution, origin or option.
  SweptFootprints(const PrimitiveSet& set, double map_resolution_m, double map_origin_x_m, double map_origin_y_m,
                  const SweptFootprintOptions& options = {});
  /// Same as above for `grid`'s resolution and origin.
  SweptFootprints(const PrimitiveSet& set, const OccupancyGrid& grid, const SweptFootprintOptions& options = {});
  /// Uses `stored` in place (it must outlive this object): a table at stored.map_resolution_m with the
  /// lattice point on a cell corner. The caller has compared stored.key with footprintTableKey() for the
  /// options it wants; throws std::invalid_argument if `stored` does not fit `set` (version, resolution,
  /// footprint count) - its structure was checked by the schema reader.
  SweptFootprints(const PrimitiveSet& set, const schema::FootprintTable& stored);
  SweptFootprints(const SweptFootprints&) = delete;
  SweptFootprints& operator=(const SweptFootprints&) = delete;

  /// The table in the library format (a copy), with `key`, for the factory to store.
  schema::FootprintTable toStored(uint64_t key) const;
  /// Whether the table is a library's stored one (not built here).
  bool stored() const { return t_ != &own_; }

  /// Whether this table fits `grid` (same resolution and origin phase).
  bool compatibleWith(const OccupancyGrid& grid) const;

  double mapResolution() const { return map_resolution_; }
  /// Map cells per lattice step.
  int cellsPerLatticeStep() const { return k_; }
  /// Map cell index of lattice position x (or y) for the map origin this table was built for.
  int32_t cellX(int32_t lattice_x, const OccupancyGrid& grid) const;
  int32_t cellY(int32_t lattice_y, const OccupancyGrid& grid) const;

  /// Runs of motion m (index into PrimitiveSet::motions()).
  const FootprintRun* motionRunsBegin(uint32_t m) const { return t_->runs.data() + t_->run_offset[m]; }
  const FootprintRun* motionRunsEnd(uint32_t m) const { return t_->runs.data() + t_->run_offset[m + 1]; }
  const CellBox& motionBox(uint32_t m) const { return t_->box[m]; }
  /// Runs of the rig standing at (heading, alpha).
  const FootprintRun* stateRunsBegin(int heading, int alpha) const;
  const FootprintRun* stateRunsEnd(int heading, int alpha) const;
  const CellBox& stateBox(int heading, int alpha) const;
  /// First run of the table: FootprintBlock::run_begin indexes from here.
  const FootprintRun* runs() const { return t_->runs.data(); }

  /// Blocks of motion m / of the standing rig, in tile order (by rows, then columns).
  const FootprintBlock* motionBlocksBegin(uint32_t m) const { return t_->blocks.data() + t_->block_offset[m]; }
  const FootprintBlock* motionBlocksEnd(uint32_t m) const { return t_->blocks.data() + t_->block_offset[m + 1]; }
  const FootprintBlock* stateBlocksBegin(int heading, int alpha) const;
  const FootprintBlock* stateBlocksEnd(int heading, int alpha) const;
  /// First block of the table (all footprints' blocks are contiguous, motions first, in index order).
  const FootprintBlock* blocks() const { return t_->blocks.data(); }
  int blockCells() const { return t_->block_cells; }

  std::size_t motionCount() const { return motions_; }
  /// Number of cells the table represents (all motions and standing states).
  std::size_t totalCells() const { return t_->total_cells; }
  std::size_t totalRuns() const { return t_->runs.size(); }
  std::size_t totalBlocks() const { return t_->blocks.size(); }
  /// Heap memory of the table, bytes (0 for a library's stored table: the Library holds it).
  std::size_t memoryBytes() const;
  /// Motions whose cells were mapped from a symmetric motion rather than rasterised.
  std::size_t reusedMotionCount() const { return t_->reused_motions; }
  const PrimitiveSet& primitiveSet() const { return *set_; }

 private:
  void build(const SweptFootprintOptions& options);
  /// Footprint index of the standing rig at (heading, alpha) (after the motions).
  std::size_t stateIndex(int heading, int alpha) const;

  const PrimitiveSet* set_;
  double map_resolution_ = 0.0;
  int k_ = 1;
  double phase_x_ = 0.0, phase_y_ = 0.0;  // lattice point's position inside its cell, cells in [0, 1)
  std::size_t motions_ = 0;
  // Footprints 0 .. motions - 1 are the motions, then one per start (heading, alpha).
  schema::FootprintTable own_;                   // built here, unless a stored table is used
  const schema::FootprintTable* t_ = &own_;      // the table in use
};

}  // namespace g2t::runtime
