#include "g2t/runtime/collision_checker.hpp"

#include <stdexcept>
#include <string>

namespace g2t::runtime {

CollisionChecker::CollisionChecker(const SweptFootprints& footprints, const OccupancyGrid& grid)
    : fp_(&footprints), grid_(&grid), cells_(grid.cells().data()), width_(grid.width()), height_(grid.height()) {
  if (!footprints.compatibleWith(grid)) {
    throw std::invalid_argument("collision checker: the swept footprints were built for map resolution " +
                                std::to_string(footprints.mapResolution()) + " m and another origin phase; grid has " +
                                std::to_string(grid.resolution()) + " m, origin (" + std::to_string(grid.originX()) +
                                ", " + std::to_string(grid.originY()) + ")");
  }
  k_ = footprints.cellsPerLatticeStep();
  base_x_ = footprints.cellX(0, grid);
  base_y_ = footprints.cellY(0, grid);
  const CellOffset* first = footprints.motionBegin(0);
  const std::size_t n = footprints.totalCells();
  linear_.resize(n);
  for (std::size_t i = 0; i < n; ++i) linear_[i] = static_cast<int32_t>(first[i].dy) * width_ + first[i].dx;
}

bool CollisionChecker::free(int32_t cx, int32_t cy, const CellOffset* b, const CellOffset* e, const int32_t* lin,
                            const CellBox& box) const {
  if (cx + box.min_dx >= 0 && cx + box.max_dx < width_ && cy + box.min_dy >= 0 && cy + box.max_dy < height_) {
    const uint8_t* base = cells_ + static_cast<std::ptrdiff_t>(cy) * width_ + cx;
    const int32_t* lend = lin + (e - b);
    for (const int32_t* o = lin; o != lend; ++o) {
      if (base[*o]) return false;
    }
    return true;
  }
  for (const CellOffset* o = b; o != e; ++o) {
    if (grid_->occupied(cx + o->dx, cy + o->dy)) return false;
  }
  return true;
}

bool CollisionChecker::stateFree(const LatticeState& s) const {
  const CellOffset* b = fp_->stateBegin(s.heading, s.alpha);
  const CellOffset* e = fp_->stateEnd(s.heading, s.alpha);
  return free(s.x * k_ + base_x_, s.y * k_ + base_y_, b, e, linear_.data() + (b - fp_->motionBegin(0)),
              fp_->stateBox(s.heading, s.alpha));
}

bool CollisionChecker::motionFree(const LatticeState& s, uint32_t m) const {
  const CellOffset* b = fp_->motionBegin(m);
  const CellOffset* e = fp_->motionEnd(m);
  return free(s.x * k_ + base_x_, s.y * k_ + base_y_, b, e, linear_.data() + (b - fp_->motionBegin(0)),
              fp_->motionBox(m));
}

}  // namespace g2t::runtime
