#pragma once
/// @file kinematics.hpp
/// The general 2-trailer kinematics, eq. (1a-e) of Ljungqvist et al., and the extended state of Section IV
/// (alpha' = omega, omega' = u). Templated on the scalar so that automatic differentiation works.
///
/// State p = (x3, y3, theta3, beta3, beta2): trailer rear-axle position (m, world frame), trailer heading
/// (rad, counter-clockwise from +x), trailer-dolly and dolly-truck angles (rad). Extended state adds the
/// steering angle alpha (rad) and its rate omega. v = +1 forward, -1 backward (time scaled so |v| = 1 m/s
/// at the truck's rear axle: "time" is the truck's travelled distance).

#include <Eigen/Core>
#include <cmath>

#include "g2t/model/vehicle.hpp"

namespace g2t::model {

/// Indices into the extended state (x3, y3, theta3, beta3, beta2, alpha, omega).
enum StateIndex : int { kX3 = 0, kY3 = 1, kTheta3 = 2, kBeta3 = 3, kBeta2 = 4, kAlpha = 5, kOmega = 6 };
constexpr int kPoseDim = 5;   ///< size of p
constexpr int kStateDim = 7;  ///< size of the extended state

template <typename T> using Pose = Eigen::Matrix<T, kPoseDim, 1>;
template <typename T> using State = Eigen::Matrix<T, kStateDim, 1>;

/// dp/dt of eq. (1) for steering angle alpha and speed v (+1 or -1). If `trailer_speed` is given, it
/// gets the trailer axle's signed speed per unit v, cos(beta3) cos(beta2) (1 + M1/L1 tan(beta2) tan(alpha))
/// (positive inside the joint bounds), computed on the way.
template <typename T>
Pose<T> poseRate(const Geometry& g, const Pose<T>& p, const T& alpha, double v, T* trailer_speed = nullptr) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T theta3 = p(kTheta3), beta3 = p(kBeta3), beta2 = p(kBeta2);
  const T ta = tan(alpha);
  const T tb2 = tan(beta2);
  const T cb2 = cos(beta2);
  const T sb3 = sin(beta3);
  const double m = g.M1 / g.L1;
  const T hitch = T(1.0) + m * tb2 * ta;     // (1 + M1/L1 tan(beta2) tan(alpha))
  const T speed3 = cos(beta3) * cb2 * hitch;  // trailer axle speed per unit v
  if (trailer_speed) *trailer_speed = speed3;
  Pose<T> d;
  d(kX3) = v * speed3 * cos(theta3);
  d(kY3) = v * speed3 * sin(theta3);
  d(kTheta3) = v * sb3 * cb2 / g.L3 * hitch;
  d(kBeta3) = v * cb2 * ((tb2 - m * ta) / g.L2 - sb3 / g.L3 * hitch);
  d(kBeta2) = v * (ta / g.L1 - sin(beta2) / g.L2 + g.M1 / (g.L1 * g.L2) * cb2 * ta);
  return d;
}

/// dx/dt of the extended state x = (p, alpha, omega) with control u (steering acceleration).
template <typename T>
State<T> stateRate(const Geometry& g, const State<T>& x, const T& u, double v) {
  State<T> d;
  d.template head<kPoseDim>() = poseRate<T>(g, x.template head<kPoseDim>(), x(kAlpha), v);
  d(kAlpha) = x(kOmega);
  d(kOmega) = u;
  return d;
}

/// Speed of the trailer's rear axle per unit truck speed: |dx3/dt, dy3/dt| / |v|. Used for path length.
template <typename T>
T trailerSpeed(const Geometry& g, const State<T>& x) {
  using std::abs;
  using std::cos;
  using std::tan;
  return abs(cos(x(kBeta3)) * cos(x(kBeta2)) * (T(1.0) + g.M1 / g.L1 * tan(x(kBeta2)) * tan(x(kAlpha))));
}

}  // namespace g2t::model
