#pragma once
/// @file plan_from_result.hpp
/// planFromResult(): a runtime PlanResult in the independent checker's terms (plan_check.hpp), its
/// lattice endpoints placed from their indices with the library's lattice. Header-only: the checker
/// itself never depends on the runtime; only its callers that plan do.

#include "g2t/runtime/planner.hpp"
#include "plan_check.hpp"

namespace g2t::test_support {

inline PlanUnderTest planFromResult(const schema::LatticeInfo& lat, const runtime::PlanResult& r) {
  auto endpoint = [&](const runtime::LatticeState& s) {
    return Endpoint{s.x * lat.resolution_m, s.y * lat.resolution_m, lat.heading_angles[s.heading], lat.alpha_e[s.alpha]};
  };
  PlanUnderTest p;
  p.start = endpoint(r.start.state);
  p.goal = endpoint(r.goal.state);
  p.cost = r.cost;
  for (const auto& m : r.motions) {
    p.primitives.push_back(m.primitive);
    p.directions.push_back(static_cast<int>(m.direction));
  }
  for (const auto& s : r.path) p.path.push_back({s.x3, s.y3, s.theta3, s.beta3, s.beta2, s.alpha, s.direction, s.s_m});
  return p;
}

}  // namespace g2t::test_support
