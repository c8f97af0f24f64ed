#pragma once
// Problems shared by the OCP tests.
#include <cmath>

#include "g2t/factory/ocp/end_states.hpp"
#include "g2t/factory/ocp/ocp.hpp"

namespace g2t::factory::ocp::testing {

/// The paper rig's equilibrium state for alpha_e at (x3, y3, theta3), omega = 0.
inline model::State<double> eqState(double x3, double y3, double theta3, double alpha_e) {
  return equilibriumState(model::Geometry{}, x3, y3, theta3, alpha_e);
}

/// 90-degree left turn from the straight equilibrium at the origin to (20, 20, pi/2), straight.
inline OcpSpec leftTurn90() {
  OcpSpec s;
  s.x0 = eqState(0, 0, 0, 0);
  s.xf = eqState(20, 20, M_PI / 2, 0);
  return s;
}

}  // namespace g2t::factory::ocp::testing
