// Exact derivatives of the model's poseRate() at one sample by Eigen AutoDiff (forward over forward).
#include "g2t/factory/ocp/sample_dynamics.hpp"

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace g2t::factory::ocp {
namespace {

using Vec4 = Eigen::Matrix<double, kShapeDim, 1>;
using AD1 = Eigen::AutoDiffScalar<Vec4>;                               // value + gradient
using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD1, kShapeDim, 1>>;  // (value + gradient) + d/d(...)

/// Seeds shape variable k as independent direction k of a first-order scalar.
AD1 seed1(double value, int k) { return AD1(value, kShapeDim, k); }

/// Seeds shape variable k for second order: both the inner and the outer derivative are e_k.
AD2 seed2(double value, int k) {
  AD2 r(seed1(value, k));
  for (int j = 0; j < kShapeDim; ++j) r.derivatives()(j) = AD1(j == k ? 1.0 : 0.0);
  return r;
}

template <typename AD, typename Seed>
model::Pose<AD> seededPose(const model::State<double>& x, Seed seed) {
  model::Pose<AD> p;
  p(model::kX3) = AD(x(model::kX3));  // x3, y3 do not enter the rates: constants
  p(model::kY3) = AD(x(model::kY3));
  for (int k = 0; k < 3; ++k) p(kShapeIndex[k]) = seed(x(kShapeIndex[k]), k);
  return p;
}

void setLinearRates(const model::State<double>& x, double u, model::State<double>& f) {
  f(model::kAlpha) = x(model::kOmega);
  f(model::kOmega) = u;
}

}  // namespace

model::State<double> sampleRate(const model::Geometry& g, const model::State<double>& x, double u) {
  return model::stateRate<double>(g, x, u, 1.0);
}

void sampleJacobian(const model::Geometry& g, const model::State<double>& x, double u, SampleDerivatives& out) {
  const model::Pose<AD1> p = seededPose<AD1>(x, seed1);
  const AD1 alpha = seed1(x(model::kAlpha), 3);
  const model::Pose<AD1> d = model::poseRate<AD1>(g, p, alpha, 1.0);
  for (int i = 0; i < model::kPoseDim; ++i) {
    out.f(i) = d(i).value();
    out.J.row(i) = d(i).derivatives().transpose();
  }
  setLinearRates(x, u, out.f);
}

void sampleHessian(const model::Geometry& g, const model::State<double>& x, double u, SampleDerivatives& out) {
  const model::Pose<AD2> p = seededPose<AD2>(x, seed2);
  const AD2 alpha = seed2(x(model::kAlpha), 3);
  const model::Pose<AD2> d = model::poseRate<AD2>(g, p, alpha, 1.0);
  for (int i = 0; i < model::kPoseDim; ++i) {
    out.f(i) = d(i).value().value();
    out.J.row(i) = d(i).value().derivatives().transpose();
    for (int r = 0; r < kShapeDim; ++r) out.H[i].row(r) = d(i).derivatives()(r).derivatives().transpose();
  }
  setLinearRates(x, u, out.f);
}

}  // namespace g2t::factory::ocp
