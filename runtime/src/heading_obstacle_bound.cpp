#include "heading_obstacle_bound.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>

#include "float_bounds.hpp"
#include "g2t/model/body_poses.hpp"

namespace g2t::runtime::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Samples of a motion whose disks are checked: the first, the last, and every one at least this far (m of
// trailer axle travel) from the last one taken. Fewer checked points only make the relaxation weaker.
constexpr double kSampleSpacing_m = 1.0;
// Past the start's settling, the search goes on until F exceeds the start's distance by this much, so that
// the states a forward search expands near the optimal plan read settled values (runtime/README.md).
constexpr double kStopFactor = 1.2, kStopExtra_m = 10.0;
// Above this many x-y-heading-alpha nodes (48 classes x 290 x 290 lattice points; 64 MB with both
// directions) the bound stays off.
constexpr std::size_t kMaxNodes = 8'000'000;
// Round-off margin on returned values (the search's double sums, float storage rounds down already).
double margin(double v) { return 1e-5 * (1.0 + v); }
}  // namespace

namespace {
// Disk centres on a body's centre line (body frame, m ahead of its origin), spaced <= 2 rho apart, from
// x_min + rho to x_max - rho: each closed disk of radius rho <= width / 2 about one lies inside the rectangle.
std::vector<double> diskCentres(const model::BodyRect& r, double rho) {
  const double lo = r.x_min + rho, hi = r.x_max - rho;
  const int along = std::max(2, static_cast<int>(std::ceil((hi - lo) / (2 * rho))) + 1);
  std::vector<double> ts(along);
  for (int j = 0; j < along; ++j) ts[j] = lo + (hi - lo) * j / (along - 1);
  return ts;
}
}  // namespace

HeadingObstacleBound::HeadingObstacleBound(const PrimitiveSet& set, const model::BodyRect& trailer, double rho,
                                           double scale, double corner_rho)
    : headings_(set.headingCount()), alphas_(set.alphaCount()), res_(set.lattice().resolution_m), scale_(scale),
      set_(&set) {
  usable_ = rho > 0.0 && trailer.x_min + rho <= trailer.x_max - rho;
  if (!usable_) return;
  // Disk centres on the trailer's centre line (rho <= width / 2, -x_min, x_max: the eroded map's radius).
  trailer_along_ = diskCentres(trailer, rho);
  const schema::Library& lib = set.library();
  // The truck's rectangle too, where a disk of radius rho fits in it (the paper rig's truck is as wide as
  // its trailer); the dolly's 2 m square does not take a 1.3 m disk.
  const model::BodyRect& truck = lib.vehicle.footprint.truck;
  if (truck.width / 2 >= rho && truck.x_min + rho <= truck.x_max - rho) truck_along_ = diskCentres(truck, rho);
  // Corner disks: radius corner_rho, inset by it from two sides at each corner of every body it fits in.
  const model::Footprint& fp = lib.vehicle.footprint;
  auto corner_points = [&](const model::BodyRect& r) {
    std::vector<std::pair<double, double>> c;
    if (!(corner_rho > 0.0) || r.width / 2 < corner_rho || r.x_max - r.x_min < 2 * corner_rho) return c;
    for (double bx : {r.x_min + corner_rho, r.x_max - corner_rho}) {
      for (double by : {r.width / 2 - corner_rho, corner_rho - r.width / 2}) c.push_back({bx, by});
    }
    return c;
  };
  corners_trailer_ = corner_points(fp.trailer);
  corners_dolly_ = corner_points(fp.dolly);
  corners_truck_ = corner_points(fp.truck);
  if (!corners_trailer_.empty() || !corners_dolly_.empty() || !corners_truck_.empty()) corner_rho_ = corner_rho;
  const std::vector<Motion>& motions = set.motions();
  struct Raw {
    int16_t to_class, from_class, dx, dy;  // class = heading * alphas + alpha
    int8_t dir;  // 0 forward, 1 backward
    Member m;
  };
  switch_cost_ = floatDown(std::max(0.0, lib.cost.direction_switch_cost));
  std::vector<Raw> raw;
  raw.reserve(motions.size());
  // The points themselves are made again per map (prepareOffsets), straight into map offsets: here only
  // their index ranges and extent.
  schema::holdAllSamples(lib);  // every motion's samples are read below (and again per map)
  std::vector<double> centres, corners;
  uint32_t points = 0;
  for (uint32_t mi = 0; mi < motions.size(); ++mi) {
    const Motion& m = motions[mi];
    motionPoints(mi, centres, corners);
    for (double v : centres) extent_ = std::max(extent_, std::abs(v));
    for (double v : corners) extent_ = std::max(extent_, std::abs(v));
    Member mem{floatDown(m.cost), points, 0, 0, 0};
    mem.point_end = points + static_cast<uint32_t>(centres.size() / 2);
    mem.corner_begin = mem.point_end;
    mem.corner_end = mem.corner_begin + static_cast<uint32_t>(corners.size() / 2);
    points = mem.corner_end;
    raw.push_back({static_cast<int16_t>(set.endIndexOf(m)), static_cast<int16_t>(set.startIndexOf(mi)),
                   m.dx, m.dy, static_cast<int8_t>(m.direction > 0 ? 0 : 1), mem});
  }
  points_ = points;
  // Edges: the motions grouped by (end class, direction, start class, displacement), members by cost.
  std::sort(raw.begin(), raw.end(), [](const Raw& a, const Raw& b) {
    if (a.to_class != b.to_class) return a.to_class < b.to_class;
    if (a.dir != b.dir) return a.dir < b.dir;
    if (a.from_class != b.from_class) return a.from_class < b.from_class;
    if (a.dx != b.dx) return a.dx < b.dx;
    if (a.dy != b.dy) return a.dy < b.dy;
    return a.m.cost < b.m.cost;
  });
  const int classes = headings_ * alphas_;
  edge_offsets_.assign(2 * classes + 1, 0);
  for (std::size_t i = 0; i < raw.size();) {
    std::size_t j = i;
    Edge e{raw[i].dx, raw[i].dy, raw[i].from_class, raw[i].m.cost, static_cast<uint32_t>(members_.size()), 0};
    for (; j < raw.size() && raw[j].to_class == raw[i].to_class && raw[j].dir == raw[i].dir &&
           raw[j].from_class == raw[i].from_class && raw[j].dx == raw[i].dx && raw[j].dy == raw[i].dy;
         ++j) {
      members_.push_back(raw[j].m);
    }
    e.member_end = static_cast<uint32_t>(members_.size());
    edges_.push_back(e);
    ++edge_offsets_.at(2 * raw[i].to_class + raw[i].dir + 1);
    i = j;
  }
  for (int k = 0; k < 2 * classes; ++k) edge_offsets_[k + 1] += edge_offsets_[k];
  buildDirectional(set);
}

void HeadingObstacleBound::motionPoints(uint32_t mi, std::vector<double>& centres, std::vector<double>& corners) const {
  centres.clear();
  corners.clear();
  const schema::Library& lib = set_->library();
  const model::Geometry& geo = lib.vehicle.geometry;
  const schema::Primitive& p = schema::withSamples(lib, static_cast<std::size_t>(set_->motions()[mi].primitive));
  double since = kInf, px = 0.0, py = 0.0;
  for (std::size_t i = 0; i < p.samples(); ++i) {
    const double x = p.state(i, 0), y = p.state(i, 1), th = p.state(i, 2);
    since += std::hypot(x - px, y - py);
    px = x;
    py = y;
    if (since < kSampleSpacing_m && i + 1 != p.samples()) continue;
    since = 0.0;
    auto add = [&](double ox, double oy, double heading, const std::vector<double>& along) {
      for (double t : along) {
        centres.push_back(ox + t * std::cos(heading));
        centres.push_back(oy + t * std::sin(heading));
      }
    };
    add(x, y, th, trailer_along_);
    const model::BodyPoses<double> b =
        model::bodyPoses<double>(geo, x, y, th, p.state(i, model::kBeta3), p.state(i, model::kBeta2));
    add(b.truck_rear_axle.x, b.truck_rear_axle.y, b.theta1, truck_along_);
    auto body = [&](const std::vector<std::pair<double, double>>& at, const model::Point<double>& o, double heading) {
      const double c = std::cos(heading), sn = std::sin(heading);
      for (const auto& [bx, by] : at) {
        corners.push_back(o.x + c * bx - sn * by);
        corners.push_back(o.y + sn * bx + c * by);
      }
    };
    body(corners_trailer_, b.trailer_axle, b.theta3);
    body(corners_dolly_, b.dolly_axle, b.theta2);
    body(corners_truck_, b.truck_rear_axle, b.theta1);
  }
}

void HeadingObstacleBound::buildDirectional(const PrimitiveSet& set) {
  // For each direction u: w_u(m) = cost - scale (d . u) >= 0 on the graph of headings (alpha and the last
  // direction dropped, as in the relaxed lattice); D[a][b] = cheapest w_u-path from heading a to b (0 for
  // a = b). Along any relaxed path from p to q: cost >= scale (q - p) . u + D[h_p][h_q]. Each term is a
  // shortest-path distance plus a potential, hence consistent; so is their max.
  const std::vector<Motion>& motions = set.motions();
  const schema::Library& lib = set.library();
  const int H = headings_;
  dir_.assign(static_cast<std::size_t>(H) * H * kDirections, 0.0);
  for (int k = 0; k < kDirections; ++k) {
    const double ang = 2 * M_PI * k / kDirections;
    ux_[k] = scale_ * res_ * std::cos(ang);
    uy_[k] = scale_ * res_ * std::sin(ang);
    std::vector<double> w(static_cast<std::size_t>(H) * H, kInf);  // cheapest w_u per heading pair
    for (const Motion& m : motions) {
      const int a = lib.primitives.at(m.primitive).start_heading, b = m.end_heading;
      // The search's own (rounded-down) edge costs, so that the guide is consistent on the graph it searches.
      const double wu = std::max(0.0, static_cast<double>(floatDown(m.cost)) - (m.dx * ux_[k] + m.dy * uy_[k]));
      double& cell = w[static_cast<std::size_t>(a) * H + b];
      cell = std::min(cell, wu);
    }
    for (int src = 0; src < H; ++src) {  // Bellman-Ford-Dijkstra on H nodes (H <= 256): O(H^2) each
      std::vector<double> d(H, kInf);
      std::vector<char> done(H, 0);
      d[src] = 0.0;
      for (int it = 0; it < H; ++it) {
        int best = -1;
        for (int v = 0; v < H; ++v) if (!done[v] && (best < 0 || d[v] < d[best])) best = v;
        if (best < 0 || d[best] == kInf) break;
        done[best] = 1;
        for (int v = 0; v < H; ++v) d[v] = std::min(d[v], d[best] + w[static_cast<std::size_t>(best) * H + v]);
      }
      for (int v = 0; v < H; ++v) {
        dir_[(static_cast<std::size_t>(src) * H + v) * kDirections + k] = d[v];
      }
    }
  }
}

double HeadingObstacleBound::fromStart(int32_t x, int32_t y, int h) const {
  const double dx = static_cast<double>(x) - start_.x, dy = static_cast<double>(y) - start_.y;
  const double* d = dir_.data() + (static_cast<std::size_t>(start_.heading) * headings_ + h) * kDirections;
  double b = 0.0;
  for (int k = 0; k < kDirections; ++k) b = std::max(b, dx * ux_[k] + dy * uy_[k] + d[k]);
  // Round-off in w (clamped at 0) and the sums is covered by the margin on returned values.
  return b;
}

bool HeadingObstacleBound::prepareOffsets(const OccupancyGrid& eroded, const OccupancyGrid* corners) {
  const double ratio = res_ / eroded.resolution();
  const int k = static_cast<int>(std::lround(ratio));
  if (!(k >= 1 && std::abs(ratio - k) <= 1e-9 * ratio)) return false;
  const uint64_t key = eroded.contentHash(), ckey = corners ? corners->contentHash() : 0;
  if (have_offsets_ && key == offsets_key_ && ckey == corners_key_) return true;
  k_ = k;
  const double mres = eroded.resolution();
  pad_ = static_cast<int>(std::ceil(extent_ / mres)) + 2;
  pw_ = eroded.width() + 2 * pad_;
  const int ph = eroded.height() + 2 * pad_;
  auto pad = [&](const OccupancyGrid& m, std::vector<uint8_t>& out) {
    out.assign(static_cast<std::size_t>(pw_) * ph, 1);
    for (int iy = 0; iy < m.height(); ++iy) {
      const uint8_t* row = m.cells().data() + static_cast<std::size_t>(iy) * m.width();
      uint8_t* o = out.data() + static_cast<std::size_t>(iy + pad_) * pw_ + pad_;
      for (int ix = 0; ix < m.width(); ++ix) o[ix] = row[ix] != 0 ? 1 : 0;
    }
  };
  pad(eroded, padded_);
  if (corners) pad(*corners, padded_corners_);
  else padded_corners_.clear();
  // A point at world p + lattice point (x, y) lies in map cell floor((x r - ox + p) / mres) = x k + floor((p -
  // ox) / mres), exactly because x r / mres = x k is an integer (up to the round-off of r / mres, below).
  // The points are made again from the samples (motionPoints, the constructor's order) and kept only as
  // these offsets: 4 B each instead of their 16 B of coordinates.
  phase_x_ = pad_;
  phase_y_ = pad_;
  offsets_.assign(points_, 0);
  std::vector<double> centres, corner_xy;
  const std::vector<Motion>& motions = set_->motions();
  std::size_t i = 0;
  auto put = [&](const std::vector<double>& xy) {
    for (std::size_t q = 0; q < xy.size(); q += 2, ++i) {
      const int64_t cx = static_cast<int64_t>(std::floor((xy[q] - eroded.originX()) / mres));
      const int64_t cy = static_cast<int64_t>(std::floor((xy[q + 1] - eroded.originY()) / mres));
      offsets_[i] = static_cast<int32_t>(cy * pw_ + cx);
    }
  };
  for (uint32_t mi = 0; mi < motions.size(); ++mi) {
    motionPoints(mi, centres, corner_xy);
    put(centres);
    put(corner_xy);
  }
  offsets_key_ = key;
  corners_key_ = ckey;
  have_offsets_ = true;
  return true;
}

std::size_t HeadingObstacleBound::freeNodes(const OccupancyGrid& eroded, double res, int headings) {
  const int32_t x0 = static_cast<int32_t>(std::ceil(eroded.originX() / res));
  const int32_t y0 = static_cast<int32_t>(std::ceil(eroded.originY() / res));
  const int32_t x1 = static_cast<int32_t>(std::floor((eroded.originX() + eroded.width() * eroded.resolution()) / res));
  const int32_t y1 = static_cast<int32_t>(std::floor((eroded.originY() + eroded.height() * eroded.resolution()) / res));
  std::size_t points = 0;
  for (int32_t y = y0; y <= y1; ++y) {
    for (int32_t x = x0; x <= x1; ++x) points += eroded.occupiedAt(x * res, y * res) ? 0 : 1;
  }
  return points * static_cast<std::size_t>(headings);
}

bool HeadingObstacleBound::memberFree(const Member& m, int32_t sx, int32_t sy) const {
  const int64_t base = (static_cast<int64_t>(sy) * k_ + phase_y_) * pw_ + static_cast<int64_t>(sx) * k_ + phase_x_;
  for (uint32_t i = m.point_begin; i < m.point_end; ++i) {
    if (padded_[static_cast<std::size_t>(base + offsets_[i])]) return false;
  }
  if (!padded_corners_.empty()) {
    for (uint32_t i = m.corner_begin; i < m.corner_end; ++i) {
      if (padded_corners_[static_cast<std::size_t>(base + offsets_[i])]) return false;
    }
  }
  return true;
}

bool HeadingObstacleBound::compute(const OccupancyGrid& eroded, const LatticeState& start, const LatticeState& goal,
                                   std::size_t max_nodes, std::chrono::steady_clock::time_point deadline,
                                   const OccupancyGrid* corners) {
  valid_ = false;
  settled_ = 0;
  if (!usable_) return false;
  if (corners && (corner_rho_ <= 0.0 || corners->width() != eroded.width() || corners->height() != eroded.height() ||
                  corners->resolution() != eroded.resolution() || corners->originX() != eroded.originX() ||
                  corners->originY() != eroded.originY())) {
    corners = nullptr;  // no corner disks, or a map of another geometry: check the centre disks only
  }
  if (!freeBox(eroded)) return false;
  const std::size_t n = static_cast<std::size_t>(nx_) * ny_ * classes();
  if (n > kMaxNodes) return false;
  auto inside = [&](int32_t x, int32_t y) { return x >= x0_ && y >= y0_ && x < x0_ + nx_ && y < y0_ + ny_; };
  if (!inside(goal.x, goal.y)) return false;
  start_ = start;
  if (!prepareOffsets(eroded, corners)) return false;
  // g_ holds the distance, its sign bit marks settled nodes (-0.0 for the goal), so that a relaxation reads
  // one value: ng < g_[u] is false for a settled u. The arrays are random-access bound (~40 ns per edge).
  g_.assign(2 * n, std::numeric_limits<float>::infinity());
  const double hscale = scale_ * res_;
  // The guide: max(straight line, directional potential), both consistent lower bounds on the relaxed
  // distance from the start (the switch costs only add to the edges they are consistent on).
  auto hs = [&](int32_t x, int32_t y, int h) {
    return std::max(hscale * std::hypot(double(x - start.x), double(y - start.y)), fromStart(x, y, h));
  };

  struct Item {
    double f, g;
    uint32_t node;
    bool operator>(const Item& o) const { return f > o.f; }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  // The goal is reached with either direction; both nodes are at 0.
  for (int d = 0; d < 2; ++d) {
    const std::size_t gi = index(goal.x, goal.y, goal.heading * alphas_ + goal.alpha, d);
    g_[gi] = 0.0f;
    open.push({hs(goal.x, goal.y, goal.heading), 0.0, static_cast<uint32_t>(gi)});
  }
  const bool start_inside = inside(start.x, start.y);
  const std::size_t si = start_inside ? index(start.x, start.y, start.heading * alphas_ + start.alpha, 0) : 2 * n;
  double stop_at = kInf;
  const double sw = switch_cost_;
  const std::size_t max_settled = max_nodes * static_cast<std::size_t>(alphas_) * 2;
  auto settled = [&](std::size_t i) { return std::signbit(g_[i]); };
  while (!open.empty()) {
    const Item top = open.top();
    if (settled(top.node)) {
      open.pop();
      continue;
    }
    if (top.f >= stop_at || settled_ >= max_settled) break;
    if ((settled_ & 255u) == 0 && std::chrono::steady_clock::now() > deadline) break;
    open.pop();
    g_[top.node] = -g_[top.node];
    ++settled_;
    if ((top.node & ~std::size_t{1}) == si) stop_at = top.f * kStopFactor + kStopExtra_m;  // either direction
    const int d = static_cast<int>(top.node & 1u);
    const std::size_t xyc = top.node >> 1;
    const int c = static_cast<int>(xyc % classes());
    const std::size_t cell = xyc / classes();
    const int32_t x = x0_ + static_cast<int32_t>(cell % nx_), y = y0_ + static_cast<int32_t>(cell / nx_);
    // Predecessors: (x, y, c, d) is reached by a motion of direction d into class c, from a node whose
    // last direction is d (no switch) or the other one (+ sw).
    for (uint32_t k = edge_offsets_[2 * c + d]; k < edge_offsets_[2 * c + d + 1]; ++k) {
      const Edge& e = edges_[k];
      const int32_t ux = x - e.dx, uy = y - e.dy;
      if (!inside(ux, uy)) continue;  // the axle would stand outside the free cells: never collision-free
      const std::size_t same = index(ux, uy, e.from_class, d), other = same ^ 1u;
      if (!(top.g + e.cost < g_[same]) && !(top.g + e.cost + sw < g_[other])) continue;  // settled: negative
      for (uint32_t j = e.member_begin; j < e.member_end; ++j) {  // the cheapest free member, if it improves
        const double ng = top.g + members_[j].cost;
        const bool better_same = ng < g_[same], better_other = ng + sw < g_[other];
        if (!better_same && !better_other) break;
        if (!memberFree(members_[j], ux, uy)) continue;
        const double hu = hs(ux, uy, e.from_class / alphas_);
        if (better_same) {
          g_[same] = floatDown(ng);
          open.push({ng + hu, ng, static_cast<uint32_t>(same)});
        }
        if (better_other) {
          g_[other] = floatDown(ng + sw);
          open.push({ng + sw + hu, ng + sw, static_cast<uint32_t>(other)});
        }
        break;
      }
    }
  }
  while (!open.empty() && settled(open.top().node)) open.pop();
  frontier_ = open.empty() ? kInf : open.top().f;
  valid_ = true;
  return true;
}

bool HeadingObstacleBound::freeBox(const OccupancyGrid& eroded) {
  // The lattice points in free eroded cells span this box; any other point is no collision-free axle
  // position, so a node there is never on a relaxed path and never asked for.
  const int32_t ax = static_cast<int32_t>(std::ceil(eroded.originX() / res_));
  const int32_t ay = static_cast<int32_t>(std::ceil(eroded.originY() / res_));
  const int32_t bx = static_cast<int32_t>(std::floor((eroded.originX() + eroded.width() * eroded.resolution()) / res_));
  const int32_t by = static_cast<int32_t>(std::floor((eroded.originY() + eroded.height() * eroded.resolution()) / res_));
  int32_t lx = bx + 1, ly = by + 1, hx = ax - 1, hy = ay - 1;
  for (int32_t y = ay; y <= by; ++y) {
    for (int32_t x = ax; x <= bx; ++x) {
      if (eroded.occupiedAt(x * res_, y * res_)) continue;
      lx = std::min(lx, x), hx = std::max(hx, x), ly = std::min(ly, y), hy = std::max(hy, y);
    }
  }
  if (hx < lx || hy < ly) return false;
  x0_ = lx;
  y0_ = ly;
  nx_ = hx - lx + 1;
  ny_ = hy - ly + 1;
  return true;
}

double HeadingObstacleBound::nodeValue(std::size_t i, const LatticeState& s) const {
  if (std::signbit(g_[i])) {
    const double g = -static_cast<double>(g_[i]);
    return std::max(0.0, g - margin(g));
  }
  if (frontier_ == kInf) return kInf;
  const double h = std::max(scale_ * res_ * std::hypot(double(s.x - start_.x), double(s.y - start_.y)),
                            fromStart(s.x, s.y, s.heading));
  return std::max(0.0, frontier_ - h - margin(frontier_));
}

double HeadingObstacleBound::lowerBound(const LatticeState& s, int last) const {
  if (!valid_ || s.x < x0_ || s.y < y0_ || s.x >= x0_ + nx_ || s.y >= y0_ + ny_) return 0.0;
  const std::size_t i = index(s.x, s.y, s.heading * alphas_ + s.alpha, 0);
  // No last direction (the start): its first motion pays no switch, so it costs at least the cheaper of
  // the two nodes (each charges at most a switch more than the start itself).
  if (last == 1) return nodeValue(i, s);
  if (last == 2) return nodeValue(i + 1, s);
  return std::min(nodeValue(i, s), nodeValue(i + 1, s));
}

}  // namespace g2t::runtime::detail
