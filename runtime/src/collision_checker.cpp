#include "g2t/runtime/collision_checker.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "footprint_scan.hpp"

namespace g2t::runtime {

namespace {
// 1-D squared distance transform (Felzenszwalb & Huttenlocher 2012): d[q] = min_p (q - p)^2 + f[p].
// "Infinite" inputs are a large finite value (2^40), so the textbook lower-envelope code applies as is;
// results >= 2^40 mean "no occupied cell in this line" and are clamped by the caller.
void edt1d(const int64_t* f, int n, int64_t* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -1e300;
  z[1] = 1e300;
  for (int q = 1; q < n; ++q) {
    auto inter = [&](int p) {
      return (static_cast<double>(f[q] + int64_t{q} * q) - static_cast<double>(f[p] + int64_t{p} * p)) /
             (2.0 * (q - p));
    };
    double s = inter(v[k]);
    while (s <= z[k]) {
      --k;
      s = inter(v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = 1e300;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const int64_t dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}
}  // namespace

CollisionChecker::CollisionChecker(const SweptFootprints& footprints, const OccupancyGrid& grid)
    : fp_(&footprints),
      grid_(&grid),
      cells_(grid.cells().data()),
      runs_(footprints.runs()),
      width_(grid.width()),
      height_(grid.height()),
      block_cells_(footprints.blockCells()) {
  if (!footprints.compatibleWith(grid)) {
    throw std::invalid_argument("collision checker: the swept footprints were built for map resolution " +
                                std::to_string(footprints.mapResolution()) + " m and another origin phase; grid has " +
                                std::to_string(grid.resolution()) + " m, origin (" + std::to_string(grid.originX()) +
                                ", " + std::to_string(grid.originY()) + ")");
  }
  k_ = footprints.cellsPerLatticeStep();
  const FootprintBlock* blocks = footprints.blocks();
  block_centre_.resize(footprints.totalBlocks());
  for (std::size_t i = 0; i < block_centre_.size(); ++i) {
    block_centre_[i] = static_cast<int32_t>(blocks[i].cy) * width_ + blocks[i].cx;
  }
  base_x_ = footprints.cellX(0, grid);
  base_y_ = footprints.cellY(0, grid);
  // Exact squared EDT over the grid framed by one ring of occupied cells (off-map counts as occupied).
  const int W = width_ + 2, H = height_ + 2;
  constexpr int64_t kBig = int64_t{1} << 40;
  std::vector<int64_t> g(static_cast<std::size_t>(W) * H), f(std::max(W, H)), d(std::max(W, H));
  std::vector<int> v(std::max(W, H) + 1);
  std::vector<double> z(std::max(W, H) + 2);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      const bool occ = x == 0 || y == 0 || x == W - 1 || y == H - 1 ||
                       cells_[static_cast<std::size_t>(y - 1) * width_ + (x - 1)] != 0;
      f[x] = occ ? 0 : kBig;
    }
    edt1d(f.data(), W, d.data(), v.data(), z.data());
    for (int x = 0; x < W; ++x) g[static_cast<std::size_t>(y) * W + x] = d[x];
  }
  clear2_.assign(static_cast<std::size_t>(width_) * height_, 0);
  for (int x = 1; x < W - 1; ++x) {
    for (int y = 0; y < H; ++y) f[y] = g[static_cast<std::size_t>(y) * W + x];
    edt1d(f.data(), H, d.data(), v.data(), z.data());
    for (int y = 1; y < H - 1; ++y) {
      clear2_[static_cast<std::size_t>(y - 1) * width_ + (x - 1)] =
          static_cast<int32_t>(std::min<int64_t>(d[y], std::numeric_limits<int32_t>::max()));
    }
  }
}

int32_t CollisionChecker::clearance2(int ix, int iy) const {
  if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) {
    throw std::out_of_range("collision checker: cell (" + std::to_string(ix) + ", " + std::to_string(iy) +
                            ") is outside the " + std::to_string(width_) + " x " + std::to_string(height_) + " grid");
  }
  return clear2_[static_cast<std::size_t>(iy) * width_ + ix];
}

bool CollisionChecker::free(int32_t cx, int32_t cy, const FootprintBlock* bb, const FootprintBlock* be,
                            const FootprintRun* rb, const FootprintRun* re, const CellBox& box) const {
  if (cx + box.min_dx >= 0 && cx + box.max_dx < width_ && cy + box.min_dy >= 0 && cy + box.max_dy < height_) {
    const std::ptrdiff_t at = static_cast<std::ptrdiff_t>(cy) * width_ + cx;
    const uint8_t* base = cells_ + at;
    const int32_t* clear = clear2_.data() + at;
    const int32_t* centre = block_centre_.data() + (bb - fp_->blocks());
    for (const FootprintBlock* b = bb; b != be; ++b, ++centre) {
      // Every occupied cell is farther from the centre than all of the block's cells.
      if (clear[*centre] > b->r2) continue;
      const int lo = b->dx_begin, hi = lo + block_cells_;
      const FootprintRun* r = runs_ + b->run_begin;
      for (const FootprintRun* e = r + b->run_count; r != e; ++r) {
        const int x0 = std::max<int>(r->dx_begin, lo), x1 = std::min<int>(r->dx_end, hi);
        if (x0 < x1 && detail::anyOccupied(base + static_cast<std::ptrdiff_t>(r->dy) * width_ + x0, x1 - x0)) {
          return false;
        }
      }
    }
    return true;
  }
  // Near the border: every run, with off-map cells counting as occupied.
  for (const FootprintRun* r = rb; r != re; ++r) {
    const int32_t y = cy + r->dy, x0 = cx + r->dx_begin, x1 = cx + r->dx_end;
    if (y < 0 || y >= height_ || x0 < 0 || x1 > width_) return false;
    if (detail::anyOccupied(cells_ + static_cast<std::ptrdiff_t>(y) * width_ + x0, x1 - x0)) return false;
  }
  return true;
}

bool CollisionChecker::stateFree(const LatticeState& s) const {
  return free(s.x * k_ + base_x_, s.y * k_ + base_y_, fp_->stateBlocksBegin(s.heading, s.alpha),
              fp_->stateBlocksEnd(s.heading, s.alpha), fp_->stateRunsBegin(s.heading, s.alpha),
              fp_->stateRunsEnd(s.heading, s.alpha), fp_->stateBox(s.heading, s.alpha));
}

bool CollisionChecker::motionFree(const LatticeState& s, uint32_t m) const {
  return free(s.x * k_ + base_x_, s.y * k_ + base_y_, fp_->motionBlocksBegin(m), fp_->motionBlocksEnd(m),
              fp_->motionRunsBegin(m), fp_->motionRunsEnd(m), fp_->motionBox(m));
}

}  // namespace g2t::runtime
