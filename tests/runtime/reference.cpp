#include "reference.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <set>
#include <stdexcept>

#include "g2t/model/body_poses.hpp"

namespace g2t::runtime::synth {

std::map<Key, double> dijkstraAll(const PrimitiveSet& set, const LatticeState& start, const EdgeOk& edge_ok,
                                  int bound, double max_cost, int start_direction) {
  const schema::Library& lib = set.library();
  const int A = lib.lattice.alphaCount();
  // Successors read from the file's primitives; motion_of only maps them to edge_ok's motion index.
  std::map<int32_t, uint32_t> motion_of;
  for (uint32_t m = 0; m < set.motions().size(); ++m) motion_of[set.motions()[m].primitive] = m;
  std::vector<std::vector<int32_t>> from(static_cast<std::size_t>(lib.lattice.headingCount() * A));
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const schema::Primitive& p = lib.primitives[i];
    if (!p.reduced_away) from[static_cast<std::size_t>(p.start_heading * A + p.start_alpha)].push_back(static_cast<int32_t>(i));
  }
  using DKey = std::tuple<int, int, int, int, int>;  // + last direction (0 none, 1 fwd, -1 bwd)
  const double sw = lib.cost.direction_switch_cost;
  std::map<DKey, double> dist;
  using Item = std::pair<double, DKey>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> pq;
  const DKey s0{start.x, start.y, start.heading, start.alpha, start_direction};
  dist[s0] = 0.0;
  pq.push({0.0, s0});
  while (!pq.empty()) {
    auto [d, k] = pq.top();
    pq.pop();
    if (d > dist[k]) continue;
    const auto [x, y, h, a, dir] = k;
    const LatticeState s{x, y, static_cast<int16_t>(h), static_cast<int16_t>(a)};
    for (const int32_t pi : from[static_cast<std::size_t>(h * A + a)]) {
      const schema::Primitive& p = lib.primitives[static_cast<std::size_t>(pi)];
      const int pdir = p.direction == schema::Direction::kForward ? 1 : -1;
      const int nx = x + p.dx, ny = y + p.dy;
      if (std::abs(nx) > bound || std::abs(ny) > bound) continue;
      const double nd = d + p.cost + ((dir != 0 && dir != pdir) ? sw : 0.0);
      if (nd > max_cost) continue;
      const DKey nk{nx, ny, p.end_heading, p.end_alpha, pdir};
      auto it = dist.find(nk);
      if (it != dist.end() && it->second <= nd) continue;
      if (!edge_ok(s, motion_of.at(pi))) continue;
      dist[nk] = nd;
      pq.push({nd, nk});
    }
  }
  std::map<Key, double> best;
  for (const auto& [k, d] : dist) {
    const Key kk{std::get<0>(k), std::get<1>(k), std::get<2>(k), std::get<3>(k)};
    auto it = best.find(kk);
    if (it == best.end() || d < it->second) best[kk] = d;
  }
  return best;
}

bool rectOverlapsSquare(const std::array<model::Point<double>, 4>& rect, double x0, double y0, double s) {
  const model::Point<double> sq[4] = {{x0, y0}, {x0 + s, y0}, {x0 + s, y0 + s}, {x0, y0 + s}};
  std::vector<std::pair<double, double>> axes = {{1, 0}, {0, 1}};
  for (int k = 0; k < 2; ++k) {
    const double ex = rect[k + 1].x - rect[k].x, ey = rect[k + 1].y - rect[k].y;
    axes.push_back({-ey, ex});
  }
  for (const auto& [ax, ay] : axes) {
    double rmin = 1e300, rmax = -1e300, smin = 1e300, smax = -1e300;
    for (const auto& p : rect) {
      rmin = std::min(rmin, p.x * ax + p.y * ay);
      rmax = std::max(rmax, p.x * ax + p.y * ay);
    }
    for (const auto& p : sq) {
      smin = std::min(smin, p.x * ax + p.y * ay);
      smax = std::max(smax, p.x * ax + p.y * ay);
    }
    const double tol = 1e-12 * (std::abs(ax) + std::abs(ay));
    if (rmax <= smin + tol || smax <= rmin + tol) return false;  // separated or only touching
  }
  return true;
}

std::vector<std::pair<int, int>> exactCells(const OccupancyGrid& grid, const model::VehicleParams& v,
                                            const model::Pose<double>& p) {
  std::vector<std::pair<int, int>> out;
  const model::FootprintPolygons fp = model::footprintPolygons(v, p);
  const double res = grid.resolution();
  for (const auto* rect : {&fp.trailer, &fp.dolly, &fp.truck}) {
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (const auto& c : *rect) {
      xmin = std::min(xmin, c.x);
      xmax = std::max(xmax, c.x);
      ymin = std::min(ymin, c.y);
      ymax = std::max(ymax, c.y);
    }
    for (int iy = grid.cellY(ymin) - 1; iy <= grid.cellY(ymax) + 1; ++iy) {
      for (int ix = grid.cellX(xmin) - 1; ix <= grid.cellX(xmax) + 1; ++ix) {
        if (rectOverlapsSquare(*rect, grid.originX() + ix * res, grid.originY() + iy * res, res)) {
          out.push_back({ix, iy});
        }
      }
    }
  }
  return out;
}

bool pathCollides(const OccupancyGrid& grid, const model::VehicleParams& v, const std::vector<PathSample>& path,
                  double step_m) {
  const double reach = v.geometry.L3 + v.geometry.L2 + v.geometry.M1 + v.footprint.truck.x_max + 2.0;
  auto poseOf = [](const PathSample& s) {
    model::Pose<double> p;
    p << s.x3, s.y3, s.theta3, s.beta3, s.beta2;
    return p;
  };
  for (std::size_t i = 0; i + 1 < path.size() || (path.size() == 1 && i == 0); ++i) {
    const model::Pose<double> a = poseOf(path[i]);
    const model::Pose<double> b = path.size() == 1 ? a : poseOf(path[i + 1]);
    const double move = std::hypot(b(0) - a(0), b(1) - a(1)) +
                        reach * (std::abs(b(2) - a(2)) + std::abs(b(3) - a(3)) + std::abs(b(4) - a(4)));
    const int n = std::max(1, static_cast<int>(std::ceil(move / step_m)));
    for (int k = 0; k <= n; ++k) {
      const model::Pose<double> p = a + (static_cast<double>(k) / n) * (b - a);
      const model::FootprintPolygons fp = model::footprintPolygons(v, p);
      for (const auto* rect : {&fp.trailer, &fp.dolly, &fp.truck}) {
        for (const auto& c : *rect) {
          if (c.x < grid.originX() || c.y < grid.originY() || c.x > grid.originX() + grid.width() * grid.resolution() ||
              c.y > grid.originY() + grid.height() * grid.resolution()) {
            return true;
          }
        }
      }
      for (const auto& [ix, iy] : exactCells(grid, v, p)) {
        if (grid.occupied(ix, iy)) return true;
      }
    }
  }
  return false;
}

namespace {

// The rectangle grown by g on every side (corners in order around it).
std::array<model::Point<double>, 4> grown(const std::array<model::Point<double>, 4>& r, double g) {
  if (g == 0.0) return r;
  const double ux = r[1].x - r[0].x, uy = r[1].y - r[0].y, vx = r[3].x - r[0].x, vy = r[3].y - r[0].y;
  const double lu = std::hypot(ux, uy), lv = std::hypot(vx, vy);
  const double cx = (r[0].x + r[2].x) / 2, cy = (r[0].y + r[2].y) / 2;
  std::array<model::Point<double>, 4> out = r;
  for (auto& c : out) {
    const double su = ((c.x - cx) * ux + (c.y - cy) * uy) >= 0 ? 1.0 : -1.0;
    const double sv = ((c.x - cx) * vx + (c.y - cy) * vy) >= 0 ? 1.0 : -1.0;
    c.x += g * (su * ux / lu + sv * vx / lv);
    c.y += g * (su * uy / lu + sv * vy / lv);
  }
  return out;
}

}  // namespace

ReferenceFootprints::ReferenceFootprints(const schema::Library& lib, double cell_m, double grow_m, double step_m,
                                         bool closed)
    : cell_m_(cell_m), cells_(lib.primitives.size()) {
  const double k = lib.lattice.resolution_m / cell_m;
  per_lattice_ = static_cast<int>(std::lround(k));
  if (per_lattice_ < 1 || std::abs(k - per_lattice_) > 1e-9) {
    throw std::invalid_argument("ReferenceFootprints: lattice resolution / cell size is not an integer");
  }
  const model::VehicleParams& v = lib.vehicle;
  double corner = 0.0;
  for (const auto* f : {&v.footprint.trailer, &v.footprint.dolly, &v.footprint.truck}) {
    corner = std::max({corner, std::hypot(f->x_max, f->width / 2), std::hypot(f->x_min, f->width / 2)});
  }
  const double reach = v.geometry.L3 + v.geometry.L2 + std::abs(v.geometry.M1) + corner;
  const double e = closed ? 1e-9 : -1e-9;  // the square grown (touching counts) or shrunk (interior only)
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const schema::Primitive& p = lib.primitives[i];
    if (p.reduced_away) continue;
    std::set<std::pair<int, int>> cells;
    auto add = [&](const model::Pose<double>& pose) {
      const model::FootprintPolygons fp = model::footprintPolygons(v, pose);
      for (const auto* rect0 : {&fp.trailer, &fp.dolly, &fp.truck}) {
        const auto rect = grown(*rect0, grow_m);
        double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
        for (const auto& c : rect) {
          xmin = std::min(xmin, c.x), xmax = std::max(xmax, c.x);
          ymin = std::min(ymin, c.y), ymax = std::max(ymax, c.y);
        }
        for (int iy = static_cast<int>(std::floor(ymin / cell_m)) - 1; iy <= static_cast<int>(std::floor(ymax / cell_m)) + 1; ++iy) {
          for (int ix = static_cast<int>(std::floor(xmin / cell_m)) - 1; ix <= static_cast<int>(std::floor(xmax / cell_m)) + 1; ++ix) {
            if (rectOverlapsSquare(rect, ix * cell_m - e, iy * cell_m - e, cell_m + 2 * e)) cells.insert({ix, iy});
          }
        }
      }
    };
    auto poseAt = [&](std::size_t j) {
      model::Pose<double> q;
      q << p.state(j, 0), p.state(j, 1), p.state(j, 2), p.state(j, 3), p.state(j, 4);
      return q;
    };
    add(poseAt(0));
    for (std::size_t j = 0; j + 1 < p.samples(); ++j) {
      const model::Pose<double> a = poseAt(j), b = poseAt(j + 1);
      const double move = std::hypot(b(0) - a(0), b(1) - a(1)) +
                          reach * (std::abs(b(2) - a(2)) + std::abs(b(3) - a(3)) + std::abs(b(4) - a(4)));
      const int n = std::max(1, static_cast<int>(std::ceil(move / step_m)));
      for (int s = 1; s <= n; ++s) add(a + (static_cast<double>(s) / n) * (b - a));
    }
    cells_[i].assign(cells.begin(), cells.end());
  }
}

bool ReferenceFootprints::free(const OccupancyGrid& grid, const LatticeState& s, int32_t primitive) const {
  const double ox = grid.originX() / cell_m_, oy = grid.originY() / cell_m_;
  if (std::abs(grid.resolution() - cell_m_) > 1e-12 || std::abs(ox - std::round(ox)) > 1e-9 ||
      std::abs(oy - std::round(oy)) > 1e-9) {
    throw std::invalid_argument("ReferenceFootprints::free: the grid's cells are not the table's");
  }
  const int bx = s.x * per_lattice_ - static_cast<int>(std::lround(ox));
  const int by = s.y * per_lattice_ - static_cast<int>(std::lround(oy));
  for (const auto& [dx, dy] : cells_.at(static_cast<std::size_t>(primitive))) {
    if (grid.occupied(bx + dx, by + dy)) return false;  // outside the grid counts as occupied
  }
  return true;
}

}  // namespace g2t::runtime::synth
