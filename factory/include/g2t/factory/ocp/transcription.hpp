#pragma once
/// @file transcription.hpp
/// Separated Hermite-Simpson transcription of eq. (4) as a plain sparse NLP (no Ipopt types), so that it can
/// be checked against finite differences independently of the solver.
///
/// Variables z (n = 8 (2N+1) + 1): for each sample j = 0..2N (knot k is j = 2k, the midpoint of interval k
/// is j = 2k+1) the state x_j (7, model::StateIndex order) then u_j, at z[8j .. 8j+7]; T last.
/// Constraints (m = 14 N), interval k with samples a = 2k, m = 2k+1, b = 2k+2 and h = T / N:
///   rows 14k + i      (Simpson):  x_b - x_a - h/6 (f_a + 4 f_m + f_b) = 0
///   rows 14k + 7 + i  (Hermite):  x_m - (x_a + x_b)/2 - h/8 (f_a - f_b) = 0
/// Objective: sum_k h/6 (l_a + 4 l_m + l_b) + time_weight T with l = 10 omega^2 + u^2 (Simpson quadrature).
/// Boundary conditions and path bounds are variable bounds (x_0 = x0 and x_2N = xf are fixed variables).

#include <vector>

#include "g2t/factory/ocp/sample_dynamics.hpp"
#include "g2t/model/kinematics.hpp"
#include "g2t/model/vehicle.hpp"

namespace g2t::factory::ocp {

constexpr int kVarsPerSample = model::kStateDim + 1;  ///< x (7) then u
constexpr int kDefectsPerInterval = 2 * model::kStateDim;
constexpr double kOmegaWeight = 10.0;  ///< eq. (4): f0 = 10 omega^2 + u^2

/// A sparse matrix pattern in triplet form (0-based).
struct SparsityPattern {
  std::vector<int> rows, cols;
  int nnz() const { return static_cast<int>(rows.size()); }
};

class HermiteSimpson {
 public:
  HermiteSimpson(const model::Geometry& geometry, int intervals, double time_weight);

  int intervals() const { return N_; }
  int samples() const { return 2 * N_ + 1; }
  int numVariables() const { return kVarsPerSample * samples() + 1; }
  int numConstraints() const { return kDefectsPerInterval * N_; }
  int indexT() const { return numVariables() - 1; }
  static int index(int sample, int var) { return kVarsPerSample * sample + var; }

  double objective(const double* z) const;
  void objectiveGradient(const double* z, double* grad) const;
  void constraints(const double* z, double* g) const;

  const SparsityPattern& jacobianPattern() const { return jac_; }
  void jacobianValues(const double* z, double* values) const;

  /// Lower triangle (row >= col) of the Lagrangian Hessian sigma * f + sum lambda_i g_i.
  const SparsityPattern& hessianPattern() const { return hess_; }
  void hessianValues(const double* z, double sigma, const double* lambda, double* values) const;

 private:
  /// One Jacobian entry d g_row / d z_col, row = defect of output i of interval k. For a sample entry the
  /// value is lin - h * w * d f_i / d z_local(sample) (lin = 0 unless local == i, w = 0 unless f_i depends
  /// on z_local).
  struct JacEntry {
    int sample;  ///< -1 for the T column
    int local;   ///< variable within the sample
    int output;  ///< i
    int interval;
    double lin;  ///< linear coefficient of this variable in the defect
    double w;    ///< coefficient of -h f_i(sample), or 0 when f_i does not depend on this variable
    int defect;  ///< 0 Simpson, 1 Hermite (for the T column)
  };

  void buildJacobian();
  void buildHessian();
  /// Simpson weight of sample j in the omega^2 quadrature, times N / T (i.e. 1/6, 2/6 or 4/6).
  double quadratureWeight(int j) const;
  /// d/du_j and d^2/du_j^2 of sum_k (quadrature of u^2 on interval k) / h.
  double uGradient(const double* z, int j) const;
  double uCurvature(int j) const;

  model::Geometry g_;
  int N_;
  double time_weight_;
  SparsityPattern jac_, hess_;
  std::vector<JacEntry> jac_entries_;
  int hess_per_sample_ = 0;
  mutable std::vector<SampleDerivatives> work_;  // per-sample scratch, sized once
};

}  // namespace g2t::factory::ocp
