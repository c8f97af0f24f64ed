#include "g2t/runtime/path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace g2t::runtime {
namespace {

/// Steering angle at time t on stored interval [t_i, t_{i+1}] by the library's steering profile
/// (schema/README.md): u quadratic through the samples of the Hermite-Simpson interval holding i (linear
/// for an even sample count), alpha = alpha_i + omega_i (t - t_i) + the double integral of u. The integrand
/// (t - s) u(s) is a cubic, so Simpson's rule gives it exactly.
double steeringAt(const schema::Primitive& p, std::size_t i, double t) {
  const std::size_t n = p.samples();
  auto u = [&](double x) {
    if (n % 2 == 1 && n >= 3) {
      const std::size_t k = std::min(i - i % 2, n - 3);
      const double t0 = p.t[k], t1 = p.t[k + 1], t2 = p.t[k + 2];
      return p.u[k] * (x - t1) * (x - t2) / ((t0 - t1) * (t0 - t2)) +
             p.u[k + 1] * (x - t0) * (x - t2) / ((t1 - t0) * (t1 - t2)) +
             p.u[k + 2] * (x - t0) * (x - t1) / ((t2 - t0) * (t2 - t1));
    }
    const double dt = p.t[i + 1] - p.t[i];
    return dt > 0.0 ? p.u[i] + (x - p.t[i]) / dt * (p.u[i + 1] - p.u[i]) : p.u[i];
  };
  const double h = t - p.t[i];
  return p.state(i, 5) + p.state(i, 6) * h + h / 6.0 * (h * u(p.t[i]) + 2.0 * h * u(p.t[i] + 0.5 * h));
}

}  // namespace

std::vector<PathSample> samplePath(const schema::Library& lib, const std::vector<PlannedMotion>& motions,
                                   double max_spacing_m) {
  if (!(std::isfinite(max_spacing_m) && max_spacing_m > 0.0)) {
    throw std::invalid_argument("samplePath: max_spacing_m = " + std::to_string(max_spacing_m) + " must be positive");
  }
  std::vector<PathSample> out;
  const double r = lib.lattice.resolution_m;
  double theta_shift = 0.0;  // multiple of 2 pi keeping theta3 continuous across primitives
  for (std::size_t k = 0; k < motions.size(); ++k) {
    const PlannedMotion& pm = motions[k];
    if (pm.primitive < 0 || static_cast<std::size_t>(pm.primitive) >= lib.primitives.size()) {
      throw std::invalid_argument("samplePath: primitive index " + std::to_string(pm.primitive) + " out of range");
    }
    const schema::Primitive& p = schema::withSamples(lib, static_cast<std::size_t>(pm.primitive));
    const double ox = pm.from.x * r, oy = pm.from.y * r;
    const int8_t dir = static_cast<int8_t>(p.direction);
    auto at = [&](std::size_t i) {
      PathSample q;
      q.x3 = ox + p.state(i, 0);
      q.y3 = oy + p.state(i, 1);
      q.theta3 = p.state(i, 2);
      q.beta3 = p.state(i, 3);
      q.beta2 = p.state(i, 4);
      q.alpha = p.state(i, 5);
      q.direction = dir;
      return q;
    };
    PathSample prev = at(0);
    if (out.empty()) {
      out.push_back(prev);
    } else {
      theta_shift = out.back().theta3 - prev.theta3;
      theta_shift = theta_shift - std::remainder(theta_shift, 2 * M_PI);  // nearest multiple of 2 pi
    }
    prev.theta3 += theta_shift;
    for (std::size_t i = 1; i < p.samples(); ++i) {
      PathSample next = at(i);
      next.theta3 = prev.theta3 + std::remainder(next.theta3 + theta_shift - prev.theta3, 2 * M_PI);
      const double d = std::hypot(next.x3 - prev.x3, next.y3 - prev.y3);
      const int steps = std::max(1, static_cast<int>(std::ceil(d / max_spacing_m)));
      for (int s = 1; s <= steps; ++s) {
        const double f = static_cast<double>(s) / steps;
        PathSample q;
        q.x3 = prev.x3 + f * (next.x3 - prev.x3);
        q.y3 = prev.y3 + f * (next.y3 - prev.y3);
        q.theta3 = prev.theta3 + f * (next.theta3 - prev.theta3);
        q.beta3 = prev.beta3 + f * (next.beta3 - prev.beta3);
        q.beta2 = prev.beta2 + f * (next.beta2 - prev.beta2);
        // alpha follows the steering profile (a straight line between samples misses it by up to 0.03 rad
        // where the steering moves fastest); the last sub-sample is the stored sample itself.
        q.alpha = s == steps || p.u.size() != p.samples() ? prev.alpha + f * (next.alpha - prev.alpha)
                                                          : steeringAt(p, i - 1, p.t[i - 1] + f * (p.t[i] - p.t[i - 1]));
        q.direction = dir;
        q.s_m = out.back().s_m + std::hypot(q.x3 - out.back().x3, q.y3 - out.back().y3);
        out.push_back(q);
      }
      prev = next;
    }
  }
  return out;
}

}  // namespace g2t::runtime
