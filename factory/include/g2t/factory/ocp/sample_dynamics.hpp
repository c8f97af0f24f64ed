#pragma once
/// @file sample_dynamics.hpp
/// The extended dynamics f(x, u) = stateRate(x, u, v = +1) at one collocation sample with its exact first
/// and second derivatives, for the Hermite-Simpson transcription.
///
/// Structure used: x3 and y3 do not enter f; the pose rates (outputs 0..4) depend nonlinearly on the four
/// "shape" variables s = (theta3, beta3, beta2, alpha) only; alpha' = omega and omega' = u are linear.
/// The derivatives are computed by forward-over-forward automatic differentiation (Eigen AutoDiff) of the
/// model's own templated poseRate(), so they are exact and cannot drift from the model.

#include <array>

#include <Eigen/Core>

#include "g2t/model/kinematics.hpp"
#include "g2t/model/vehicle.hpp"

namespace g2t::factory::ocp {

/// Number of shape variables and their positions in the extended state.
constexpr int kShapeDim = 4;
constexpr std::array<int, kShapeDim> kShapeIndex = {model::kTheta3, model::kBeta3, model::kBeta2, model::kAlpha};

/// f and its derivatives at one sample.
struct SampleDerivatives {
  model::State<double> f;                              ///< stateRate(x, u, +1)
  Eigen::Matrix<double, model::kPoseDim, kShapeDim> J;  ///< d pose rate / d shape
  /// d^2 (pose rate i) / d shape^2, one symmetric 4x4 per pose output (filled only when asked).
  std::array<Eigen::Matrix<double, kShapeDim, kShapeDim>, model::kPoseDim> H;
};

/// f only (plain doubles).
model::State<double> sampleRate(const model::Geometry& g, const model::State<double>& x, double u);

/// f and J (first-order AutoDiff, 4 directions).
void sampleJacobian(const model::Geometry& g, const model::State<double>& x, double u, SampleDerivatives& out);

/// f, J and H (nested second-order AutoDiff, 4 x 4 directions).
void sampleHessian(const model::Geometry& g, const model::State<double>& x, double u, SampleDerivatives& out);

}  // namespace g2t::factory::ocp
