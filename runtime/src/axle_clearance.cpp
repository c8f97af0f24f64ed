#include "axle_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace g2t::runtime::detail {

AxleClearanceMap::AxleClearanceMap(const model::BodyRect& t) {
  if (t.x_min <= 0.0 && t.x_max >= 0.0 && t.width > 0.0) rho_ = std::min({t.width / 2, -t.x_min, t.x_max});
}

const OccupancyGrid& AxleClearanceMap::prepare(const CollisionChecker& checker) {
  const OccupancyGrid& grid = checker.grid();
  if (rho_ <= 0.0) return grid;
  if (have_ && source_hash_ == grid.contentHash()) return eroded_;
  const double res = grid.resolution();
  // Free iff D + (1/sqrt 2 - 1/2) res >= rho, D = sqrt(clearance2) res; in cells: sqrt(c2) >= need.
  const double need = rho_ / res - (std::sqrt(0.5) - 0.5) - 1e-9;
  const int w = grid.width(), h = grid.height();
  std::vector<uint8_t> cells(static_cast<std::size_t>(w) * h, 0);
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      const double c2 = static_cast<double>(checker.clearance2(ix, iy));
      const std::size_t i = static_cast<std::size_t>(iy) * w + ix;
      cells[i] = (grid.cells()[i] != 0 || (need > 0.0 && c2 < need * need)) ? 1 : 0;
    }
  }
  eroded_ = OccupancyGrid(w, h, res, grid.originX(), grid.originY(), std::move(cells));
  source_hash_ = grid.contentHash();
  have_ = true;
  return eroded_;
}

}  // namespace g2t::runtime::detail
