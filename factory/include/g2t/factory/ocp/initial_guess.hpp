#pragma once
/// @file initial_guess.hpp
/// The starting point handed to Ipopt. The trailer axle (x3, y3) follows a cubic Hermite curve from the start
/// pose to the end pose with tangents along theta3 (see GuessSettings::tangent_scale), sampled at uniform
/// arc length; T is the curve's length. theta3 is the curve's unwrapped heading, corrected linearly so that
/// it ends at xf.theta3 exactly (the caller's unwrapped target). The shape (beta3, beta2, alpha) is either
/// interpolated linearly between the end equilibria or taken as the equilibrium of the curve's local
/// curvature; omega and u are finite differences of alpha, clamped to their bounds.

#include <vector>

#include "g2t/factory/ocp/ocp.hpp"
#include "g2t/factory/ocp/transcription.hpp"

namespace g2t::factory::ocp {

/// The cubic Hermite curve's length, m (used for the T guess). Never below 1e-3.
double guessCurveLength(const OcpSpec& spec, double tangent_scale);

/// The bounds on T handed to Ipopt, metres: lower = max(T_min, chord / max trailer speed), upper =
/// min(T_max, T_max_factor * guessCurveLength). Throws std::invalid_argument when lower >= upper.
struct TimeBounds {
  double lower = 0.0;
  double upper = 0.0;
};
TimeBounds timeBounds(const OcpSpec& spec, const OcpOptions& options);

/// A full variable vector for `nlp` (size nlp.numVariables()); T is clamped into timeBounds().
std::vector<double> initialGuess(const HermiteSimpson& nlp, const OcpSpec& spec, const OcpOptions& options,
                                 const GuessSettings& settings);

}  // namespace g2t::factory::ocp
