#pragma once
/// @file equilibrium.hpp
/// Circular equilibrium configurations, eq. (3): for a constant steering angle alpha_e the rig travels on
/// circles and beta3, beta2 stay constant. Also the inverse map from a wanted trailer radius R3 to alpha_e.
///
/// Units: radians and metres. Radii are of the circles travelled by the truck's rear axle (R1), the dolly
/// axle (R2) and the trailer's rear axle (R3); infinite for alpha_e = 0.

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "g2t/model/vehicle.hpp"

namespace g2t::model {

/// One circular equilibrium configuration.
struct Equilibrium {
  double alpha_e = 0.0;  ///< steering angle, rad
  double beta3e = 0.0;   ///< trailer-dolly angle, rad
  double beta2e = 0.0;   ///< dolly-truck angle, rad
  double R1 = std::numeric_limits<double>::infinity();  ///< truck rear-axle radius, m
  double R2 = std::numeric_limits<double>::infinity();  ///< dolly-axle radius, m
  double R3 = std::numeric_limits<double>::infinity();  ///< trailer rear-axle radius, m
};

/// The supremum of |alpha_e| for which an equilibrium exists: there R2 = L3 and R3 = 0. Beyond it the
/// trailer cannot follow a circle (it would jack-knife). Paper rig: 0.5051 rad.
inline double maxEquilibriumSteering(const Geometry& g) {
  const double r1_sq = g.L3 * g.L3 + g.L2 * g.L2 - g.M1 * g.M1;  // R1^2 at which R2 = L3
  return std::atan(g.L1 / std::sqrt(r1_sq));
}

/// Eq. (3). Throws std::domain_error naming alpha_e and the limit when no equilibrium exists.
inline Equilibrium equilibrium(const Geometry& g, double alpha_e) {
  Equilibrium e;
  e.alpha_e = alpha_e;
  if (!std::isfinite(alpha_e)) throw std::domain_error("alpha_e is not a finite number");
  if (alpha_e == 0.0) return e;
  const double limit = maxEquilibriumSteering(g);
  if (std::abs(alpha_e) >= limit) {
    std::ostringstream os;
    os.precision(6);
    os << "no circular equilibrium for alpha_e = " << alpha_e << " rad: |alpha_e| must be below " << limit
       << " rad for this geometry (there R2 = L3 and the trailer radius R3 reaches zero)";
    throw std::domain_error(os.str());
  }
  const double s = alpha_e > 0 ? 1.0 : -1.0;
  e.R1 = g.L1 / std::abs(std::tan(alpha_e));
  e.R2 = std::sqrt(e.R1 * e.R1 + g.M1 * g.M1 - g.L2 * g.L2);
  e.R3 = std::sqrt(e.R2 * e.R2 - g.L3 * g.L3);
  e.beta3e = s * std::atan(g.L3 / e.R3);
  e.beta2e = s * (std::atan(g.M1 / e.R1) + std::atan(g.L2 / e.R2));
  return e;
}

/// The positive alpha_e whose equilibrium has trailer radius R3 (m). Paper rig, R3 = 20 m: 0.21150 rad.
/// Throws std::domain_error for a non-positive or non-finite R3.
inline double steeringForTrailerRadius(const Geometry& g, double R3) {
  if (!std::isfinite(R3) || R3 <= 0.0) {
    std::ostringstream os;
    os << "trailer radius R3 = " << R3 << " m: must be a positive finite length";
    throw std::domain_error(os.str());
  }
  const double R2 = std::sqrt(R3 * R3 + g.L3 * g.L3);
  const double R1 = std::sqrt(R2 * R2 - g.M1 * g.M1 + g.L2 * g.L2);
  return std::atan(g.L1 / R1);
}

}  // namespace g2t::model
