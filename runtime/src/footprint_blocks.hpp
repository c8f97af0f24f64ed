#pragma once
// Cutting a footprint's runs into FootprintBlocks (tiles of B x B cells, swept_footprint.hpp), and its
// extent and cell count (internal).

#include <cstddef>
#include <vector>

#include "g2t/runtime/swept_footprint.hpp"

namespace g2t::runtime::detail {

/// One footprint: runs (sorted by (dy, dx_begin), disjoint) and what is derived from them.
struct FootprintShape {
  std::vector<FootprintRun> runs;
  std::vector<FootprintBlock> blocks;  ///< run_begin relative to runs.front()
  CellBox box;
  std::size_t cells = 0;
};

/// Fills shape.blocks (tile side B cells, tiles in (row, column) order), shape.box and shape.cells
/// from shape.runs. Throws std::invalid_argument if B is outside 1..64, the footprint is empty, or a
/// block row holds more than 65535 runs.
void buildBlocks(FootprintShape& shape, int B);

}  // namespace g2t::runtime::detail
