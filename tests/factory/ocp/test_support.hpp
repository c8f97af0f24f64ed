// Shared scenarios for the OCP tests: equilibrium end states on the paper rig.
#pragma once
#include "g2t/factory/ocp/ocp.hpp"
#include "g2t/model/equilibrium.hpp"

namespace g2t::factory::ocp::testing {

inline model::State<double> equilibriumState(double x3, double y3, double theta3, double alpha_e) {
  const model::Equilibrium e = model::equilibrium(model::Geometry{}, alpha_e);
  model::State<double> s;
  s << x3, y3, theta3, e.beta3e, e.beta2e, alpha_e, 0.0;
  return s;
}

/// 90-degree left turn from the straight equilibrium at the origin to (20, 20, pi/2), straight.
inline OcpSpec leftTurn90() {
  OcpSpec s;
  s.x0 = equilibriumState(0, 0, 0, 0);
  s.xf = equilibriumState(20, 20, M_PI / 2, 0);
  return s;
}

}  // namespace g2t::factory::ocp::testing
