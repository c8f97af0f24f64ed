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

model::HeadingSet headingSet(const schema::LatticeInfo& lat) {
  model::HeadingSet h;
  h.vectors = lat.heading_vectors;
  h.angles = lat.heading_angles;
  return h;
}

}  // namespace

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
  const model::HeadingSet h = headingSet(lat);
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
  return {model::mapHeading(headingSet(lat), s, c.heading), mirrorAlpha(c.alpha, lat, s.reflects())};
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
  const double theta_i = lat.heading_angles[sc.heading];
  for (int dk : c.primitives.heading_changes) {
    const double dtheta = headingChange(lat, sc.heading, dk);
    for (int ea = 0; ea < lat.alphaCount(); ++ea) {
      for (int level = 0; level < static_cast<int>(c.primitives.levels.size()); ++level) {
        const LevelConfig& lv = c.primitives.levels[level];
        Transition t{sc.heading, sc.alpha, dk, ea, 0, 0, level};
        if (dk == 0) {
          const double step = std::hypot(v.x, v.y) * r;
          const int n = std::max(1, static_cast<int>(std::lround(lv.straight_length_m / step)));
          t.dx = n * v.x;
          t.dy = n * v.y;
        } else {
          const double chord = 2.0 * lv.turn_radius_m * std::sin(0.5 * std::abs(dtheta));
          const double dir = theta_i + 0.5 * dtheta;
          t.dx = static_cast<int>(std::lround(chord * std::cos(dir) / r));
          t.dy = static_cast<int>(std::lround(chord * std::sin(dir) / r));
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
