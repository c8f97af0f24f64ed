// Symmetry images and time reversals of solved OCPs. See assemble.hpp.
#include "g2t/factory/assemble.hpp"

#include <cmath>

namespace g2t::factory {

using model::kAlpha;
using model::kBeta2;
using model::kBeta3;
using model::kOmega;
using model::kStateDim;
using model::kTheta3;
using model::kX3;
using model::kY3;

double trailerPathLength(const model::Geometry& g, const std::vector<double>& t, const std::vector<double>& states) {
  const std::size_t n = t.size();
  auto speed = [&](std::size_t j) {
    model::State<double> x;
    for (int i = 0; i < kStateDim; ++i) x(i) = states[j * kStateDim + i];
    return model::trailerSpeed<double>(g, x);
  };
  double len = 0.0;
  for (std::size_t k = 0; k + 2 < n; k += 2) len += (t[k + 2] - t[k]) / 6.0 * (speed(k) + 4.0 * speed(k + 1) + speed(k + 2));
  return len;
}

schema::Primitive forwardPrimitive(const Transition& tr, const ocp::OcpResult& sol, int symmetry,
                                   const schema::LatticeInfo& lat, const model::Geometry& geometry) {
  const model::GridSymmetry s = model::gridSymmetries().at(symmetry);
  const double sign = s.reflects() ? -1.0 : 1.0;
  const int H = lat.headingCount();
  schema::Primitive p;
  p.start_heading = tr.start_heading;
  p.start_alpha = tr.start_alpha;
  p.end_heading = tr.endHeading(H);
  p.end_alpha = tr.end_alpha;
  p.dx = tr.dx;
  p.dy = tr.dy;
  p.direction = schema::Direction::kForward;
  p.level = static_cast<int8_t>(tr.level);
  p.symmetry = static_cast<int8_t>(symmetry);
  p.T = sol.T;
  p.t = sol.t;
  p.u.resize(sol.u.size());
  p.states.resize(sol.states.size());
  const std::size_t n = sol.t.size();
  const double x0 = sol.states[kX3], y0 = sol.states[kY3], th0 = sol.states[kTheta3];
  const double th_start = lat.heading_angles[tr.start_heading];
  for (std::size_t j = 0; j < n; ++j) {
    const double* a = &sol.states[j * kStateDim];
    double* b = &p.states[j * kStateDim];
    const double x = a[kX3] - x0, y = a[kY3] - y0;
    b[kX3] = s.m00 * x + s.m01 * y;
    b[kY3] = s.m10 * x + s.m11 * y;
    b[kTheta3] = th_start + sign * (a[kTheta3] - th0);
    b[kBeta3] = sign * a[kBeta3];
    b[kBeta2] = sign * a[kBeta2];
    b[kAlpha] = sign * a[kAlpha];
    b[kOmega] = sign * a[kOmega];
    p.u[j] = sign * sol.u[j];
  }
  p.length_m = trailerPathLength(geometry, p.t, p.states);
  p.cost = p.length_m;
  return p;
}

schema::Primitive backwardPrimitive(const schema::Primitive& f, const schema::LatticeInfo& lat, double backward_factor) {
  schema::Primitive p = f;
  p.start_heading = f.end_heading;
  p.start_alpha = f.end_alpha;
  p.end_heading = f.start_heading;
  p.end_alpha = f.start_alpha;
  p.dx = -f.dx;
  p.dy = -f.dy;
  p.direction = schema::Direction::kBackward;
  const std::size_t n = f.t.size();
  const double* last = &f.states[(n - 1) * kStateDim];
  const double shift = lat.heading_angles[p.start_heading] - last[kTheta3];  // 2 pi k plus rounding
  for (std::size_t j = 0; j < n; ++j) {
    const double* a = &f.states[(n - 1 - j) * kStateDim];
    double* b = &p.states[j * kStateDim];
    p.t[j] = f.T - f.t[n - 1 - j];
    b[kX3] = a[kX3] - last[kX3];
    b[kY3] = a[kY3] - last[kY3];
    b[kTheta3] = a[kTheta3] + shift;
    b[kBeta3] = a[kBeta3];
    b[kBeta2] = a[kBeta2];
    b[kAlpha] = a[kAlpha];
    b[kOmega] = -a[kOmega];
    p.u[j] = f.u[n - 1 - j];
  }
  p.t.front() = 0.0;
  p.cost = f.length_m * backward_factor;
  return p;
}

}  // namespace g2t::factory
