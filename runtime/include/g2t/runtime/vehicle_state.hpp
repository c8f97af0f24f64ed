#pragma once
/// @file vehicle_state.hpp
/// The rig's real state (not necessarily on the lattice nor in an equilibrium) and an exact goal pose,
/// with their validation against the vehicle's physical bounds. Nothing is clamped or snapped here: a
/// state outside the bounds is reported with the reason, and the caller refuses it.
///
/// Units: metres, radians, world frame of the map; omega in rad per metre of truck travel (vehicle.hpp).

#include <string>

#include "g2t/model/vehicle.hpp"

namespace g2t::runtime {

/// Full extended state of eq. (1) plus the steering chain: trailer rear axle (x3, y3), trailer heading
/// theta3, joint angles beta3 (trailer-dolly), beta2 (dolly-truck), steering alpha and its rate omega.
struct VehicleState {
  double x3 = 0.0, y3 = 0.0, theta3 = 0.0, beta3 = 0.0, beta2 = 0.0, alpha = 0.0, omega = 0.0;
};

/// An exact goal: trailer axle pose, reached at rest in the circular equilibrium of alpha_e (eq. 3), with
/// omega = 0.
struct GoalPose {
  double x3 = 0.0, y3 = 0.0, theta3 = 0.0, alpha_e = 0.0;
};

/// Empty when `s` is a valid start for `v`; otherwise the reason, naming the field and the bound:
/// a non-finite value, |beta3| > beta3_max, |beta2| > beta2_max, |alpha| > alpha_max, |omega| > omega_max.
std::string startStateProblem(const VehicleState& s, const model::VehicleParams& v);

/// Empty when `g` is a valid goal; otherwise the reason: a non-finite value, |alpha_e| > alpha_max, or an
/// alpha_e without a circular equilibrium (equilibrium.hpp).
std::string goalPoseProblem(const GoalPose& g, const model::VehicleParams& v);

/// The state standing in the circular equilibrium of alpha_e at pose (x3, y3, theta3), omega = 0.
/// Throws std::domain_error when alpha_e has no equilibrium.
VehicleState equilibriumState(const model::Geometry& g, double x3, double y3, double theta3, double alpha_e);

}  // namespace g2t::runtime
