#include "g2t/runtime/swept_footprint.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "g2t/model/body_poses.hpp"
#include "rasterize.hpp"

namespace g2t::runtime {

namespace {

using model::BodyRect;
using Pose = model::Pose<double>;

BodyRect grow(const BodyRect& r, double h) { return {r.x_min - h, r.x_max + h, r.width + 2 * h}; }

double cornerRadius(const BodyRect& r) {
  return std::hypot(std::max(std::abs(r.x_min), std::abs(r.x_max)), 0.5 * r.width);
}

Pose sampleAt(const schema::Primitive& p, std::size_t i) {
  Pose q;
  for (int j = 0; j < model::kPoseDim; ++j) q(j) = p.state(i, j);
  return q;
}

/// Calls f(pose) at sample 0 and at steps along the linear interpolation of the stored samples such
/// that no point of any (grown) body rectangle moves more than delta_m between calls (header bound).
template <typename F>
void forEachStepPose(const schema::Primitive& p, const model::Geometry& g, const std::array<double, 3>& rho,
                     double delta_m, F&& f) {
  Pose a = sampleAt(p, 0);
  f(a);
  for (std::size_t i = 1; i < p.samples(); ++i) {
    Pose b = sampleAt(p, i);
    Pose d = b - a;
    d(model::kTheta3) = std::remainder(d(model::kTheta3), 2 * M_PI);  // robust to wrapped headings
    const double dp3 = std::hypot(d(model::kX3), d(model::kY3));
    const double dth3 = std::abs(d(model::kTheta3));
    const double dth2 = std::abs(d(model::kTheta3) + d(model::kBeta3));
    const double dth1 = std::abs(d(model::kTheta3) + d(model::kBeta3) + d(model::kBeta2));
    const double trailer = dp3 + rho[0] * dth3;
    const double dolly = dp3 + g.L3 * dth3 + rho[1] * dth2;
    const double truck = dp3 + g.L3 * dth3 + g.L2 * dth2 + (g.M1 + rho[2]) * dth1;
    const double worst = std::max({trailer, dolly, truck});
    const int steps = std::max(1, static_cast<int>(std::ceil(worst / delta_m)));
    for (int s = 1; s <= steps; ++s) f(Pose(a + (static_cast<double>(s) / steps) * d));
    a = a + d;  // continue from the unwrapped end so headings stay continuous
  }
}

struct Polygon {
  double x[4], y[4];
};

/// Rasterises polygons (cell units) into a deduplicated, (dy, dx)-sorted offset list.
void rasterizeAll(const std::vector<Polygon>& polys, int B, std::vector<CellOffset>& out, std::vector<FootprintBlock>& blocks,
                  CellBox& box) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Polygon& q : polys) {
    for (int k = 0; k < 4; ++k) {
      xmin = std::min(xmin, q.x[k]);
      xmax = std::max(xmax, q.x[k]);
      ymin = std::min(ymin, q.y[k]);
      ymax = std::max(ymax, q.y[k]);
    }
  }
  const int x0 = static_cast<int>(std::floor(xmin)) - 1, y0 = static_cast<int>(std::floor(ymin)) - 1;
  const int w = static_cast<int>(std::floor(xmax)) + 2 - x0, h = static_cast<int>(std::floor(ymax)) + 2 - y0;
  if (x0 < -32000 || y0 < -32000 || x0 + w > 32000 || y0 + h > 32000) {
    throw std::invalid_argument("swept footprint spans more than 32000 map cells; the map resolution is too fine");
  }
  std::vector<uint8_t> bitmap(static_cast<std::size_t>(w) * h, 0);
  for (const Polygon& q : polys) {
    detail::forEachTouchedCell<4>(q.x, q.y, [&](int cx, int cy) {
      bitmap[static_cast<std::size_t>(cy - y0) * w + (cx - x0)] = 1;
    });
  }
  box = {32767, -32768, 32767, -32768};
  // Emit block by block (blocks in (by, bx) order), each block's cells in (dy, dx) order.
  auto fdiv = [B](int a) { return a >= 0 ? a / B : -((-a + B - 1) / B); };
  const int bx0 = fdiv(x0), bx1 = fdiv(x0 + w - 1), by0 = fdiv(y0), by1 = fdiv(y0 + h - 1);
  for (int by = by0; by <= by1; ++by) {
    for (int bx = bx0; bx <= bx1; ++bx) {
      const std::size_t first = out.size();
      int cmin_x = 1 << 30, cmax_x = -(1 << 30), cmin_y = 1 << 30, cmax_y = -(1 << 30);
      const int ry0 = std::max(by * B, y0), ry1 = std::min(by * B + B, y0 + h);
      const int rx0 = std::max(bx * B, x0), rx1 = std::min(bx * B + B, x0 + w);
      for (int dy = ry0; dy < ry1; ++dy) {
        const uint8_t* row = bitmap.data() + static_cast<std::size_t>(dy - y0) * w - x0;
        for (int dx = rx0; dx < rx1; ++dx) {
          if (!row[dx]) continue;
          out.push_back({static_cast<int16_t>(dx), static_cast<int16_t>(dy)});
          cmin_x = std::min(cmin_x, dx);
          cmax_x = std::max(cmax_x, dx);
          cmin_y = std::min(cmin_y, dy);
          cmax_y = std::max(cmax_y, dy);
        }
      }
      if (out.size() == first) continue;
      box.min_dx = std::min(box.min_dx, cmin_x);
      box.max_dx = std::max(box.max_dx, cmax_x);
      box.min_dy = std::min(box.min_dy, cmin_y);
      box.max_dy = std::max(box.max_dy, cmax_y);
      FootprintBlock b;
      b.cx = static_cast<int16_t>((cmin_x + cmax_x) >> 1);
      b.cy = static_cast<int16_t>((cmin_y + cmax_y) >> 1);
      b.begin = static_cast<uint32_t>(first);
      for (std::size_t i = first; i < out.size(); ++i) {
        const int32_t ex = out[i].dx - b.cx, ey = out[i].dy - b.cy;
        b.r2 = std::max(b.r2, ex * ex + ey * ey);
      }
      blocks.push_back(b);
    }
  }
}

double cellPhase(double origin_m, double resolution_m) {
  const double c = -origin_m / resolution_m;
  double f = c - std::floor(c);
  if (f > 1.0 - 1e-9 || f < 1e-9) f = 0.0;
  return f;
}

}  // namespace

SweptFootprints::SweptFootprints(const PrimitiveSet& set, double map_resolution_m, double map_origin_x_m,
                                 double map_origin_y_m, const SweptFootprintOptions& options)
    : set_(&set), map_resolution_(map_resolution_m) {
  if (!(std::isfinite(map_resolution_m) && map_resolution_m > 0.0)) {
    throw std::invalid_argument("swept footprint: map resolution " + std::to_string(map_resolution_m) +
                                " m must be positive");
  }
  if (!std::isfinite(map_origin_x_m) || !std::isfinite(map_origin_y_m)) {
    throw std::invalid_argument("swept footprint: map origin is not finite");
  }
  if (!(std::isfinite(options.max_point_step_cells) && options.max_point_step_cells > 0.0 &&
        options.max_point_step_cells <= 1.0)) {
    throw std::invalid_argument("swept footprint: max_point_step_cells = " +
                                std::to_string(options.max_point_step_cells) + " must be in (0, 1]");
  }
  if (options.block_cells < 1 || options.block_cells > 64) {
    throw std::invalid_argument("swept footprint: block_cells = " + std::to_string(options.block_cells) +
                                " must be in [1, 64]");
  }
  const double ratio = set.lattice().resolution_m / map_resolution_m;
  const double k = std::round(ratio);
  if (k < 1.0 || std::abs(ratio - k) > 1e-6 * ratio) {
    std::ostringstream os;
    os << "swept footprint: map resolution " << map_resolution_m << " m does not divide the lattice resolution "
       << set.lattice().resolution_m << " m (ratio " << ratio
       << "); primitives are only position invariant on the map when the ratio is a positive integer";
    throw std::invalid_argument(os.str());
  }
  k_ = static_cast<int>(k);
  phase_x_ = cellPhase(map_origin_x_m, map_resolution_m);
  phase_y_ = cellPhase(map_origin_y_m, map_resolution_m);
  build(options);
}

SweptFootprints::SweptFootprints(const PrimitiveSet& set, const OccupancyGrid& grid,
                                 const SweptFootprintOptions& options)
    : SweptFootprints(set, grid.resolution(), grid.originX(), grid.originY(), options) {}

void SweptFootprints::build(const SweptFootprintOptions& options) {
  const schema::Library& lib = set_->library();
  const model::VehicleParams& v = lib.vehicle;
  const double delta_m = options.max_point_step_cells * map_resolution_;
  const double h = 0.5 * delta_m;
  model::VehicleParams grown = v;
  grown.footprint.trailer = grow(v.footprint.trailer, h);
  grown.footprint.dolly = grow(v.footprint.dolly, h);
  grown.footprint.truck = grow(v.footprint.truck, h);
  const std::array<double, 3> rho = {cornerRadius(grown.footprint.trailer), cornerRadius(grown.footprint.dolly),
                                     cornerRadius(grown.footprint.truck)};
  const double inv = 1.0 / map_resolution_;
  std::vector<Polygon> polys;
  auto addPose = [&](std::vector<Polygon>& out, const model::VehicleParams& params, const Pose& q) {
    const model::FootprintPolygons fp = model::footprintPolygons(params, q);
    for (const auto* corners : {&fp.trailer, &fp.dolly, &fp.truck}) {
      Polygon poly;
      for (int c = 0; c < 4; ++c) {
        poly.x[c] = phase_x_ + (*corners)[c].x * inv;
        poly.y[c] = phase_y_ + (*corners)[c].y * inv;
      }
      out.push_back(poly);
    }
  };

  const auto& motions = set_->motions();
  motion_begin_.assign(motions.size() + 1, 0);
  motion_box_.resize(motions.size());
  motion_blocks_.assign(motions.size() + 1, 0);
  block_cells_ = options.block_cells;
  // Motions are independent: workers rasterise batches into their own buffers, merged in motion order
  // afterwards, so the table is identical for any thread count.
  struct Result {
    std::vector<CellOffset> cells;
    std::vector<FootprintBlock> blocks;  // begin relative to cells
    CellBox box;
  };
  std::vector<Result> results(motions.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    std::vector<Polygon> local;
    for (;;) {
      const std::size_t first = next.fetch_add(8);
      if (first >= motions.size()) return;
      for (std::size_t m = first; m < std::min(first + 8, motions.size()); ++m) {
        local.clear();
        const schema::Primitive& p = lib.primitives[motions[m].primitive];
        forEachStepPose(p, v.geometry, rho, delta_m, [&](const Pose& q) { addPose(local, grown, q); });
        rasterizeAll(local, block_cells_, results[m].cells, results[m].blocks, results[m].box);
      }
    }
  };
  int threads = options.threads > 0 ? options.threads : static_cast<int>(std::thread::hardware_concurrency());
  threads = std::max(1, std::min(threads, 64));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  std::size_t total = 0;
  for (const Result& r : results) total += r.cells.size();
  cells_.reserve(total + total / 64);
  for (std::size_t m = 0; m < motions.size(); ++m) {
    Result& r = results[m];
    motion_blocks_[m] = static_cast<uint32_t>(blocks_.size());
    const uint32_t base = static_cast<uint32_t>(cells_.size());
    for (FootprintBlock b : r.blocks) {
      b.begin += base;
      blocks_.push_back(b);
    }
    cells_.insert(cells_.end(), r.cells.begin(), r.cells.end());
    motion_box_[m] = r.box;
    motion_begin_[m + 1] = static_cast<uint32_t>(cells_.size());
    std::vector<CellOffset>().swap(r.cells);  // free as we go
    std::vector<FootprintBlock>().swap(r.blocks);
  }
  const int starts = set_->headingCount() * set_->alphaCount();
  state_begin_.assign(static_cast<std::size_t>(starts) + 1, static_cast<uint32_t>(cells_.size()));
  state_box_.resize(starts);
  state_blocks_.assign(static_cast<std::size_t>(starts) + 1, 0);
  motion_blocks_[motions.size()] = static_cast<uint32_t>(blocks_.size());
  for (int hd = 0; hd < set_->headingCount(); ++hd) {
    for (int a = 0; a < set_->alphaCount(); ++a) {
      polys.clear();
      Pose q;
      q << 0.0, 0.0, lib.lattice.heading_angles[hd], lib.lattice.beta3e[a], lib.lattice.beta2e[a];
      addPose(polys, v, q);  // standing still: the exact rectangles, rasterised conservatively
      const int s = set_->startIndex(hd, a);
      state_begin_[s] = static_cast<uint32_t>(cells_.size());
      state_blocks_[s] = static_cast<uint32_t>(blocks_.size());
      rasterizeAll(polys, block_cells_, cells_, blocks_, state_box_[s]);
      state_begin_[s + 1] = static_cast<uint32_t>(cells_.size());
      state_blocks_[s + 1] = static_cast<uint32_t>(blocks_.size());
    }
  }
  FootprintBlock sentinel;
  sentinel.begin = static_cast<uint32_t>(cells_.size());
  blocks_.push_back(sentinel);
}

bool SweptFootprints::compatibleWith(const OccupancyGrid& grid) const {
  return std::abs(grid.resolution() - map_resolution_) <= 1e-9 * map_resolution_ &&
         std::abs(cellPhase(grid.originX(), grid.resolution()) - phase_x_) < 1e-6 &&
         std::abs(cellPhase(grid.originY(), grid.resolution()) - phase_y_) < 1e-6;
}

int32_t SweptFootprints::cellX(int32_t lattice_x, const OccupancyGrid& grid) const {
  return lattice_x * k_ + static_cast<int32_t>(std::llround(-grid.originX() / map_resolution_ - phase_x_));
}
int32_t SweptFootprints::cellY(int32_t lattice_y, const OccupancyGrid& grid) const {
  return lattice_y * k_ + static_cast<int32_t>(std::llround(-grid.originY() / map_resolution_ - phase_y_));
}

const CellOffset* SweptFootprints::stateBegin(int heading, int alpha) const {
  return cells_.data() + state_begin_.at(set_->startIndex(heading, alpha));
}
const CellOffset* SweptFootprints::stateEnd(int heading, int alpha) const {
  return cells_.data() + state_begin_.at(set_->startIndex(heading, alpha) + 1);
}
const FootprintBlock* SweptFootprints::stateBlocksBegin(int heading, int alpha) const {
  return blocks_.data() + state_blocks_.at(set_->startIndex(heading, alpha));
}
const FootprintBlock* SweptFootprints::stateBlocksEnd(int heading, int alpha) const {
  return blocks_.data() + state_blocks_.at(set_->startIndex(heading, alpha) + 1);
}
const CellBox& SweptFootprints::stateBox(int heading, int alpha) const {
  return state_box_.at(set_->startIndex(heading, alpha));
}

}  // namespace g2t::runtime
