#pragma once
/// @file verify.hpp
/// The acceptance test of every solution before it becomes primitives: re-integrate the stored control
/// (ocp::controlAt, the transcription's own interpolation) with an independent fixed-step RK4
/// (model::integrate), forward from the problem's start state, and require that the end lands on the
/// target lattice state and that every bound of eq. (4) holds along the way.
///
/// Units: position error in metres; angle error is the largest of |theta3|, |beta3|, |beta2|, |alpha|
/// errors in radians (and |omega| in rad/m, which must return to 0 as well).

#include <string>

#include "g2t/factory/config.hpp"
#include "g2t/factory/ocp/ocp.hpp"

namespace g2t::factory {

struct Verification {
  double position_error_m = 0.0;
  double angle_error_rad = 0.0;
  /// Largest excess over any bound seen along the re-integration (<= 0: all bounds hold).
  double worst_bound_excess = 0.0;
  std::string worst_bound;  ///< which bound that was
  bool accepted = false;
};

/// Bounds are checked at every RK4 step with an absolute slack of `kBoundSlack` (the collocation enforces
/// them at samples; between samples the exact solution may touch them).
constexpr double kBoundSlack = 1e-6;

Verification verify(const ocp::OcpSpec& spec, const ocp::OcpResult& result, const VerifyConfig& config);

}  // namespace g2t::factory
