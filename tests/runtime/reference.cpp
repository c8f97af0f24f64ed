#include "reference.hpp"

#include <algorithm>
#include <cmath>
#include <queue>

#include "g2t/model/body_poses.hpp"

namespace g2t::runtime::synth {

std::map<Key, double> dijkstraAll(const PrimitiveSet& set, const LatticeState& start, const EdgeOk& edge_ok,
                                  int bound, double max_cost, int start_direction) {
  using DKey = std::tuple<int, int, int, int, int>;  // + last direction (0 none, 1 fwd, -1 bwd)
  const double sw = set.library().cost.direction_switch_cost;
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
    for (uint32_t m = set.motionsBegin(h, a); m < set.motionsEnd(h, a); ++m) {
      const Motion& mo = set.motions()[m];
      const int nx = x + mo.dx, ny = y + mo.dy;
      if (std::abs(nx) > bound || std::abs(ny) > bound) continue;
      const double nd = d + mo.cost + ((dir != 0 && dir != mo.direction) ? sw : 0.0);
      if (nd > max_cost) continue;
      const DKey nk{nx, ny, mo.end_heading, mo.end_alpha, mo.direction};
      auto it = dist.find(nk);
      if (it != dist.end() && it->second <= nd) continue;
      if (!edge_ok(s, m)) continue;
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

}  // namespace g2t::runtime::synth
