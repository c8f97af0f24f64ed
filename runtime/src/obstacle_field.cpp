#include "g2t/runtime/obstacle_field.hpp"

#include "float_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace g2t::runtime {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// max(octile / Euclidean) = sqrt(4 - 2 sqrt 2).
const double kOctileRatio = std::sqrt(4.0 - 2.0 * std::sqrt(2.0));
// Neighbours: 0 (+1,0) 1 (-1,0) 2 (0,+1) 3 (0,-1) 4 (+1,+1) 5 (-1,+1) 6 (+1,-1) 7 (-1,-1).
constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
const double kStep[8] = {1, 1, 1, 1, M_SQRT2, M_SQRT2, M_SQRT2, M_SQRT2};
}  // namespace

namespace {
uint64_t maskKey(const OccupancyGrid& grid, double res) {
  uint64_t rb;
  std::memcpy(&rb, &res, sizeof rb);
  return grid.contentHash() ^ (rb * 0x9e3779b97f4a7c15ULL);
}
}  // namespace

void ObstacleDistanceField::prepareMasks(const OccupancyGrid& grid, double res) {
  const uint64_t key = maskKey(grid, res);
  if (have_masks_ && key == mask_key_) return;
  buildMasks(grid, res, x0_, y0_, nx_, ny_, pass_);
  mask_key_ = key;
  have_masks_ = true;
}

void ObstacleDistanceField::prepareLabels(const OccupancyGrid& grid, double res) {
  const uint64_t key = maskKey(grid, res);
  if (have_labels_ && key == label_key_) return;
  std::vector<uint8_t> pass;
  buildMasks(grid, res, lx0_, ly0_, lnx_, lny_, pass);
  // Connected components of the lattice-point graph (breadth first); 0 = isolated or not yet labelled.
  const std::size_t V = static_cast<std::size_t>(lnx_) * lny_;
  label_.assign(V, 0);
  const std::ptrdiff_t off[8] = {1, -1, lnx_, -lnx_, lnx_ + 1, lnx_ - 1, -lnx_ + 1, -lnx_ - 1};
  std::vector<uint32_t> queue;
  uint32_t next = 0;
  for (std::size_t v0 = 0; v0 < V; ++v0) {
    if (label_[v0] != 0 || !pass[v0]) continue;
    label_[v0] = ++next;
    queue.assign(1, static_cast<uint32_t>(v0));
    for (std::size_t i = 0; i < queue.size(); ++i) {
      const uint32_t v = queue[i];
      for (int k = 0; k < 8; ++k) {
        if (!(pass[v] & (1u << k))) continue;
        const uint32_t n = static_cast<uint32_t>(v + off[k]);
        if (label_[n] == 0) {
          label_[n] = next;
          queue.push_back(n);
        }
      }
    }
  }
  label_key_ = key;
  have_labels_ = true;
}

void ObstacleDistanceField::buildMasks(const OccupancyGrid& grid, double res, int32_t& x0_, int32_t& y0_,
                                       int32_t& nx_, int32_t& ny_, std::vector<uint8_t>& pass_) {
  const double mres = grid.resolution(), ox = grid.originX(), oy = grid.originY();
  const int w = grid.width(), h = grid.height();
  // Lattice points whose coarse cells can overlap the map, plus one ring.
  x0_ = static_cast<int32_t>(std::floor(ox / res)) - 1;
  y0_ = static_cast<int32_t>(std::floor(oy / res)) - 1;
  nx_ = static_cast<int32_t>(std::ceil((ox + w * mres) / res)) + 1 - x0_ + 1;
  ny_ = static_cast<int32_t>(std::ceil((oy + h * mres) / res)) + 1 - y0_ + 1;
  const int cx = nx_ - 1, cy = ny_ - 1;  // coarse cells: (i, j) between vertices i, i + 1 and j, j + 1
  // Map cells overlapping coarse column i / row j (with positive area): [lo, hi).
  auto range = [&](int i, int32_t v0, double o, int n, int& lo, int& hi) {
    const double a = ((v0 + i) * res - o) / mres, b = ((v0 + i + 1) * res - o) / mres;
    lo = std::max(0, static_cast<int>(std::floor(a + 1e-9)));
    hi = std::min(n, static_cast<int>(std::ceil(b - 1e-9)));
  };
  // any_free[j * cx + i]: some map cell overlapping coarse cell (i, j) is free. Row by row: first per
  // map row and coarse column, then OR over the map rows of each coarse row.
  std::vector<int> col_lo(cx), col_hi(cx);
  for (int i = 0; i < cx; ++i) range(i, x0_, ox, w, col_lo[i], col_hi[i]);
  std::vector<uint8_t> row_free(static_cast<std::size_t>(h) * cx, 0);
  const uint8_t* cells = grid.cells().data();
  for (int y = 0; y < h; ++y) {
    const uint8_t* row = cells + static_cast<std::size_t>(y) * w;
    uint8_t* out = row_free.data() + static_cast<std::size_t>(y) * cx;
    for (int i = 0; i < cx; ++i) {
      for (int x = col_lo[i]; x < col_hi[i]; ++x) {
        if (row[x] == 0) {
          out[i] = 1;
          break;
        }
      }
    }
  }
  std::vector<uint8_t> any_free(static_cast<std::size_t>(cx) * cy, 0);
  for (int j = 0; j < cy; ++j) {
    int lo, hi;
    range(j, y0_, oy, h, lo, hi);
    uint8_t* out = any_free.data() + static_cast<std::size_t>(j) * cx;
    for (int y = lo; y < hi; ++y) {
      const uint8_t* in = row_free.data() + static_cast<std::size_t>(y) * cx;
      for (int i = 0; i < cx; ++i) out[i] |= in[i];
    }
  }
  auto passable = [&](int i, int j) {
    return i >= 0 && j >= 0 && i < cx && j < cy && any_free[static_cast<std::size_t>(j) * cx + i] != 0;
  };
  pass_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      // Edge (x, y) -> neighbour k: axis edges border two coarse cells, diagonals cross one.
      const bool c[8] = {passable(x, y) || passable(x, y - 1),      passable(x - 1, y) || passable(x - 1, y - 1),
                         passable(x, y) || passable(x - 1, y),      passable(x, y - 1) || passable(x - 1, y - 1),
                         passable(x, y),                            passable(x - 1, y),
                         passable(x, y - 1),                        passable(x - 1, y - 1)};
      uint8_t m = 0;
      for (int k = 0; k < 8; ++k) {
        const int nx = x + kDx[k], ny = y + kDy[k];
        if (c[k] && nx >= 0 && ny >= 0 && nx < nx_ && ny < ny_) m = static_cast<uint8_t>(m | (1u << k));
      }
      pass_[static_cast<std::size_t>(y) * nx_ + x] = m;
    }
  }
}

namespace {
void checkArguments(double lattice_res, int coarsening) {
  if (!(std::isfinite(lattice_res) && lattice_res > 0.0)) {
    throw std::invalid_argument("obstacle field: lattice resolution " + std::to_string(lattice_res) +
                                " m must be positive");
  }
  if (coarsening < 1 || coarsening > 64) {
    throw std::invalid_argument("obstacle field: coarsening " + std::to_string(coarsening) + " must be in [1, 64]");
  }
}
}  // namespace

void ObstacleDistanceField::prepareMap(const OccupancyGrid& grid, double lattice_res, int coarsening) {
  checkArguments(lattice_res, coarsening);
  prepareMasks(grid, lattice_res * coarsening);
  if (coarsening > 1) prepareLabels(grid, lattice_res);
}

bool ObstacleDistanceField::compute(const OccupancyGrid& grid, double lattice_res, double scale, int32_t gx, int32_t gy,
                                    int coarsening) {
  if (!(scale > 0.0 && scale <= 1.0)) {
    throw std::invalid_argument("obstacle field: scale " + std::to_string(scale) + " must be in (0, 1]");
  }
  prepareMap(grid, lattice_res, coarsening);  // validates the rest; cached while the map is unchanged
  bound_.clear();
  sweeps_ = 0;
  c_ = coarsening;
  const double res = lattice_res * c_;  // vertex spacing, m
  corner_.assign(static_cast<std::size_t>(c_) * c_ * 4, 0.0f);
  for (int fy = 0; fy < c_; ++fy) {
    for (int fx = 0; fx < c_; ++fx) {
      for (int k = 0; k < 4; ++k) {
        const double dm = scale * lattice_res * std::hypot(fx - (k & 1) * c_, fy - (k >> 1) * c_);
        corner_[(static_cast<std::size_t>(fy) * c_ + fx) * 4 + k] = detail::floatUp(dm * (1.0 + 1e-9) + 1e-9);
      }
    }
  }
  goal_label_ = 0;
  if (c_ > 1) {  // connectivity at lattice resolution: what the coarse cells cannot see (thin walls)
    const int32_t ix = gx - lx0_, iy = gy - ly0_;
    if (ix < 0 || iy < 0 || ix >= lnx_ || iy >= lny_) return false;
    goal_label_ = label_[static_cast<std::size_t>(iy) * lnx_ + ix];
  }
  const std::size_t V = static_cast<std::size_t>(nx_) * ny_;
  dist_.assign(V, kInf);
  {
    // Seeds: the corners joined to the goal inside a passable cell (runtime/README.md, "The obstacle-distance field"), at minus
    // their distance to it, in octile steps (the conversion below divides by kOctileRatio).
    const int32_t i = floorDiv(gx), j = floorDiv(gy);
    const int fx = gx - i * c_, fy = gy - j * c_;
    for (int k = 0; k < 4; ++k) {
      if (((k & 1) && !fx) || ((k >> 1) && !fy)) continue;
      const int32_t ix = i + (k & 1) - x0_, iy = j + (k >> 1) - y0_;
      if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
      const double away = std::hypot(fx - (k & 1) * c_, fy - (k >> 1) * c_) / c_;  // vertex spacings
      dist_[static_cast<std::size_t>(iy) * nx_ + ix] = -away * kOctileRatio;
    }
  }
  // Geodesic chamfer sweeps (Bellman-Ford in raster order): forward pulls from W, SW, S, SE, backward from
  // E, NE, N, NW; at the fixed point the values are the exact shortest-path distances. Open
  // maps converge in a few sweeps; a maze that needs many falls back to Dijkstra. Passability is
  // symmetric, so pulling into v from neighbour k uses v's own bit k.
  constexpr int kForward[4] = {1, 7, 3, 6};
  constexpr int kBackward[4] = {0, 4, 2, 5};
  const std::ptrdiff_t off[8] = {1, -1, nx_, -nx_, nx_ + 1, nx_ - 1, -nx_ + 1, -nx_ - 1};
  double* d = dist_.data();
  // Relaxes vertex v from its neighbours in `from`; true if its value dropped.
  auto pull = [&](std::size_t v, const int (&from)[4]) {
    const uint8_t m = pass_[v];
    if (!m) return false;
    double best = d[v];
    for (int k : from) {
      if (m & (1u << k)) best = std::min(best, d[v + off[k]] + kStep[k]);
    }
    if (!(best < d[v])) return false;
    d[v] = best;
    return true;
  };
  bool converged = false;
  constexpr int kMaxSweeps = 16;
  while (!converged && sweeps_ < kMaxSweeps) {
    bool changed = false;
    for (std::size_t v = 0; v < V; ++v) changed |= pull(v, kForward);
    for (std::size_t v = V; v-- > 0;) changed |= pull(v, kBackward);
    ++sweeps_;
    converged = !changed;
  }
  if (!converged) {
    sweeps_ = 0;
    using Item = std::pair<double, uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    for (uint32_t v = 0; v < V; ++v) {
      if (d[v] < kInf) open.push({d[v], v});  // the sweeps left upper bounds; Dijkstra finishes them
    }
    while (!open.empty()) {
      const auto [dv, v] = open.top();
      open.pop();
      if (dv != d[v]) continue;
      for (int k = 0; k < 8; ++k) {
        if (!(pass_[v] & (1u << k))) continue;
        const uint32_t n = static_cast<uint32_t>(v + off[k]);
        if (dv + kStep[k] < d[n]) {
          d[n] = dv + kStep[k];
          open.push({d[n], n});
        }
      }
    }
  }
  // Back to metres of cost, rounded down (1e-9 relative covers the double sums; float never rounds up;
  // values near the goal can be negative with coarsening).
  const double to_m = scale * res / kOctileRatio;
  bound_.resize(V);
  for (std::size_t v = 0; v < V; ++v) {
    double b = d[v] * to_m;
    if (b < kInf) b -= 1e-9 * (1.0 + std::abs(b));
    bound_[v] = detail::floatDown(b);
  }
  return true;
}

}  // namespace g2t::runtime
