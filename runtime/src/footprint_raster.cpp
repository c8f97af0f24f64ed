#include "footprint_raster.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rasterize.hpp"

namespace g2t::runtime::detail {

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

}  // namespace

FootprintRasterizer::FootprintRasterizer(const model::VehicleParams& vehicle, double map_resolution_m, double phase_x,
                                         double phase_y, double max_point_step_cells, double extra_growth_m)
    : vehicle_(vehicle),
      grown_(vehicle),
      inv_res_(1.0 / map_resolution_m),
      phase_x_(phase_x),
      phase_y_(phase_y),
      delta_m_(max_point_step_cells * map_resolution_m) {
  const double h = 0.5 * delta_m_ + extra_growth_m;
  grown_.footprint.trailer = grow(vehicle.footprint.trailer, h);
  grown_.footprint.dolly = grow(vehicle.footprint.dolly, h);
  grown_.footprint.truck = grow(vehicle.footprint.truck, h);
  rho_ = {cornerRadius(grown_.footprint.trailer), cornerRadius(grown_.footprint.dolly),
          cornerRadius(grown_.footprint.truck)};
}

void FootprintRasterizer::addPose(const model::VehicleParams& params, const Pose& q) {
  const model::FootprintPolygons fp = model::footprintPolygons(params, q);
  for (const auto* corners : {&fp.trailer, &fp.dolly, &fp.truck}) {
    Polygon poly;
    for (int c = 0; c < 4; ++c) {
      poly.x[c] = phase_x_ + (*corners)[c].x * inv_res_;
      poly.y[c] = phase_y_ + (*corners)[c].y * inv_res_;
    }
    polys_.push_back(poly);
  }
}

void FootprintRasterizer::motion(const schema::Primitive& p, RowSpans& rows, std::vector<FootprintRun>& out) {
  polys_.clear();
  forEachStepPose(p, vehicle_.geometry, rho_, delta_m_, [&](const Pose& q) { addPose(grown_, q); });
  rasterise(rows, out);
}

void FootprintRasterizer::standing(const Pose& q, RowSpans& rows, std::vector<FootprintRun>& out) {
  polys_.clear();
  addPose(vehicle_, q);
  rasterise(rows, out);
}

void FootprintRasterizer::rasterise(RowSpans& rows, std::vector<FootprintRun>& out) {
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Polygon& q : polys_) {
    for (int k = 0; k < 4; ++k) {
      xmin = std::min(xmin, q.x[k]);
      xmax = std::max(xmax, q.x[k]);
      ymin = std::min(ymin, q.y[k]);
      ymax = std::max(ymax, q.y[k]);
    }
  }
  if (!(xmin > -32000.0 && ymin > -32000.0 && xmax < 32000.0 && ymax < 32000.0)) {
    throw std::invalid_argument("swept footprint spans more than 32000 map cells; the map resolution is too fine");
  }
  rows.reset(static_cast<int>(std::floor(ymin)) - 1, static_cast<int>(std::floor(ymax)) + 2);
  for (const Polygon& q : polys_) {
    forEachRowSpan<4>(q.x, q.y, [&](int row, int c0, int c1) { rows.add(row, c0, c1); });
  }
  rows.emit(out);
}

}  // namespace g2t::runtime::detail
