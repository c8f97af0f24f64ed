#pragma once
/// @file end_states.hpp
/// End states for eq. (4): the extended state of a circular equilibrium (eq. 3) at a trailer pose, omega = 0.
/// Positions in metres (world frame), angles in radians; theta3 is kept as given (unwrapped).

#include "g2t/model/equilibrium.hpp"
#include "g2t/model/kinematics.hpp"

namespace g2t::factory::ocp {

/// (x3, y3, theta3, beta3e, beta2e, alpha_e, 0). Throws std::domain_error when alpha_e has no equilibrium.
inline model::State<double> equilibriumState(const model::Geometry& g, double x3, double y3, double theta3,
                                             double alpha_e) {
  const model::Equilibrium e = model::equilibrium(g, alpha_e);
  model::State<double> s;
  s << x3, y3, theta3, e.beta3e, e.beta2e, alpha_e, 0.0;
  return s;
}

}  // namespace g2t::factory::ocp
