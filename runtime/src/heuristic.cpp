#include "g2t/runtime/heuristic.hpp"

#include "g2t/runtime/informed_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <queue>
#include <utility>
#include <stdexcept>
#include <string>

namespace g2t::runtime {

EuclideanHeuristic::EuclideanHeuristic(double resolution_m, double backward_factor) {
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    throw std::invalid_argument("Euclidean heuristic: resolution " + std::to_string(resolution_m) +
                                " m must be positive");
  }
  if (!(std::isfinite(backward_factor) && backward_factor > 0.0)) {
    throw std::invalid_argument("Euclidean heuristic: backward_factor " + std::to_string(backward_factor) +
                                " must be positive");
  }
  scale_ = resolution_m * std::min(1.0, backward_factor);
}

EuclideanHeuristic::EuclideanHeuristic(const schema::Library& lib)
    : EuclideanHeuristic(lib.lattice.resolution_m, lib.cost.backward_factor) {}

double EuclideanHeuristic::estimate(const LatticeState& from, const LatticeState& goal) const {
  const double dx = static_cast<double>(goal.x) - from.x, dy = static_cast<double>(goal.y) - from.y;
  return scale_ * std::sqrt(dx * dx + dy * dy);
}

}  // namespace g2t::runtime

// ---- InformedHeuristic (informed_heuristic.hpp) ----


namespace g2t::runtime {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// 1 / max(octile / Euclidean) = 1 / sqrt(4 - 2 sqrt 2), shrunk a little against float rounding of D.
const double kOctileInv = (1.0 / std::sqrt(4.0 - 2.0 * std::sqrt(2.0))) * (1.0 - 1e-6);
}  // namespace

double maxHeadingRate(const schema::Library& lib) {
  double kappa = 0.0;
  for (const schema::Primitive& p : lib.primitives) {
    if (p.reduced_away || p.samples() < 2) continue;
    double turn = 0.0;
    for (std::size_t i = 1; i < p.samples(); ++i) {
      turn += std::remainder(p.state(i, 2) - p.state(i - 1, 2), 2 * M_PI);  // theta3 is state column 2
    }
    // Snap to the lattice: the change between the lattice headings plus the winding the samples show,
    // so that the bound holds for the lattice heading differences exactly (samples match to ~1e-3 rad).
    const double dlat = lib.lattice.heading_angles.at(p.end_heading) - lib.lattice.heading_angles.at(p.start_heading);
    turn = std::abs(dlat + 2 * M_PI * std::round((turn - dlat) / (2 * M_PI)));
    if (turn <= 1e-12) continue;
    if (!(p.length_m > 1e-9)) return kInf;
    kappa = std::max(kappa, turn / p.length_m);
  }
  return kappa;
}

uint64_t gridHash(const OccupancyGrid& grid) {
  uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](uint64_t v) {
    h ^= v;
    h *= 0x100000001b3ULL;
    h ^= h >> 29;
  };
  mix(static_cast<uint64_t>(grid.width()));
  mix(static_cast<uint64_t>(grid.height()));
  for (double d : {grid.resolution(), grid.originX(), grid.originY()}) {
    uint64_t b;
    std::memcpy(&b, &d, 8);
    mix(b);
  }
  const std::vector<uint8_t>& c = grid.cells();
  std::size_t i = 0;
  for (; i + 8 <= c.size(); i += 8) {
    uint64_t w;
    std::memcpy(&w, c.data() + i, 8);
    mix(w);
  }
  for (; i < c.size(); ++i) mix(c[i]);
  return h;
}

bool ObstacleDistanceField::compute(const OccupancyGrid& grid, double goal_x_m, double goal_y_m) {
  dist_.clear();
  const int w = grid.width(), h = grid.height();
  res_ = grid.resolution();
  ox_ = grid.originX();
  oy_ = grid.originY();
  const double gx = (goal_x_m - ox_) / res_, gy = (goal_y_m - oy_) / res_;
  if (!(gx >= 0.0 && gy >= 0.0 && gx <= w && gy <= h)) return false;
  vw_ = w + 1;
  vh_ = h + 1;
  const int vx = static_cast<int>(std::lround(gx)), vy = static_cast<int>(std::lround(gy));
  goal_snap_cells_ = std::hypot(gx - vx, gy - vy);
  dist_.assign(static_cast<std::size_t>(vw_) * vh_, std::numeric_limits<float>::infinity());
  const uint8_t* cells = grid.cells().data();
  auto freeCell = [&](int cx, int cy) {
    return cx >= 0 && cy >= 0 && cx < w && cy < h && cells[static_cast<std::size_t>(cy) * w + cx] == 0;
  };
  // Edge passability as bit masks per vertex, computed once: bit k for neighbour k below.
  // Neighbours: 0 (+1,0) 1 (-1,0) 2 (0,+1) 3 (0,-1) 4 (+1,+1) 5 (-1,+1) 6 (+1,-1) 7 (-1,-1).
  static constexpr int kDx[8] = {1, -1, 0, 0, 1, -1, 1, -1};
  static constexpr int kDy[8] = {0, 0, 1, -1, 1, 1, -1, -1};
  const double kCost[8] = {1, 1, 1, 1, M_SQRT2, M_SQRT2, M_SQRT2, M_SQRT2};
  auto passable = [&](int x, int y, int k) -> bool {
    switch (k) {
      case 0: return freeCell(x, y) || freeCell(x, y - 1);          // edge (x,y)-(x+1,y)
      case 1: return freeCell(x - 1, y) || freeCell(x - 1, y - 1);  // edge (x-1,y)-(x,y)
      case 2: return freeCell(x, y) || freeCell(x - 1, y);          // edge (x,y)-(x,y+1)
      case 3: return freeCell(x, y - 1) || freeCell(x - 1, y - 1);  // edge (x,y-1)-(x,y)
      case 4: return freeCell(x, y);                                 // crosses cell (x, y)
      case 5: return freeCell(x - 1, y);
      case 6: return freeCell(x, y - 1);
      default: return freeCell(x - 1, y - 1);
    }
  };
  // Passability of the 8 edges of every vertex, once (bit k: edge to neighbour k is allowed).
  std::vector<uint8_t> pass(dist_.size(), 0);
  for (int y = 0; y < vh_; ++y) {
    for (int x = 0; x < vw_; ++x) {
      uint8_t m = 0;
      for (int k = 0; k < 8; ++k) {
        const int nx = x + kDx[k], ny = y + kDy[k];
        if (nx >= 0 && ny >= 0 && nx < vw_ && ny < vh_ && passable(x, y, k)) m = static_cast<uint8_t>(m | (1u << k));
      }
      pass[static_cast<std::size_t>(y) * vw_ + x] = m;
    }
  }
  std::vector<double> d(dist_.size(), kInf);
  const int32_t g = vy * vw_ + vx;
  d[g] = 0.0;
  // Geodesic chamfer sweeps (Bellman-Ford in raster order): a forward sweep pulls from the W, SW, S, SE
  // neighbours, a backward sweep from E, NE, N, NW; repeated until nothing changes, the fixed point is the
  // exact shortest-path distance (the same values as a Dijkstra). Open maps converge in a few sweeps; a
  // maze that needs many falls back to the Dijkstra below.
  // Edge u -> v is allowed iff the edge v -> u is (passability is symmetric), so pulling into v from
  // neighbour k uses v's own bit k.
  constexpr int kForward[4] = {1, 7, 3, 6};   // (-1,0) (-1,-1) (0,-1) (+1,-1)
  constexpr int kBackward[4] = {0, 4, 2, 5};  // (+1,0) (+1,+1) (0,+1) (-1,+1)
  const int32_t off[8] = {1, -1, vw_, -vw_, vw_ + 1, vw_ - 1, -vw_ + 1, -vw_ - 1};
  bool converged = false;
  for (int iter = 0; iter < 24 && !converged; ++iter) {
    bool changed = false;
    for (int32_t v = 0; v < static_cast<int32_t>(d.size()); ++v) {
      const uint8_t m = pass[v];
      double best = d[v];
      for (int k : kForward) {
        if (m & (1u << k)) best = std::min(best, d[v + off[k]] + kCost[k]);
      }
      if (best < d[v]) {
        d[v] = best;
        changed = true;
      }
    }
    for (int32_t v = static_cast<int32_t>(d.size()) - 1; v >= 0; --v) {
      const uint8_t m = pass[v];
      double best = d[v];
      for (int k : kBackward) {
        if (m & (1u << k)) best = std::min(best, d[v + off[k]] + kCost[k]);
      }
      if (best < d[v]) {
        d[v] = best;
        changed = true;
      }
    }
    converged = !changed;
  }
  if (!converged) {
    using Item = std::pair<double, int32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
    for (int32_t v = 0; v < static_cast<int32_t>(d.size()); ++v) {
      if (std::isfinite(d[v])) open.push({d[v], v});  // sweeps give upper bounds; Dijkstra finishes
    }
    while (!open.empty()) {
      const auto [dv, v] = open.top();
      open.pop();
      if (dv != d[v]) continue;
      for (int k = 0; k < 8; ++k) {
        if (!(pass[v] & (1u << k))) continue;
        const int32_t n = v + off[k];
        const double nd = dv + kCost[k];
        if (nd < d[n]) {
          d[n] = nd;
          open.push({nd, n});
        }
      }
    }
  }
  for (std::size_t i = 0; i < d.size(); ++i) {
    // Round down to float so that the stored value never exceeds the exact one.
    float f = static_cast<float>(d[i]);
    if (std::isfinite(d[i]) && static_cast<double>(f) > d[i]) f = std::nextafter(f, 0.0f);
    dist_[i] = f;
  }
  return true;
}

double ObstacleDistanceField::lowerBound(double x_m, double y_m) const {
  if (dist_.empty()) return 0.0;
  const double px = (x_m - ox_) / res_, py = (y_m - oy_) / res_;
  if (!(px >= 0.0 && py >= 0.0 && px <= vw_ - 1 && py <= vh_ - 1)) return 0.0;
  // Nearest corner of the cell containing p (rounding to the nearest vertex picks one of its corners).
  const int vx = static_cast<int>(std::lround(px)), vy = static_cast<int>(std::lround(py));
  const double dv = dist_[static_cast<std::size_t>(vy) * vw_ + vx];
  if (!std::isfinite(dv)) return kInf;
  const double cells = dv * kOctileInv - std::hypot(px - vx, py - vy) - goal_snap_cells_;
  return cells > 0.0 ? cells * res_ : 0.0;
}

InformedHeuristic::InformedHeuristic(const schema::Library& lib, const Heuristic& base,
                                     const InformedHeuristicOptions& options)
    : base_(&base), options_(options), scale_(std::min(1.0, lib.cost.backward_factor)),
      resolution_(lib.lattice.resolution_m), heading_angles_(lib.lattice.heading_angles) {
  kappa_ = maxHeadingRate(lib);
  heading_factor_ = (std::isfinite(kappa_) && kappa_ > 0.0) ? scale_ / kappa_ * (1.0 - 1e-9) : 0.0;
  headings_ = static_cast<int>(heading_angles_.size());
  if (options_.heading_bound && heading_factor_ > 0.0) {
    heading_bound_.resize(static_cast<std::size_t>(headings_) * headings_);
    for (int a = 0; a < headings_; ++a) {
      for (int b = 0; b < headings_; ++b) {
        const double dth = std::remainder(heading_angles_[b] - heading_angles_[a], 2 * M_PI);
        heading_bound_[static_cast<std::size_t>(a) * headings_ + b] = heading_factor_ * std::abs(dth);
      }
    }
  }
  const model::BodyRect& t = lib.vehicle.footprint.trailer;
  axle_inside_trailer_ = t.x_min <= 0.0 && t.x_max >= 0.0 && t.width > 0.0;
}

InformedHeuristic::InformedHeuristic(const PrimitiveSet& set, const Heuristic& base,
                                     const InformedHeuristicOptions& options)
    : InformedHeuristic(set.library(), base, options) {
  if (options.directions > 0) {
    std::vector<uint32_t> offsets;
    for (int h = 0; h < set.headingCount(); ++h) {
      for (int a = 0; a < set.alphaCount(); ++a) offsets.push_back(set.motionsBegin(h, a));
    }
    offsets.push_back(static_cast<uint32_t>(set.size()));
    directional_ = std::make_unique<DirectionalBound>(set.library(), set.motions(), offsets, options.directions);
  }
}

DirectionalBound::DirectionalBound(const schema::Library& lib, const std::vector<Motion>& motions,
                                   const std::vector<uint32_t>& start_offsets, int directions)
    : k_(directions) {
  if (directions < 1 || directions > 1024) {
    throw std::invalid_argument("directional bound: directions = " + std::to_string(directions) +
                                " must be in [1, 1024]");
  }
  alphas_ = lib.lattice.alphaCount();
  starts_ = static_cast<int>(start_offsets.size()) - 1;
  const double scale = std::min(1.0, lib.cost.backward_factor);
  scale_res_ = scale * lib.lattice.resolution_m;
  const double sw = lib.cost.direction_switch_cost;
  ux_.resize(k_);
  uy_.resize(k_);
  d_.assign(static_cast<std::size_t>(k_) * starts_ * starts_, kInf);
  // Nodes: (start index, last direction 1 forward / 2 backward) = 2 * starts_, plus the source (none).
  const int nodes = 2 * starts_;
  std::vector<double> dist(nodes);
  std::vector<double> w(motions.size());
  std::vector<int> end_start(motions.size());
  std::vector<int> motion_from(motions.size());
  for (int s = 0; s < starts_; ++s) {
    for (uint32_t m = start_offsets[s]; m < start_offsets[s + 1]; ++m) motion_from[m] = s;
  }
  for (std::size_t m = 0; m < motions.size(); ++m) end_start[m] = motions[m].end_heading * alphas_ + motions[m].end_alpha;
  using Item = std::pair<double, int>;
  for (int k = 0; k < k_; ++k) {
    const double ang = 2 * M_PI * k / k_;
    ux_[k] = std::cos(ang);
    uy_[k] = std::sin(ang);
    for (std::size_t m = 0; m < motions.size(); ++m) {
      // >= 0 up to round-off (cost >= scale length >= scale |d|); clamped, see estimate() for the margin.
      w[m] = std::max(0.0, motions[m].cost - scale_res_ * (motions[m].dx * ux_[k] + motions[m].dy * uy_[k]));
    }
    for (int src = 0; src < starts_; ++src) {
      // Layout [start][goal][direction]: an estimate reads K contiguous values.
      auto at = [&](int goal) -> double& { return d_[(static_cast<std::size_t>(src) * starts_ + goal) * k_ + k]; };
      at(src) = 0.0;
      std::fill(dist.begin(), dist.end(), kInf);
      std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
      auto relaxFrom = [&](int s, int dir, double base) {
        for (uint32_t m = start_offsets[s]; m < start_offsets[s + 1]; ++m) {
          const int nd = motions[m].direction > 0 ? 1 : 2;
          const double c = base + w[m] + ((dir != 0 && dir != nd) ? sw : 0.0);
          const int n = 2 * end_start[m] + (nd - 1);
          if (c < dist[n]) {
            dist[n] = c;
            open.push({c, n});
          }
        }
      };
      relaxFrom(src, 0, 0.0);
      while (!open.empty()) {
        const auto [c, n] = open.top();
        open.pop();
        if (c != dist[n]) continue;
        at(n / 2) = std::min(at(n / 2), c);
        relaxFrom(n / 2, n % 2 + 1, c);
      }
    }
  }
}

double DirectionalBound::estimate(const LatticeState& from, const LatticeState& goal) const {
  const int s = from.heading * alphas_ + from.alpha, g = goal.heading * alphas_ + goal.alpha;
  const double dx = static_cast<double>(goal.x) - from.x, dy = static_cast<double>(goal.y) - from.y;
  const double* d = d_.data() + (static_cast<std::size_t>(s) * starts_ + g) * k_;
  double best = 0.0;
  for (int k = 0; k < k_; ++k, ++d) best = std::max(best, scale_res_ * (dx * ux_[k] + dy * uy_[k]) + *d);
  if (!std::isfinite(best)) return best;
  // Margin for the clamped round-off in w and the float sums: far below any cost difference.
  return best - 1e-7 * (1.0 + best);
}

bool InformedHeuristic::prepare(const OccupancyGrid& grid, const LatticeState& goal) {
  if (!options_.obstacle_distance || !axle_inside_trailer_) {
    field_for_goal_ = false;
    return false;
  }
  const uint64_t hash = gridHash(grid);
  if (field_for_goal_ && hash == field_grid_hash_ && goal.x == field_gx_ && goal.y == field_gy_) return false;
  field_for_goal_ = field_.compute(grid, goal.x * resolution_, goal.y * resolution_);
  lattice_bound_.clear();
  if (field_for_goal_) {
    // Lattice points whose world position lies on the grid.
    lx0_ = static_cast<int32_t>(std::ceil(grid.originX() / resolution_));
    ly0_ = static_cast<int32_t>(std::ceil(grid.originY() / resolution_));
    lw_ = static_cast<int32_t>(std::floor((grid.originX() + grid.width() * grid.resolution()) / resolution_)) - lx0_ + 1;
    lh_ = static_cast<int32_t>(std::floor((grid.originY() + grid.height() * grid.resolution()) / resolution_)) - ly0_ + 1;
    lw_ = std::max(lw_, 0);
    lh_ = std::max(lh_, 0);
    lattice_bound_.resize(static_cast<std::size_t>(lw_) * lh_);
    for (int32_t y = 0; y < lh_; ++y) {
      for (int32_t x = 0; x < lw_; ++x) {
        const double b = scale_ * field_.lowerBound((lx0_ + x) * resolution_, (ly0_ + y) * resolution_);
        float f = static_cast<float>(b);
        if (std::isfinite(b) && static_cast<double>(f) > b) f = std::nextafter(f, 0.0f);  // never round up
        lattice_bound_[static_cast<std::size_t>(y) * lw_ + x] = f;
      }
    }
  }
  field_grid_hash_ = hash;
  field_gx_ = goal.x;
  field_gy_ = goal.y;
  return true;
}

double InformedHeuristic::estimate(const LatticeState& from, const LatticeState& goal) const {
  double e = base_->estimate(from, goal);
  if (!heading_bound_.empty()) e = std::max(e, heading_bound_[static_cast<std::size_t>(from.heading) * headings_ + goal.heading]);
  if (directional_) e = std::max(e, directional_->estimate(from, goal));
  if (field_for_goal_ && goal.x == field_gx_ && goal.y == field_gy_) {
    const int32_t x = from.x - lx0_, y = from.y - ly0_;
    if (x >= 0 && y >= 0 && x < lw_ && y < lh_) {
      e = std::max(e, static_cast<double>(lattice_bound_[static_cast<std::size_t>(y) * lw_ + x]));
    }
  }
  return e;
}

}  // namespace g2t::runtime