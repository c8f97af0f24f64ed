// Starting point for Ipopt: a cubic Hermite curve between the end poses, equilibrium shapes along it.
#include "g2t/factory/ocp/initial_guess.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "g2t/model/equilibrium.hpp"

namespace g2t::factory::ocp {
namespace {

using model::State;

/// Cubic Hermite curve P(s), s in [0, 1], with its first two derivatives.
struct HermiteCurve {
  Eigen::Vector2d p0, p1, m0, m1;

  HermiteCurve(const OcpSpec& spec, double tangent_scale) {
    p0 = {spec.x0(model::kX3), spec.x0(model::kY3)};
    p1 = {spec.xf(model::kX3), spec.xf(model::kY3)};
    // A cubic Hermite arc of turning angle phi has tangent length chord / cos^2(phi / 4); capped at 4 chords
    // (|phi| -> 2 pi).
    const double c = std::cos(0.25 * (spec.xf(model::kTheta3) - spec.x0(model::kTheta3)));
    const double arc = std::min(1.0 / std::max(c * c, 1e-12), 4.0);
    const double scale = tangent_scale * arc * std::max((p1 - p0).norm(), 1e-3);
    m0 = scale * Eigen::Vector2d(std::cos(spec.x0(model::kTheta3)), std::sin(spec.x0(model::kTheta3)));
    m1 = scale * Eigen::Vector2d(std::cos(spec.xf(model::kTheta3)), std::sin(spec.xf(model::kTheta3)));
  }
  Eigen::Vector2d at(double s) const {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 + (s3 - s2) * m1;
  }
  Eigen::Vector2d d1(double s) const {
    const double s2 = s * s;
    return (6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 + (3 * s2 - 2 * s) * m1;
  }
  Eigen::Vector2d d2(double s) const {
    return (12 * s - 6) * p0 + (6 * s - 4) * m0 + (-12 * s + 6) * p1 + (6 * s - 2) * m1;
  }
  double curvature(double s) const {
    const Eigen::Vector2d a = d1(s), b = d2(s);
    const double n = std::max(a.norm(), 1e-9);
    return (a.x() * b.y() - a.y() * b.x()) / (n * n * n);
  }
};

constexpr int kLengthSteps = 256;  // arc-length table resolution (error << 1 cm for lattice-sized curves)

/// Cumulative arc length at s = i / kLengthSteps (Simpson per step).
std::vector<double> arcLengthTable(const HermiteCurve& c) {
  std::vector<double> len(kLengthSteps + 1, 0.0);
  const double ds = 1.0 / kLengthSteps;
  for (int i = 0; i < kLengthSteps; ++i) {
    const double s = i * ds;
    const double seg = ds / 6 * (c.d1(s).norm() + 4 * c.d1(s + ds / 2).norm() + c.d1(s + ds).norm());
    len[i + 1] = len[i] + seg;
  }
  return len;
}

/// The curve parameter at arc length `sigma` (linear inverse of the table).
double parameterAt(const std::vector<double>& len, double sigma) {
  const auto it = std::lower_bound(len.begin(), len.end(), sigma);
  if (it == len.begin()) return 0.0;
  if (it == len.end()) return 1.0;
  const int i = static_cast<int>(it - len.begin());
  const double span = len[i] - len[i - 1];
  const double frac = span > 0 ? (sigma - len[i - 1]) / span : 0.0;
  return (i - 1 + frac) / kLengthSteps;
}

/// The equilibrium (eq. 3) whose trailer circle has curvature kappa, steering clamped to `alpha_cap`.
model::Equilibrium equilibriumForCurvature(const model::Geometry& g, double kappa, double alpha_cap) {
  if (std::abs(kappa) < 1e-6) return model::equilibrium(g, 0.0);
  const double cap = std::min(alpha_cap, 0.95 * model::maxEquilibriumSteering(g));
  const double alpha = std::min(model::steeringForTrailerRadius(g, 1.0 / std::abs(kappa)), cap);
  return model::equilibrium(g, kappa > 0 ? alpha : -alpha);
}

}  // namespace

double guessCurveLength(const OcpSpec& spec, double tangent_scale) {
  return std::max(arcLengthTable(HermiteCurve(spec, tangent_scale)).back(), 1e-3);
}

TimeBounds timeBounds(const OcpSpec& spec, const OcpOptions& options) {
  // Trailer speed per unit truck speed: cos(b3) (cos(b2) + M1/L1 tan(alpha) sin(b2)) <= hypot(1, M1/L1 tan(alpha)).
  const double m = spec.geometry.M1 / spec.geometry.L1 * std::tan(spec.limits.alphaBound());
  const double chord = std::hypot(spec.xf(model::kX3) - spec.x0(model::kX3), spec.xf(model::kY3) - spec.x0(model::kY3));
  TimeBounds b;
  b.lower = std::max(options.T_min, chord / std::hypot(1.0, m));
  b.upper = std::min(options.T_max, options.T_max_factor * guessCurveLength(spec, options.guess.tangent_scale));
  if (!(b.lower < b.upper)) {
    throw std::invalid_argument("T bounds: lower " + std::to_string(b.lower) + " m (T_min or chord) >= upper " +
                                std::to_string(b.upper) + " m (T_max or T_max_factor * guessed length)");
  }
  return b;
}

std::vector<double> initialGuess(const HermiteSimpson& nlp, const OcpSpec& spec, const OcpOptions& options,
                                 const GuessSettings& settings) {
  const HermiteCurve curve(spec, settings.tangent_scale);
  const std::vector<double> len = arcLengthTable(curve);
  const double L = std::max(len.back(), 1e-3);
  const TimeBounds bounds = timeBounds(spec, options);
  const double T = std::clamp(L, bounds.lower, bounds.upper);
  const int S = nlp.samples();
  const model::Limits& lim = spec.limits;

  // Curve heading, unwrapped along the samples, then corrected to end at the caller's theta3.
  std::vector<double> s_of(S), theta(S);
  for (int j = 0; j < S; ++j) {
    s_of[j] = parameterAt(len, L * j / (S - 1));
    const Eigen::Vector2d d = curve.d1(s_of[j]);
    const double raw = std::atan2(d.y(), d.x());
    theta[j] = j == 0 ? spec.x0(model::kTheta3) + std::remainder(raw - spec.x0(model::kTheta3), 2 * M_PI)
                      : theta[j - 1] + std::remainder(raw - theta[j - 1], 2 * M_PI);
  }
  const double start_err = spec.x0(model::kTheta3) - theta.front();
  const double end_err = spec.xf(model::kTheta3) - theta.back();

  std::vector<double> z(nlp.numVariables(), 0.0);
  std::vector<double> alpha(S);
  for (int j = 0; j < S; ++j) {
    const double r = static_cast<double>(j) / (S - 1);
    const Eigen::Vector2d p = curve.at(s_of[j]);
    State<double> x = State<double>::Zero();
    x(model::kX3) = p.x();
    x(model::kY3) = p.y();
    x(model::kTheta3) = theta[j] + (1 - r) * start_err + r * end_err;
    if (settings.shape == GuessShape::kCurvature && j > 0 && j < S - 1) {
      const model::Equilibrium e = equilibriumForCurvature(spec.geometry, curve.curvature(s_of[j]), 0.9 * lim.alphaBound());
      x(model::kBeta3) = std::clamp(e.beta3e, -0.9 * lim.beta3_max, 0.9 * lim.beta3_max);
      x(model::kBeta2) = std::clamp(e.beta2e, -0.9 * lim.beta2_max, 0.9 * lim.beta2_max);
      x(model::kAlpha) = e.alpha_e;
    } else {
      x.segment<3>(model::kBeta3) = (1 - r) * spec.x0.segment<3>(model::kBeta3) + r * spec.xf.segment<3>(model::kBeta3);
    }
    if (j == 0) x = spec.x0;
    if (j == S - 1) x = spec.xf;
    alpha[j] = x(model::kAlpha);
    std::copy(x.data(), x.data() + model::kStateDim, z.begin() + HermiteSimpson::index(j, 0));
  }
  // omega = d alpha / dt and u = d omega / dt by central differences on the sample grid (dt = T / 2N).
  const double dt = T / (S - 1);
  std::vector<double> omega(S, 0.0);
  for (int j = 1; j < S - 1; ++j) {
    omega[j] = std::clamp((alpha[j + 1] - alpha[j - 1]) / (2 * dt), -0.9 * lim.omega_max, 0.9 * lim.omega_max);
  }
  for (int j = 0; j < S; ++j) {
    z[HermiteSimpson::index(j, model::kOmega)] = omega[j];
    const double u = (omega[std::min(j + 1, S - 1)] - omega[std::max(j - 1, 0)]) / (2 * dt);
    z[HermiteSimpson::index(j, model::kStateDim)] = std::clamp(u, -0.9 * lim.u_max, 0.9 * lim.u_max);
  }
  z[nlp.indexT()] = T;
  return z;
}

}  // namespace g2t::factory::ocp
