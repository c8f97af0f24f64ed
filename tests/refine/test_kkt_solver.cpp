// The KKT factorisation (SuiteSparse LDL on a stored symbolic analysis) against dense linear algebra: solutions
// against a dense LU, the reported inertia against a dense eigen-decomposition, failures and bad input.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <limits>
#include <random>
#include <stdexcept>

#include "interior_point.hpp"
#include "kkt_solver.hpp"

namespace {
using g2t::refine::detail::KktSolver;
using g2t::refine::detail::InteriorPoint;
using g2t::refine::detail::IpmResult;
using g2t::refine::detail::NlpProblem;
using g2t::refine::detail::NlpStructure;
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Upper {
  std::vector<int> col_ptr, row_idx;
  std::vector<double> values;
};

/// The upper triangle of a dense symmetric matrix, entries with |a| > 0 or on the diagonal.
Upper upperOf(const MatrixXd& K) {
  Upper u;
  u.col_ptr.push_back(0);
  for (int c = 0; c < K.cols(); ++c) {
    for (int r = 0; r <= c; ++r) {
      if (K(r, c) != 0.0 || r == c) {
        u.row_idx.push_back(r);
        u.values.push_back(K(r, c));
      }
    }
    u.col_ptr.push_back(static_cast<int>(u.row_idx.size()));
  }
  return u;
}

/// [H J^T; J -dc I] with a sparse random H (shifted by `shift` on its diagonal) and J, structured like a
/// transcription's KKT matrix: chains of coupled variables and constraints on a few of them. The dual
/// regularisation is 1e-4, not the solver's 1e-9: without pivoting, a constraint row ordered before its
/// variables has the pivot -dc, and the element growth makes the error of the solve ~ eps / dc (1e-7 at
/// 1e-9 here, with every LDL^T without pivoting), which the interior point's iterative refinement removes.
MatrixXd kktMatrix(int n, int m, double shift, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1);
  MatrixXd K = MatrixXd::Zero(n + m, n + m);
  for (int i = 0; i < n; ++i) {
    K(i, i) = 3.0 + U(rng) + shift;
    if (i + 1 < n) K(i, i + 1) = K(i + 1, i) = U(rng);
    if (i + 5 < n && i % 3 == 0) K(i, i + 5) = K(i + 5, i) = U(rng);
  }
  for (int r = 0; r < m; ++r) {
    for (int e = 0; e < 3; ++e) {
      const int c = col(rng);
      K(n + r, c) = K(c, n + r) = U(rng);
    }
    K(n + r, n + r) = -1e-4;
  }
  return K;
}

int negativeEigenvalues(const MatrixXd& K) {
  const VectorXd ev = Eigen::SelfAdjointEigenSolver<MatrixXd>(K).eigenvalues();
  return static_cast<int>((ev.array() < 0.0).count());
}

TEST(RefineKktSolver, SolvesQuasiDefiniteSystemsAndCountsTheirNegativeEigenvalues) {
  const int n = 60, m = 25;
  const MatrixXd K = kktMatrix(n, m, 0.0, 7);
  const Upper u = upperOf(K);
  KktSolver s;
  s.setPattern(n + m, u.col_ptr, u.row_idx);
  int negative = -1;
  ASSERT_TRUE(s.factor(u.values, &negative));
  EXPECT_EQ(negative, m);
  EXPECT_EQ(negative, negativeEigenvalues(K));
  std::mt19937 rng(3);
  std::normal_distribution<double> N;
  VectorXd b(n + m), x;
  for (int i = 0; i < b.size(); ++i) b[i] = N(rng);
  s.solve(b, x);
  const VectorXd ref = K.fullPivLu().solve(b);
  EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + ref.lpNorm<Eigen::Infinity>()));
  EXPECT_LT((K * x - b).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(RefineKktSolver, RefactorisesNewValuesOnTheSamePatternWithTheInertiaOfEach) {
  const int n = 40, m = 12;
  KktSolver s;
  const Upper u0 = upperOf(kktMatrix(n, m, 0.0, 11));
  s.setPattern(n + m, u0.col_ptr, u0.row_idx);
  // Same pattern (same seed), the Hessian shifted so that some of its eigenvalues are negative.
  for (double shift : {0.0, -3.5, -2.5, 5.0}) {
    const MatrixXd K = kktMatrix(n, m, shift, 11);
    const Upper u = upperOf(K);
    ASSERT_EQ(u.row_idx, u0.row_idx);
    int negative = -1;
    ASSERT_TRUE(s.factor(u.values, &negative)) << "shift " << shift;
    EXPECT_EQ(negative, negativeEigenvalues(K)) << "shift " << shift;
    VectorXd b = VectorXd::LinSpaced(n + m, -1.0, 2.0), x;
    s.solve(b, x);
    EXPECT_LT((K * x - b).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.lpNorm<Eigen::Infinity>())) << "shift " << shift;
  }
}

TEST(RefineKktSolver, AStashedFactorisationSurvivesATrialAndIsRestored) {
  const int n = 30, m = 10;
  const MatrixXd A = kktMatrix(n, m, 0.0, 21), B = kktMatrix(n, m, -3.0, 21);  // same pattern, B indefinite
  const Upper ua = upperOf(A), ub = upperOf(B);
  ASSERT_EQ(ua.row_idx, ub.row_idx);
  KktSolver s;
  s.setPattern(n + m, ua.col_ptr, ua.row_idx);
  EXPECT_THROW(s.restore(), std::logic_error);  // nothing stashed
  const VectorXd b = VectorXd::LinSpaced(n + m, 1.0, -1.0);
  int negative = -1;
  ASSERT_TRUE(s.factor(ua.values, &negative));
  s.stash();
  ASSERT_TRUE(s.factor(ub.values, &negative));  // the trial, in the second store
  EXPECT_EQ(negative, negativeEigenvalues(B));
  VectorXd x;
  s.solve(b, x);
  EXPECT_LT((B * x - b).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.lpNorm<Eigen::Infinity>()));
  s.restore();  // back to A without re-factorising
  s.solve(b, x);
  EXPECT_LT((A * x - b).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.lpNorm<Eigen::Infinity>()));
  EXPECT_THROW(s.restore(), std::logic_error);  // restore() consumes the stash
  // A trial kept instead: stash A, factor B, stash B; the next factorisation overwrites A's store only.
  s.stash();
  ASSERT_TRUE(s.factor(ub.values, &negative));
  s.stash();
  ASSERT_TRUE(s.factor(ua.values, &negative));
  s.restore();
  s.solve(b, x);
  EXPECT_LT((B * x - b).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.lpNorm<Eigen::Infinity>()));
}

TEST(RefineKktSolver, ValuesAssembledInPlaceFactorAndGiveTheDenseResidual) {
  const int n = 35, m = 12;
  const MatrixXd K = kktMatrix(n, m, -1.0, 17);
  const Upper u = upperOf(K);
  KktSolver s;
  s.setPattern(n + m, u.col_ptr, u.row_idx);
  // Assembled through the slots, in two halves that sum to each value (as a Hessian plus a diagonal).
  std::vector<double>& v = s.values();
  std::fill(v.begin(), v.end(), 0.0);
  for (std::size_t k = 0; k < u.values.size(); ++k) v[s.slot(static_cast<int>(k))] += 0.25 * u.values[k];
  for (std::size_t k = 0; k < u.values.size(); ++k) v[s.slot(static_cast<int>(k))] += 0.75 * u.values[k];
  int negative = -1;
  ASSERT_TRUE(s.factor(&negative));
  EXPECT_EQ(negative, negativeEigenvalues(K));
  const VectorXd b = VectorXd::LinSpaced(n + m, -2.0, 1.0);
  VectorXd x, r;
  s.solve(b, x);
  EXPECT_LT((K * x - b).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x.lpNorm<Eigen::Infinity>()));
  const VectorXd z = VectorXd::LinSpaced(n + m, 3.0, -1.0);  // any vector: r = b - K z
  s.residual(b, z, r);
  EXPECT_LT((r - (b - K * z)).lpNorm<Eigen::Infinity>(), 1e-12 * (1.0 + r.lpNorm<Eigen::Infinity>()));
  EXPECT_THROW(s.residual(b, VectorXd::Ones(3), r), std::invalid_argument);
}

TEST(RefineKktSolver, DenseBorderVariablesAreOrderedAndSolvedCorrectly) {
  // Two border variables coupled to 260 primal variables each (more than AMD's dense threshold
  // max(16, 10 sqrt(n)) = 228 here), like the step lengths of two long segments: AMD orders them last and
  // the solver moves each to right after its last neighbour; solution and inertia must not change.
  const int n = 420, m = 100;
  MatrixXd K = kktMatrix(n, m, -0.5, 29);
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(-0.3, 0.3);
  const int b1 = n - 2, b2 = n - 1;
  for (int i = 0; i < 260; ++i) K(i, b1) = K(b1, i) = U(rng);
  for (int i = n - 262; i < n - 2; ++i) K(i, b2) = K(b2, i) = U(rng);
  K(b1, b1) = K(b2, b2) = 50.0;
  const Upper u = upperOf(K);
  KktSolver s;
  s.setPattern(n + m, u.col_ptr, u.row_idx);
  int negative = -1;
  ASSERT_TRUE(s.factor(u.values, &negative));
  EXPECT_EQ(negative, negativeEigenvalues(K));
  const VectorXd b = VectorXd::LinSpaced(n + m, -1.0, 1.0);
  VectorXd x;
  s.solve(b, x);
  const VectorXd ref = K.fullPivLu().solve(b);
  EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-8 * (1.0 + ref.lpNorm<Eigen::Infinity>()));
}

TEST(RefineKktSolver, AZeroPivotFailsTheFactorisation) {
  MatrixXd K = kktMatrix(10, 3, 0.0, 5);
  K.row(4).setZero();
  K.col(4).setZero();
  const Upper u = upperOf(K);
  KktSolver s;
  s.setPattern(13, u.col_ptr, u.row_idx);
  int negative = -1;
  EXPECT_FALSE(s.factor(u.values, &negative));
}

TEST(RefineKktSolver, ANonFinitePivotFailsTheFactorisation) {
  const MatrixXd K = kktMatrix(10, 3, 0.0, 5);
  Upper u = upperOf(K);
  KktSolver s;
  s.setPattern(13, u.col_ptr, u.row_idx);
  int negative = -1;
  ASSERT_TRUE(s.factor(u.values, &negative));
  u.values[u.col_ptr[6] + 1] = std::numeric_limits<double>::quiet_NaN();  // an entry of column 6
  EXPECT_FALSE(s.factor(u.values, &negative));
  u.values[u.col_ptr[6] + 1] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(s.factor(u.values, &negative));
}

TEST(RefineKktSolver, MalformedPatternsAreRefused) {
  KktSolver s;
  EXPECT_THROW(s.setPattern(2, {0, 1, 3}, {0, 2, 1}), std::invalid_argument);  // row 2 outside the upper triangle
  EXPECT_THROW(s.setPattern(2, {0, 1, 3}, {0, 1, 0}), std::invalid_argument);  // unsorted rows
  EXPECT_THROW(s.setPattern(2, {0, 1}, {0}), std::invalid_argument);           // too few column pointers
  s.setPattern(2, {0, 1, 3}, {0, 0, 1});
  int negative = -1;
  EXPECT_THROW(s.factor({1.0, 2.0}, &negative), std::invalid_argument);  // 2 values for 3 entries
  ASSERT_TRUE(s.factor({4.0, 1.0, -2.0}, &negative));
  EXPECT_EQ(negative, 1);
  VectorXd x;
  EXPECT_THROW(s.solve(VectorXd::Ones(3), x), std::invalid_argument);  // right-hand side of the wrong size
}

/// A small nonconvex problem whose Hessian is indefinite at the start, so that the interior point needs
/// an inertia correction in its first iteration: min sum_i (x_i^4 / 2 - w x_i^2) + x_0 x_1
/// s.t. x_0 + x_1 + x_2 = 1, x_0 x_2 = 0.1, -2 <= x <= 2.
class Quartic : public NlpProblem {
 public:
  explicit Quartic(double w) : w_(w) {
    s_.n = 3;
    s_.m = 2;
    s_.jac_row = {0, 0, 0, 1, 1};
    s_.jac_col = {0, 1, 2, 0, 2};
    s_.hess_row = {0, 1, 2, 0, 0};
    s_.hess_col = {0, 1, 2, 1, 2};
    s_.xl = VectorXd::Constant(3, -2.0);
    s_.xu = VectorXd::Constant(3, 2.0);
  }
  const NlpStructure& structure() const override { return s_; }
  double objective(const VectorXd& x, VectorXd* grad) override {
    if (grad) {
      *grad = (2.0 * x.array().cube() - 2.0 * w_ * x.array()).matrix();
      (*grad)[0] += x[1];
      (*grad)[1] += x[0];
    }
    return (0.5 * x.array().pow(4) - w_ * x.array().square()).sum() + x[0] * x[1];
  }
  void constraints(const VectorXd& x, VectorXd& c, std::vector<double>* jac) override {
    c.resize(2);
    c << x.sum() - 1.0, x[0] * x[2] - 0.1;
    if (jac) *jac = {1.0, 1.0, 1.0, x[2], x[0]};
  }
  void hessian(const VectorXd& x, const VectorXd& y, std::vector<double>& v) override {
    v = {6.0 * x[0] * x[0] - 2.0 * w_, 6.0 * x[1] * x[1] - 2.0 * w_, 6.0 * x[2] * x[2] - 2.0 * w_, 1.0, y[1]};
  }

 private:
  double w_;
  NlpStructure s_;
};

TEST(RefineInteriorPoint, TheRememberedRegularisationRungChangesNoResult) {
  // The workspace remembers the inertia-correction rung its first iteration needed and starts the next
  // solve's search there; the search goes down while the rung below works, so a solve must give the
  // same iterates (bit for bit) in a fresh workspace and after other solves that needed other rungs.
  const VectorXd x0 = (VectorXd(3) << 0.1, 0.2, 0.3).finished();
  for (double w : {0.05, 3.0, 300.0}) {
    Quartic p(w);
    InteriorPoint fresh;
    const IpmResult ref = fresh.solve(p, x0);
    for (double other : {0.05, 3.0, 300.0}) {
      InteriorPoint used;
      Quartic q(other);
      used.solve(q, x0);  // sets the remembered rung
      const IpmResult r = used.solve(p, x0);
      EXPECT_EQ(r.iterations, ref.iterations) << "w " << w << " after " << other;
      EXPECT_EQ(r.status, ref.status) << "w " << w << " after " << other;
      EXPECT_TRUE(r.x == ref.x) << "w " << w << " after " << other;
      EXPECT_TRUE(r.y == ref.y) << "w " << w << " after " << other;
    }
  }
}

}  // namespace
