// Separated Hermite-Simpson transcription of eq. (4): values, sparse Jacobian and sparse Lagrangian Hessian.
#include "g2t/factory/ocp/transcription.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace g2t::factory::ocp {
namespace {

using model::kAlpha;
using model::kOmega;
using model::kPoseDim;
using model::kStateDim;
constexpr int kU = model::kStateDim;  // local index of u within a sample

/// Coefficients of one defect type for the samples (a, m, b) of an interval: the defect of output i is
/// sum_s lin[s] x_s[i] - h sum_s w[s] f_i(z_s).
struct DefectRule {
  double lin[3];
  double w[3];
};
constexpr DefectRule kSimpson{{-1.0, 0.0, 1.0}, {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0}};
constexpr DefectRule kHermite{{-0.5, 1.0, -0.5}, {1.0 / 8.0, 0.0, -1.0 / 8.0}};
constexpr const DefectRule* kRules[2] = {&kSimpson, &kHermite};
/// Simpson weights of u^2 on one interval (divided by h), as a matrix: u_k^T kUU u_k. Measured against the
/// exact integral of the quadratic u (weights 4,16,4 / 30 with couplings 2,2,-1 / 30): the exact form gave
/// more re-integration failures at N = 40 (25 vs 20 of 107 hard targets; 1.3e-3 vs 4.3e-4 m on a 180-degree
/// turn), so the classic Hermite-Simpson quadrature is kept. Must stay diagonal (no Hessian couplings).
constexpr double kUU[3][3] = {{1.0 / 6, 0.0, 0.0}, {0.0, 4.0 / 6, 0.0}, {0.0, 0.0, 1.0 / 6}};

double uSquareIntegral(const double* z, int k) {
  double sum = 0.0;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) sum += kUU[r][c] * z[HermiteSimpson::index(2 * k + r, kU)] * z[HermiteSimpson::index(2 * k + c, kU)];
  }
  return sum;
}

/// Local variables (within a sample) that f_i depends on.
std::vector<int> dependencies(int i) {
  if (i < kPoseDim) return {kShapeIndex[0], kShapeIndex[1], kShapeIndex[2], kShapeIndex[3]};
  if (i == kAlpha) return {kOmega};
  return {kU};
}

/// d f_i / d z_local at a sample whose Jacobian is in d.
double rateDerivative(const SampleDerivatives& d, int i, int local) {
  if (i < kPoseDim) return d.J(i, local - kShapeIndex[0]);  // shape indices are contiguous 2..5
  return 1.0;  // alpha' = omega, omega' = u
}

model::State<double> stateAt(const double* z, int j) {
  return Eigen::Map<const model::State<double>>(z + HermiteSimpson::index(j, 0));
}

}  // namespace

HermiteSimpson::HermiteSimpson(const model::Geometry& geometry, int intervals, double time_weight)
    : g_(geometry), N_(intervals), time_weight_(time_weight) {
  if (intervals < 2) throw std::invalid_argument("intervals = " + std::to_string(intervals) + ": must be >= 2");
  static_assert(kShapeIndex[1] == kShapeIndex[0] + 1 && kShapeIndex[3] == kShapeIndex[0] + 3,
                "shape variables must be contiguous in the state");
  work_.resize(samples());
  buildJacobian();
  buildHessian();
}

double HermiteSimpson::quadratureWeight(int j) const {
  if (j % 2 == 1) return 4.0 / 6.0;
  return (j == 0 || j == 2 * N_) ? 1.0 / 6.0 : 2.0 / 6.0;
}

void HermiteSimpson::buildJacobian() {
  for (int k = 0; k < N_; ++k) {
    for (int defect = 0; defect < 2; ++defect) {
      const DefectRule& rule = *kRules[defect];
      for (int i = 0; i < kStateDim; ++i) {
        const int row = kDefectsPerInterval * k + kStateDim * defect + i;
        for (int s = 0; s < 3; ++s) {
          const int j = 2 * k + s;
          const std::vector<int> deps = rule.w[s] != 0.0 ? dependencies(i) : std::vector<int>{};
          const bool identity_in_deps = std::find(deps.begin(), deps.end(), i) != deps.end();
          std::vector<int> locals = deps;
          if (rule.lin[s] != 0.0 && !identity_in_deps) locals.push_back(i);
          for (int l : locals) {
            const bool in_rate = std::find(deps.begin(), deps.end(), l) != deps.end();
            jac_.rows.push_back(row);
            jac_.cols.push_back(index(j, l));
            jac_entries_.push_back({j, l, i, k, l == i ? rule.lin[s] : 0.0, in_rate ? rule.w[s] : 0.0, defect});
          }
        }
        jac_.rows.push_back(row);
        jac_.cols.push_back(indexT());
        jac_entries_.push_back({-1, -1, i, k, 0.0, 0.0, defect});
      }
    }
  }
}

void HermiteSimpson::buildHessian() {
  // Per sample, in this order: shape block lower triangle (10), omega and u diagonals (2), T row (6).
  for (int j = 0; j < samples(); ++j) {
    for (int r = 0; r < kShapeDim; ++r) {
      for (int c = 0; c <= r; ++c) {
        hess_.rows.push_back(index(j, kShapeIndex[r]));
        hess_.cols.push_back(index(j, kShapeIndex[c]));
      }
    }
    for (int l : {static_cast<int>(kOmega), kU}) {
      hess_.rows.push_back(index(j, l));
      hess_.cols.push_back(index(j, l));
    }
    for (int l = kShapeIndex[0]; l <= kU; ++l) {
      hess_.rows.push_back(indexT());
      hess_.cols.push_back(index(j, l));
    }
    if (j == 0) hess_per_sample_ = hess_.nnz();
  }
}

double HermiteSimpson::objective(const double* z) const {
  const double T = z[indexT()];
  double sum = 0.0;
  for (int j = 0; j < samples(); ++j) {
    const double omega = z[index(j, kOmega)];
    sum += quadratureWeight(j) * kOmegaWeight * omega * omega;
  }
  for (int k = 0; k < N_; ++k) sum += uSquareIntegral(z, k);
  return T / N_ * sum + time_weight_ * T;
}

double HermiteSimpson::uGradient(const double* z, int j) const {
  double g = 0.0;  // d/du_j of sum_k uSquareIntegral(z, k)
  const int k_first = j == 0 ? 0 : (j - 1) / 2, k_last = std::min(j / 2, N_ - 1);
  for (int k = k_first; k <= k_last; ++k) {
    const int s = j - 2 * k;
    for (int c = 0; c < 3; ++c) g += 2.0 * kUU[s][c] * z[index(2 * k + c, kU)];
  }
  return g;
}

double HermiteSimpson::uCurvature(int j) const {
  if (j % 2 == 1) return 2.0 * kUU[1][1];
  return (j == 0 || j == 2 * N_) ? 2.0 * kUU[0][0] : 4.0 * kUU[0][0];
}

void HermiteSimpson::objectiveGradient(const double* z, double* grad) const {
  const double T = z[indexT()];
  for (int v = 0; v < numVariables(); ++v) grad[v] = 0.0;
  for (int j = 0; j < samples(); ++j) {
    const double omega = z[index(j, kOmega)];
    grad[index(j, kOmega)] = T / N_ * quadratureWeight(j) * 2.0 * kOmegaWeight * omega;
    grad[index(j, kU)] = T / N_ * uGradient(z, j);
  }
  grad[indexT()] = (objective(z) - time_weight_ * T) / T + time_weight_;
}

void HermiteSimpson::constraints(const double* z, double* g) const {
  const double h = z[indexT()] / N_;
  for (int j = 0; j < samples(); ++j) work_[j].f = sampleRate(g_, stateAt(z, j), z[index(j, kU)]);
  for (int k = 0; k < N_; ++k) {
    for (int defect = 0; defect < 2; ++defect) {
      const DefectRule& rule = *kRules[defect];
      model::State<double> d = model::State<double>::Zero();
      for (int s = 0; s < 3; ++s) {
        const int j = 2 * k + s;
        d += rule.lin[s] * stateAt(z, j) - h * rule.w[s] * work_[j].f;
      }
      for (int i = 0; i < kStateDim; ++i) g[kDefectsPerInterval * k + kStateDim * defect + i] = d(i);
    }
  }
}

void HermiteSimpson::jacobianValues(const double* z, double* values) const {
  const double h = z[indexT()] / N_;
  for (int j = 0; j < samples(); ++j) sampleJacobian(g_, stateAt(z, j), z[index(j, kU)], work_[j]);
  for (std::size_t e = 0; e < jac_entries_.size(); ++e) {
    const JacEntry& je = jac_entries_[e];
    if (je.sample < 0) {  // d/dT: -(1/N) sum_s w_s f_i(s)
      const DefectRule& rule = *kRules[je.defect];
      double sum = 0.0;
      for (int s = 0; s < 3; ++s) sum += rule.w[s] * work_[2 * je.interval + s].f(je.output);
      values[e] = -sum / N_;
      continue;
    }
    double v = je.lin;
    if (je.w != 0.0) v -= h * je.w * rateDerivative(work_[je.sample], je.output, je.local);
    values[e] = v;
  }
}

void HermiteSimpson::hessianValues(const double* z, double sigma, const double* lambda, double* values) const {
  const double T = z[indexT()];
  for (int j = 0; j < samples(); ++j) {
    SampleDerivatives& d = work_[j];
    sampleHessian(g_, stateAt(z, j), z[index(j, kU)], d);
    // c[i]: the multiplier-weighted coefficient of T * f_i(z_j) in lambda^T g.
    model::State<double> c = model::State<double>::Zero();
    const int k_first = j == 0 ? 0 : (j - 1) / 2, k_last = std::min(j / 2, N_ - 1);
    for (int k = k_first; k <= k_last; ++k) {
      const int s = j - 2 * k;
      for (int defect = 0; defect < 2; ++defect) {
        const double w = kRules[defect]->w[s];
        if (w == 0.0) continue;
        const double* lam = lambda + kDefectsPerInterval * k + kStateDim * defect;
        for (int i = 0; i < kStateDim; ++i) c(i) -= lam[i] * w / N_;
      }
    }
    double* out = values + hess_per_sample_ * j;
    Eigen::Matrix<double, kShapeDim, kShapeDim> H = Eigen::Matrix<double, kShapeDim, kShapeDim>::Zero();
    for (int i = 0; i < kPoseDim; ++i) H += c(i) * d.H[i];
    for (int r = 0; r < kShapeDim; ++r) {
      for (int cidx = 0; cidx <= r; ++cidx) *out++ = T * H(r, cidx);
    }
    const double q = quadratureWeight(j) / N_;
    const double omega = z[index(j, kOmega)];
    *out++ = sigma * T * q * 2.0 * kOmegaWeight;    // omega, omega
    *out++ = sigma * T / N_ * uCurvature(j);        // u, u
    // T row: d/dT of the gradient wrt shape (sum_i c_i J_i), omega and u (linear rates + objective).
    const Eigen::Matrix<double, 1, kShapeDim> gshape = c.head<kPoseDim>().transpose() * d.J;
    for (int r = 0; r < kShapeDim; ++r) *out++ = gshape(r);
    *out++ = c(kAlpha) + sigma * q * 2.0 * kOmegaWeight * omega;
    *out++ = c(kOmega) + sigma / N_ * uGradient(z, j);
  }
}

}  // namespace g2t::factory::ocp
