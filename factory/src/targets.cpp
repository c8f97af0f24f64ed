// The posing rule and the D4 reduction of the lattice's transitions. See targets.hpp.
#include "g2t/factory/targets.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "g2t/model/equilibrium.hpp"

namespace g2t::factory {
namespace {
int mirrorAlpha(int alpha, const schema::LatticeInfo& lat, bool reflects) { return reflects ? lat.alphaCount() - 1 - alpha : alpha; }

}  // namespace

double trailerCurvature(const model::Geometry& g, double alpha_e) {
  if (alpha_e == 0.0) return 0.0;
  const model::Equilibrium e = model::equilibrium(g, alpha_e);
  return (alpha_e > 0 ? 1.0 : -1.0) / e.R3;
}

CurvatureProfile referenceProfile(double kappa_i, double kappa_f, double dtheta, double kappa_max, double ramp_m) {
  // Heading change of ramp(kappa_i -> k_m), hold h, ramp(k_m -> kappa_f):
  //   dtheta = ramp (kappa_i + k_m) / 2 + k_m h + ramp (k_m + kappa_f) / 2.
  CurvatureProfile p;
  p.ramp_m = ramp_m;
  p.kappa_i = kappa_i;
  p.kappa_f = kappa_f;
  const double ends = 0.5 * ramp_m * (kappa_i + kappa_f);
  const double k_needed = (dtheta - ends) / ramp_m;  // the peak with no hold
  if (std::abs(k_needed) <= kappa_max) {
    p.kappa_m = k_needed;
    p.hold_m = 0.0;
  } else {
    p.kappa_m = std::copysign(kappa_max, k_needed);
    p.hold_m = (dtheta - ends - ramp_m * p.kappa_m) / p.kappa_m;
  }
  return p;
}

std::array<double, 3> integrateProfile(const CurvatureProfile& p, double theta_i) {
  // Exact heading, position by the midpoint rule on a fine step (0.01 m): the target is rounded to the
  // grid afterwards, so millimetres do not matter.
  double x = 0.0, y = 0.0, th = theta_i;
  const double total = 2.0 * p.ramp_m + p.hold_m;
  const int n = std::max(1, static_cast<int>(std::ceil(total / 0.01)));
  const double ds = total / n;
  auto kappa = [&](double s) {
    if (s < p.ramp_m) return p.kappa_i + (p.kappa_m - p.kappa_i) * s / p.ramp_m;
    if (s < p.ramp_m + p.hold_m) return p.kappa_m;
    return p.kappa_m + (p.kappa_f - p.kappa_m) * (s - p.ramp_m - p.hold_m) / p.ramp_m;
  };
  for (int i = 0; i < n; ++i) {
    const double s = (i + 0.5) * ds;
    const double th_mid = th + 0.5 * ds * kappa(s);
    x += ds * std::cos(th_mid);
    y += ds * std::sin(th_mid);
    th += ds * kappa(s);
  }
  return {x, y, th};
}

model::GridVec referenceDisplacement(const FactoryConfig& c, const schema::LatticeInfo& lat, StartClass sc, int dk, int end_alpha,
                                     const LevelConfig& level) {
  const model::Geometry& g = c.vehicle.geometry;
  const CurvatureProfile p = referenceProfile(trailerCurvature(g, lat.alpha_e[sc.alpha]), trailerCurvature(g, lat.alpha_e[end_alpha]),
                                              headingChange(lat, sc.heading, dk), 1.0 / level.turn_radius_m,
                                              level.curvature_ramp_L3 * g.L3);
  const auto end = integrateProfile(p, lat.heading_angles[sc.heading]);
  return {static_cast<int>(std::lround(end[0] / lat.resolution_m)), static_cast<int>(std::lround(end[1] / lat.resolution_m))};
}

double headingChange(const schema::LatticeInfo& lat, int k, int dk) {
  const int H = lat.headingCount();
  const int e = ((k + dk) % H + H) % H;
  double d = lat.heading_angles[e] - lat.heading_angles[k];
  d = std::remainder(d, 2 * M_PI);
  if (dk > 0 && d <= 0) d += 2 * M_PI;
  if (dk < 0 && d >= 0) d -= 2 * M_PI;
  return d;
}

schema::LatticeInfo makeLattice(const FactoryConfig& c) {
  schema::LatticeInfo lat;
  lat.resolution_m = c.lattice.resolution_m;
  const model::HeadingSet h = model::gridAlignedHeadings(c.lattice.headings);
  lat.heading_vectors = h.vectors;
  lat.heading_angles = h.angles;
  lat.alpha_e = c.lattice.alpha_e;
  for (double a : lat.alpha_e) {
    const model::Equilibrium e = model::equilibrium(c.vehicle.geometry, a);
    lat.beta3e.push_back(e.beta3e);
    lat.beta2e.push_back(e.beta2e);
  }
  return lat;
}

Transition transform(const Transition& t, const model::GridSymmetry& s, const schema::LatticeInfo& lat) {
  const model::HeadingSet h = lat.headingSet();
  const bool r = s.reflects();
  Transition o = t;
  o.start_heading = model::mapHeading(h, s, t.start_heading);
  o.start_alpha = mirrorAlpha(t.start_alpha, lat, r);
  o.dk = r ? -t.dk : t.dk;
  o.end_alpha = mirrorAlpha(t.end_alpha, lat, r);
  const model::GridVec d = s.apply({t.dx, t.dy});
  o.dx = d.x;
  o.dy = d.y;
  return o;
}

StartClass transform(const StartClass& c, const model::GridSymmetry& s, const schema::LatticeInfo& lat) {
  return {model::mapHeading(lat.headingSet(), s, c.heading), mirrorAlpha(c.alpha, lat, s.reflects())};
}

std::vector<StartClass> canonicalStarts(const schema::LatticeInfo& lat) {
  std::vector<StartClass> out;
  const auto syms = model::gridSymmetries();
  for (int k = 0; k < lat.headingCount(); ++k) {
    for (int a = 0; a < lat.alphaCount(); ++a) {
      const StartClass c{k, a};
      bool smallest = true;
      for (const auto& s : syms) {
        const StartClass m = transform(c, s, lat);
        if (std::pair(m.heading, m.alpha) < std::pair(k, a)) smallest = false;
      }
      if (smallest) out.push_back(c);
    }
  }
  return out;
}

std::vector<Transition> posedTransitions(const FactoryConfig& c, const schema::LatticeInfo& lat, StartClass sc) {
  std::map<std::array<int, 6>, Transition> by_target;  // target without level -> lowest level
  const double r = lat.resolution_m;
  const model::GridVec v = lat.heading_vectors[sc.heading];
  for (int dk : c.primitives.heading_changes) {
    for (int ea = 0; ea < lat.alphaCount(); ++ea) {
      for (int level = 0; level < static_cast<int>(c.primitives.levels.size()); ++level) {
        const LevelConfig& lv = c.primitives.levels[level];
        Transition t{sc.heading, sc.alpha, dk, ea, 0, 0, level};
        if (dk == 0 && lat.alpha_e[sc.alpha] == 0.0 && lat.alpha_e[ea] == 0.0) {
          const double step = std::hypot(v.x, v.y) * r;
          const int n = std::max(1, static_cast<int>(std::lround(lv.straight_length_m / step)));
          t.dx = n * v.x;
          t.dy = n * v.y;
        } else {
          const model::GridVec d = referenceDisplacement(c, lat, sc, dk, ea, lv);
          t.dx = d.x;
          t.dy = d.y;
        }
        if (t.dx == 0 && t.dy == 0) continue;
        const std::array<int, 6> target{t.start_heading, t.start_alpha, t.dk, t.end_alpha, t.dx, t.dy};
        by_target.emplace(target, t);  // levels ascend: the first (roomiest) one stays
      }
    }
  }
  std::vector<Transition> out;
  for (const auto& [k, t] : by_target) out.push_back(t);
  std::sort(out.begin(), out.end());
  return out;
}

Canonical canonicalize(const Transition& t, const schema::LatticeInfo& lat) {
  const auto syms = model::gridSymmetries();
  Canonical best{t, 0};
  for (int i = 0; i < 8; ++i) {
    const Transition m = transform(t, syms[i], lat);
    if (m < best.transition) best = {m, 0};
  }
  // Find the symmetry that maps the canonical transition back onto t.
  for (int i = 0; i < 8; ++i) {
    if (transform(best.transition, syms[i], lat) == t) {
      best.symmetry = i;
      return best;
    }
  }
  throw std::logic_error("canonicalize: no symmetry maps the canonical transition back");
}

ForwardPlan planForward(const FactoryConfig& c, const schema::LatticeInfo& lat) {
  const auto syms = model::gridSymmetries();
  std::set<Transition> all;
  for (const StartClass& sc : canonicalStarts(lat)) {
    for (const Transition& t : posedTransitions(c, lat, sc)) {
      for (const auto& s : syms) all.insert(transform(t, s, lat));
    }
  }
  ForwardPlan plan;
  std::map<Transition, int> ocp_index;
  std::vector<std::pair<Transition, Canonical>> canon;
  for (const Transition& t : all) {
    const Canonical k = canonicalize(t, lat);
    ocp_index.emplace(k.transition, 0);
    canon.emplace_back(t, k);
  }
  for (auto& [t, i] : ocp_index) {
    i = static_cast<int>(plan.ocps.size());
    plan.ocps.push_back(t);
  }
  for (const auto& [t, k] : canon) plan.primitives.push_back({t, ocp_index.at(k.transition), k.symmetry});
  return plan;
}

}  // namespace g2t::factory
