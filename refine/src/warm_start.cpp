#include "warm_start.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace g2t::refine::detail {

namespace {
std::size_t bracket(const std::vector<double>& t, double tau) {
  const auto it = std::upper_bound(t.begin(), t.end(), tau);
  const std::size_t i = static_cast<std::size_t>(it - t.begin());
  return std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, t.size() - 2);
}
}  // namespace

StateArray LatticeSegment::stateAt(double tau) const {
  if (t.size() == 1) return x.front();
  const std::size_t i = bracket(t, tau);
  const double dt = t[i + 1] - t[i];
  const double f = dt > 0.0 ? std::clamp((tau - t[i]) / dt, 0.0, 1.0) : 0.0;
  StateArray r;
  for (int k = 0; k < 7; ++k) r[k] = x[i][k] + f * (x[i + 1][k] - x[i][k]);
  return r;
}

double LatticeSegment::controlAt(double tau) const {
  if (t.size() == 1) return u.front();
  const std::size_t i = bracket(t, tau);
  return u[i];
}

std::vector<LatticeSegment> latticeSegments(const schema::Library& lib, const std::vector<runtime::PlannedMotion>& motions) {
  if (motions.empty()) throw std::invalid_argument("refine: the lattice plan has no motions");
  std::vector<LatticeSegment> segs;
  const double r = lib.lattice.resolution_m;
  double theta_prev = 0.0;
  bool first = true;
  for (const runtime::PlannedMotion& pm : motions) {
    if (pm.primitive < 0 || static_cast<std::size_t>(pm.primitive) >= lib.primitives.size()) {
      throw std::invalid_argument("refine: primitive index " + std::to_string(pm.primitive) + " out of range");
    }
    const schema::Primitive& p = lib.primitives[pm.primitive];
    const int dir = static_cast<int>(p.direction);
    if (segs.empty() || segs.back().direction != dir) {
      segs.push_back({});
      segs.back().direction = dir;
    }
    LatticeSegment& s = segs.back();
    const double t0 = s.t.empty() ? 0.0 : s.t.back();
    const double shift = first ? 0.0 : theta_prev - p.state(0, 2) - std::remainder(theta_prev - p.state(0, 2), 2 * M_PI);
    for (std::size_t i = 0; i < p.samples(); ++i) {
      if (!s.t.empty() && i == 0) continue;  // the previous primitive's last sample is this one's first
      StateArray x;
      for (int k = 0; k < 7; ++k) x[k] = p.state(i, k);
      x[0] += pm.from.x * r;
      x[1] += pm.from.y * r;
      x[2] += shift;
      s.t.push_back(t0 + p.t[i]);
      s.x.push_back(x);
      s.u.push_back(p.u[i]);
    }
    theta_prev = s.x.back()[2];
    first = false;
  }
  return segs;
}

}  // namespace g2t::refine::detail
