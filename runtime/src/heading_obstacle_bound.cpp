#include "heading_obstacle_bound.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <queue>

#include "float_bounds.hpp"

namespace g2t::runtime::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Samples of a motion whose disks are checked: the first, the last, and every one at least this far (m of
// trailer axle travel) from the last one taken. Fewer checked points only make the relaxation weaker.
constexpr double kSampleSpacing_m = 1.0;
// Past the start's settling, the search goes on until F exceeds the start's distance by this much, so that
// the states a forward search expands near the optimal plan read settled values (runtime/README.md).
constexpr double kStopFactor = 1.2, kStopExtra_m = 10.0;
// Above this many nodes (16 headings x 1000 x 1000 lattice points; ~80 MB) the bound stays off.
constexpr std::size_t kMaxNodes = 16'000'000;
// Round-off margin on returned values (the search's double sums, float storage rounds down already).
double margin(double v) { return 1e-5 * (1.0 + v); }
}  // namespace

HeadingObstacleBound::HeadingObstacleBound(const PrimitiveSet& set, const model::BodyRect& trailer, double rho,
                                           double scale)
    : headings_(set.headingCount()), res_(set.lattice().resolution_m), scale_(scale) {
  usable_ = rho > 0.0 && trailer.x_min + rho <= trailer.x_max - rho;
  if (!usable_) return;
  // Disk centres on the trailer's centre line, spaced <= 2 rho apart, from x_min + rho to x_max - rho: each
  // closed disk of radius rho <= width / 2 lies inside the rectangle.
  const double lo = trailer.x_min + rho, hi = trailer.x_max - rho;
  const int along = std::max(2, static_cast<int>(std::ceil((hi - lo) / (2 * rho))) + 1);
  std::vector<double> ts(along);
  for (int j = 0; j < along; ++j) ts[j] = lo + (hi - lo) * j / (along - 1);

  const schema::Library& lib = set.library();
  const std::vector<Motion>& motions = set.motions();
  struct Raw {
    int16_t to_heading, from_heading, dx, dy;
    Member m;
  };
  std::vector<Raw> raw;
  raw.reserve(motions.size());
  schema::holdAllSamples(lib);  // every motion's samples are read below
  for (const Motion& m : motions) {
    const schema::Primitive& p = schema::withSamples(lib, static_cast<std::size_t>(m.primitive));
    Member mem{floatDown(m.cost), static_cast<uint32_t>(points_.size() / 2), 0};
    double since = kInf, px = 0.0, py = 0.0;
    for (std::size_t i = 0; i < p.samples(); ++i) {
      const double x = p.state(i, 0), y = p.state(i, 1), th = p.state(i, 2);
      since += std::hypot(x - px, y - py);
      px = x;
      py = y;
      if (since < kSampleSpacing_m && i + 1 != p.samples()) continue;
      since = 0.0;
      for (double t : ts) {
        const double cx = x + t * std::cos(th), cy = y + t * std::sin(th);
        points_.push_back(cx);
        points_.push_back(cy);
        extent_ = std::max({extent_, std::abs(cx), std::abs(cy)});
      }
    }
    mem.point_end = static_cast<uint32_t>(points_.size() / 2);
    raw.push_back({m.end_heading, static_cast<int16_t>(p.start_heading), m.dx, m.dy, mem});
  }
  // Edges: the motions grouped by (end heading, start heading, displacement), members by cost.
  std::sort(raw.begin(), raw.end(), [](const Raw& a, const Raw& b) {
    if (a.to_heading != b.to_heading) return a.to_heading < b.to_heading;
    if (a.from_heading != b.from_heading) return a.from_heading < b.from_heading;
    if (a.dx != b.dx) return a.dx < b.dx;
    if (a.dy != b.dy) return a.dy < b.dy;
    return a.m.cost < b.m.cost;
  });
  edge_offsets_.assign(headings_ + 1, 0);
  for (std::size_t i = 0; i < raw.size();) {
    std::size_t j = i;
    Edge e{raw[i].dx, raw[i].dy, raw[i].from_heading, raw[i].m.cost, static_cast<uint32_t>(members_.size()), 0};
    for (; j < raw.size() && raw[j].to_heading == raw[i].to_heading && raw[j].from_heading == raw[i].from_heading &&
           raw[j].dx == raw[i].dx && raw[j].dy == raw[i].dy;
         ++j) {
      members_.push_back(raw[j].m);
    }
    e.member_end = static_cast<uint32_t>(members_.size());
    edges_.push_back(e);
    ++edge_offsets_.at(raw[i].to_heading + 1);
    i = j;
  }
  for (int h = 0; h < headings_; ++h) edge_offsets_[h + 1] += edge_offsets_[h];
  buildDirectional(set);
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

void HeadingObstacleBound::prepareOffsets(const OccupancyGrid& eroded) {
  const double ratio = res_ / eroded.resolution();
  const int k = static_cast<int>(std::lround(ratio));
  fast_ = k >= 1 && std::abs(ratio - k) <= 1e-9 * ratio;
  if (!fast_) return;
  const uint64_t key = eroded.contentHash();
  if (have_offsets_ && key == offsets_key_) return;
  k_ = k;
  const double mres = eroded.resolution();
  pad_ = static_cast<int>(std::ceil(extent_ / mres)) + 2;
  pw_ = eroded.width() + 2 * pad_;
  const int ph = eroded.height() + 2 * pad_;
  padded_.assign(static_cast<std::size_t>(pw_) * ph, 1);
  for (int iy = 0; iy < eroded.height(); ++iy) {
    const uint8_t* row = eroded.cells().data() + static_cast<std::size_t>(iy) * eroded.width();
    uint8_t* out = padded_.data() + static_cast<std::size_t>(iy + pad_) * pw_ + pad_;
    for (int ix = 0; ix < eroded.width(); ++ix) out[ix] = row[ix] != 0 ? 1 : 0;
  }
  // A point at world p + lattice point (x, y) lies in map cell floor((x r - ox + p) / mres) = x k + floor((p -
  // ox) / mres), exactly because x r / mres = x k is an integer (up to the round-off of r / mres, below).
  phase_x_ = pad_;
  phase_y_ = pad_;
  offsets_.resize(points_.size() / 2);
  for (std::size_t i = 0; i < offsets_.size(); ++i) {
    const int64_t cx = static_cast<int64_t>(std::floor((points_[2 * i] - eroded.originX()) / mres));
    const int64_t cy = static_cast<int64_t>(std::floor((points_[2 * i + 1] - eroded.originY()) / mres));
    offsets_[i] = static_cast<int32_t>(cy * pw_ + cx);
  }
  offsets_key_ = key;
  have_offsets_ = true;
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
  if (fast_) {
    const int64_t base = (static_cast<int64_t>(sy) * k_ + phase_y_) * pw_ + static_cast<int64_t>(sx) * k_ + phase_x_;
    for (uint32_t i = m.point_begin; i < m.point_end; ++i) {
      if (padded_[static_cast<std::size_t>(base + offsets_[i])]) return false;
    }
    return true;
  }
  const double wx = sx * res_, wy = sy * res_;
  for (uint32_t i = m.point_begin; i < m.point_end; ++i) {
    if (map_->occupiedAt(wx + points_[2 * i], wy + points_[2 * i + 1])) return false;
  }
  return true;
}

bool HeadingObstacleBound::compute(const OccupancyGrid& eroded, const LatticeState& start, const LatticeState& goal,
                                   std::size_t max_nodes, std::chrono::steady_clock::time_point deadline) {
  valid_ = false;
  settled_ = 0;
  if (!usable_) return false;
  map_ = &eroded;
  x0_ = static_cast<int32_t>(std::ceil(eroded.originX() / res_));
  y0_ = static_cast<int32_t>(std::ceil(eroded.originY() / res_));
  nx_ = static_cast<int32_t>(std::floor((eroded.originX() + eroded.width() * eroded.resolution()) / res_)) - x0_ + 1;
  ny_ = static_cast<int32_t>(std::floor((eroded.originY() + eroded.height() * eroded.resolution()) / res_)) - y0_ + 1;
  if (nx_ <= 0 || ny_ <= 0) return false;
  const std::size_t n = static_cast<std::size_t>(nx_) * ny_ * headings_;
  if (n > kMaxNodes) return false;
  auto inside = [&](int32_t x, int32_t y) { return x >= x0_ && y >= y0_ && x < x0_ + nx_ && y < y0_ + ny_; };
  if (!inside(goal.x, goal.y)) return false;
  start_ = start;
  prepareOffsets(eroded);
  // g_ holds the distance, its sign bit marks settled nodes (-0.0 for the goal), so that a relaxation reads
  // one value: ng < g_[u] is false for a settled u. The arrays are random-access bound (~40 ns per edge).
  g_.assign(n, std::numeric_limits<float>::infinity());
  const double hscale = scale_ * res_;
  // The guide: max(straight line, directional potential), both consistent lower bounds on the relaxed
  // distance from the start.
  auto hs = [&](int32_t x, int32_t y, int h) {
    return std::max(hscale * std::hypot(double(x - start.x), double(y - start.y)), fromStart(x, y, h));
  };

  struct Item {
    double f, g;
    uint32_t node;
    bool operator>(const Item& o) const { return f > o.f; }
  };
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const std::size_t gi = index(goal.x, goal.y, goal.heading);
  g_[gi] = 0.0f;
  open.push({hs(goal.x, goal.y, goal.heading), 0.0, static_cast<uint32_t>(gi)});
  const bool start_inside = inside(start.x, start.y);
  const std::size_t si = start_inside ? index(start.x, start.y, start.heading) : n;
  double stop_at = kInf;
  auto settled = [&](std::size_t i) { return std::signbit(g_[i]); };
  while (!open.empty()) {
    const Item top = open.top();
    if (settled(top.node)) {
      open.pop();
      continue;
    }
    if (top.f >= stop_at || settled_ >= max_nodes) break;
    if ((settled_ & 255u) == 0 && std::chrono::steady_clock::now() > deadline) break;
    open.pop();
    g_[top.node] = -g_[top.node];
    ++settled_;
    if (top.node == si) stop_at = top.f * kStopFactor + kStopExtra_m;
    const int h = static_cast<int>(top.node % headings_);
    const std::size_t cell = top.node / headings_;
    const int32_t x = x0_ + static_cast<int32_t>(cell % nx_), y = y0_ + static_cast<int32_t>(cell / nx_);
    for (uint32_t k = edge_offsets_[h]; k < edge_offsets_[h + 1]; ++k) {
      const Edge& e = edges_[k];
      const int32_t ux = x - e.dx, uy = y - e.dy;
      if (!inside(ux, uy)) continue;  // the axle would stand off the map: never collision-free
      const std::size_t u = index(ux, uy, e.from_heading);
      if (!(top.g + e.cost < g_[u])) continue;  // also skips settled nodes (negative)
      for (uint32_t j = e.member_begin; j < e.member_end; ++j) {  // the cheapest free member, if it improves
        const double ng = top.g + members_[j].cost;
        if (!(ng < g_[u])) break;
        if (!memberFree(members_[j], ux, uy)) continue;
        g_[u] = floatDown(ng);
        open.push({ng + hs(ux, uy, e.from_heading), ng, static_cast<uint32_t>(u)});
        break;
      }
    }
  }
  while (!open.empty() && settled(open.top().node)) open.pop();
  frontier_ = open.empty() ? kInf : open.top().f;
  valid_ = true;
  return true;
}

double HeadingObstacleBound::lowerBound(const LatticeState& s) const {
  if (!valid_ || s.x < x0_ || s.y < y0_ || s.x >= x0_ + nx_ || s.y >= y0_ + ny_) return 0.0;
  const std::size_t i = index(s.x, s.y, s.heading);
  if (std::signbit(g_[i])) {
    const double g = -static_cast<double>(g_[i]);
    return std::max(0.0, g - margin(g));
  }
  if (frontier_ == kInf) return kInf;
  const double h = std::max(scale_ * res_ * std::hypot(double(s.x - start_.x), double(s.y - start_.y)),
                            fromStart(s.x, s.y, s.heading));
  return std::max(0.0, frontier_ - h - margin(frontier_));
}

}  // namespace g2t::runtime::detail
