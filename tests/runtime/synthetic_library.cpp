#include "synthetic_library.hpp"

#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include "g2t/model/equilibrium.hpp"
#include "g2t/model/lattice.hpp"

namespace g2t::runtime::synth {

namespace {

using schema::Primitive;

struct Traj {
  std::vector<double> x, y, th, b3, b2, al;
};

Primitive finish(const Traj& tr, int sh, int sa, int eh, int ea, int dx, int dy) {
  Primitive p;
  p.start_heading = sh;
  p.start_alpha = sa;
  p.end_heading = eh;
  p.end_alpha = ea;
  p.dx = dx;
  p.dy = dy;
  p.direction = schema::Direction::kForward;
  const std::size_t n = tr.x.size();
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) s += std::hypot(tr.x[i] - tr.x[i - 1], tr.y[i] - tr.y[i - 1]);
    p.t.push_back(s);  // stand-in for truck travel: the trailer's
    const double st[7] = {tr.x[i], tr.y[i], tr.th[i], tr.b3[i], tr.b2[i], tr.al[i], 0.0};
    p.states.insert(p.states.end(), st, st + 7);
    p.u.push_back(0.0);
  }
  p.T = s;
  p.length_m = s;
  p.cost = s;
  return p;
}

Primitive mapBy(const Primitive& p, const model::GridSymmetry& S, const model::HeadingSet& hs, int alphas) {
  Primitive q = p;
  const bool refl = S.reflects();
  q.start_heading = model::mapHeading(hs, S, p.start_heading);
  q.end_heading = model::mapHeading(hs, S, p.end_heading);
  q.start_alpha = refl ? alphas - 1 - p.start_alpha : p.start_alpha;
  q.end_alpha = refl ? alphas - 1 - p.end_alpha : p.end_alpha;
  const model::GridVec d = S.apply({p.dx, p.dy});
  q.dx = d.x;
  q.dy = d.y;
  const double th0 = p.state(0, 2), th0m = S.applyAngle(th0);
  for (std::size_t i = 0; i < p.samples(); ++i) {
    double* st = &q.states[i * 7];
    const double x = p.state(i, 0), y = p.state(i, 1);
    st[0] = S.m00 * x + S.m01 * y;
    st[1] = S.m10 * x + S.m11 * y;
    st[2] = th0m + (refl ? -1.0 : 1.0) * (p.state(i, 2) - th0);
    for (int k = 3; k <= 5; ++k) st[k] = refl ? -p.state(i, k) : p.state(i, k);
  }
  return q;
}

Primitive reversed(const Primitive& p, double backward_factor) {
  Primitive q = p;
  q.start_heading = p.end_heading;
  q.start_alpha = p.end_alpha;
  q.end_heading = p.start_heading;
  q.end_alpha = p.start_alpha;
  q.dx = -p.dx;
  q.dy = -p.dy;
  q.direction = schema::Direction::kBackward;
  const std::size_t n = p.samples();
  const double ex = p.state(n - 1, 0), ey = p.state(n - 1, 1), T = p.t.back();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = n - 1 - i;
    q.t[i] = T - p.t[j];
    for (int k = 0; k < 7; ++k) q.states[i * 7 + k] = p.state(j, k);
    q.states[i * 7 + 0] -= ex;
    q.states[i * 7 + 1] -= ey;
    q.u[i] = p.u[j];
  }
  q.cost = p.length_m * backward_factor;
  return q;
}

}  // namespace

model::VehicleParams smallRig() {
  model::VehicleParams v;
  v.name = "small_test_rig";
  v.geometry = {1.5, 1.2, 3.0, 0.3};
  v.footprint.trailer = {-0.6, 3.4, 1.2};
  v.footprint.dolly = {-0.4, 0.4, 0.8};
  v.footprint.truck = {-0.4, 2.0, 1.2};
  return v;
}

schema::Library makeSyntheticLibrary(const SyntheticOptions& o) {
  schema::Library lib;
  lib.vehicle = smallRig();
  const model::Geometry& g = lib.vehicle.geometry;
  const model::HeadingSet hs = model::gridAlignedHeadings(16);
  const double r = o.resolution_m;
  lib.lattice.resolution_m = r;
  lib.lattice.heading_vectors = hs.vectors;
  lib.lattice.heading_angles = hs.angles;
  const double a = model::steeringForTrailerRadius(g, o.turn_radius_m);
  for (double al : {-a, 0.0, a}) {
    const model::Equilibrium e = model::equilibrium(g, al);
    lib.lattice.alpha_e.push_back(al);
    lib.lattice.beta3e.push_back(e.beta3e);
    lib.lattice.beta2e.push_back(e.beta2e);
  }
  lib.cost.backward_factor = o.backward_factor;
  lib.cost.direction_switch_cost = o.direction_switch_cost;
  const auto& L = lib.lattice;
  const int A = 3, zero = 1;
  auto eqAt = [&](int ai, int k) { return k == 0 ? L.beta3e[ai] : k == 1 ? L.beta2e[ai] : L.alpha_e[ai]; };

  std::vector<Primitive> canonical;
  for (int h : {0, 1, 2}) {
    const double th = hs.angles[h];
    const model::GridVec v = hs.vectors[h];
    // Straight lines at alpha_e = 0: exact equilibrium motion.
    for (int n : {1, 2}) {
      Traj tr;
      const int samples = 2 + static_cast<int>(std::ceil(n * std::hypot(v.x, v.y) * r / 0.25));
      for (int i = 0; i < samples; ++i) {
        const double f = static_cast<double>(i) / (samples - 1);
        tr.x.push_back(f * n * v.x * r);
        tr.y.push_back(f * n * v.y * r);
        tr.th.push_back(th);
        tr.b3.push_back(0.0);
        tr.b2.push_back(0.0);
        tr.al.push_back(0.0);
      }
      canonical.push_back(finish(tr, h, zero, h, zero, n * v.x, n * v.y));
    }
    // Turns by j heading steps.
    for (int sa = 0; sa < A; ++sa) {
      for (int j : {-4, -2, -1, 1, 2, 4}) {
        const int sign = j > 0 ? 1 : -1;
        std::vector<int> ends;
        if (sa == zero) {
          ends.push_back(zero);
          if (std::abs(j) == 4) ends.push_back(zero + sign);
        } else {
          if (sa != zero + sign || std::abs(j) == 1) continue;
          ends = {zero, sa};
        }
        const int eh = ((h + j) % 16 + 16) % 16;
        const double th_e = th + std::remainder(hs.angles[eh] - th, 2 * M_PI);
        const double turn = std::abs(th_e - th);
        const double R = o.turn_radius_m;
        const double lx = R * std::sin(turn), ly = sign * R * (1 - std::cos(turn));
        const int dx = static_cast<int>(std::round((std::cos(th) * lx - std::sin(th) * ly) / r));
        const int dy = static_cast<int>(std::round((std::sin(th) * lx + std::cos(th) * ly) / r));
        const double chord = std::hypot(dx * r, dy * r);
        const double handle = 4.0 / 3.0 * std::tan(turn / 4) * chord / (2 * std::sin(turn / 2));
        const double p1x = handle * std::cos(th), p1y = handle * std::sin(th);
        const double p2x = dx * r - handle * std::cos(th_e), p2y = dy * r - handle * std::sin(th_e);
        for (int ea : ends) {
          Traj tr;
          const int samples = 60;
          double prev_th = th;
          for (int i = 0; i < samples; ++i) {
            const double t = static_cast<double>(i) / (samples - 1), u = 1 - t;
            const double bx = 3 * u * u * t * p1x + 3 * u * t * t * p2x + t * t * t * dx * r;
            const double by = 3 * u * u * t * p1y + 3 * u * t * t * p2y + t * t * t * dy * r;
            const double ddx = 3 * u * u * p1x + 6 * u * t * (p2x - p1x) + 3 * t * t * (dx * r - p2x);
            const double ddy = 3 * u * u * p1y + 6 * u * t * (p2y - p1y) + 3 * t * t * (dy * r - p2y);
            const double tang = prev_th + std::remainder(std::atan2(ddy, ddx) - prev_th, 2 * M_PI);
            prev_th = tang;
            tr.x.push_back(bx);
            tr.y.push_back(by);
            tr.th.push_back(i == samples - 1 ? th_e : tang);
            const double w = t * t * (3 - 2 * t), bump = std::pow(std::sin(M_PI * t), 2);
            double vals[3];
            for (int k = 0; k < 3; ++k) {
              const double base = (1 - w) * eqAt(sa, k) + w * eqAt(ea, k);
              vals[k] = base + bump * (eqAt(zero + sign, k) - base);
            }
            tr.b3.push_back(vals[0]);
            tr.b2.push_back(vals[1]);
            tr.al.push_back(vals[2]);
          }
          canonical.push_back(finish(tr, h, sa, eh, ea, dx, dy));
        }
      }
    }
  }
  std::set<std::tuple<int, int, int, int, int, int>> seen;
  std::vector<Primitive> forward;
  for (const auto& S : model::gridSymmetries()) {
    for (const Primitive& c : canonical) {
      Primitive q = mapBy(c, S, hs, A);
      if (seen.insert({q.start_heading, q.start_alpha, q.end_heading, q.end_alpha, q.dx, q.dy}).second) {
        forward.push_back(std::move(q));
      }
    }
  }
  for (const Primitive& p : forward) lib.primitives.push_back(p);
  for (const Primitive& p : forward) lib.primitives.push_back(reversed(p, o.backward_factor));
  return lib;
}

}  // namespace g2t::runtime::synth
