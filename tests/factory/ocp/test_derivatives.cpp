// Exact derivatives of the transcription: central finite differences of our own functions, and Ipopt's
// second-order derivative checker through OcpOptions::derivative_test.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "g2t/factory/ocp/initial_guess.hpp"
#include "g2t/factory/ocp/ipopt_problem.hpp"
#include "g2t/factory/ocp/transcription.hpp"
#include "g2t/factory/ocp/end_states.hpp"
#include "g2t/factory/ocp/ocp.hpp"
#include "ocp_fixtures.hpp"

using namespace g2t;
using namespace g2t::factory::ocp;

using namespace g2t::factory::ocp::testing;

namespace {

constexpr int kN = 6;  // small: dense finite differences over all variables

/// A non-trivial point: the curvature guess of a transition to a turning equilibrium, randomly perturbed.
std::vector<double> testPoint(const HermiteSimpson& nlp) {
  OcpSpec spec;
  spec.x0 = eqState(0, 0, 0, 0);
  spec.xf = eqState(18, 4, M_PI / 8, 0.2115);
  std::vector<double> z = initialGuess(nlp, spec, OcpOptions{}, GuessSettings{});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-0.1, 0.1);
  for (double& v : z) v += d(rng);
  return z;
}

double relErr(double a, double b) { return std::abs(a - b) / std::max(1.0, std::abs(b)); }

/// Dense matrix from triplets (lower triangle mirrored when symmetric).
Eigen::MatrixXd dense(const SparsityPattern& p, const std::vector<double>& v, int rows, int cols, bool symmetric) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(rows, cols);
  for (int e = 0; e < p.nnz(); ++e) {
    m(p.rows[e], p.cols[e]) += v[e];
    if (symmetric && p.rows[e] != p.cols[e]) m(p.cols[e], p.rows[e]) += v[e];
  }
  return m;
}

}  // namespace

TEST(OcpDerivatives, GradientMatchesCentralDifferences) {
  const HermiteSimpson nlp(model::Geometry{}, kN, 0.3);
  std::vector<double> z = testPoint(nlp), grad(nlp.numVariables());
  nlp.objectiveGradient(z.data(), grad.data());
  const double eps = 1e-6;
  for (int v = 0; v < nlp.numVariables(); ++v) {
    std::vector<double> zp = z, zm = z;
    zp[v] += eps;
    zm[v] -= eps;
    const double fd = (nlp.objective(zp.data()) - nlp.objective(zm.data())) / (2 * eps);
    EXPECT_LT(relErr(grad[v], fd), 1e-7) << "variable " << v;
  }
}

TEST(OcpDerivatives, JacobianMatchesCentralDifferencesAndPatternIsComplete) {
  const HermiteSimpson nlp(model::Geometry{}, kN, 0.0);
  const int n = nlp.numVariables(), m = nlp.numConstraints();
  std::vector<double> z = testPoint(nlp), values(nlp.jacobianPattern().nnz());
  nlp.jacobianValues(z.data(), values.data());
  const Eigen::MatrixXd J = dense(nlp.jacobianPattern(), values, m, n, false);
  const double eps = 1e-6;
  std::vector<double> gp(m), gm(m);
  for (int v = 0; v < n; ++v) {
    std::vector<double> zp = z, zm = z;
    zp[v] += eps;
    zm[v] -= eps;
    nlp.constraints(zp.data(), gp.data());
    nlp.constraints(zm.data(), gm.data());
    for (int r = 0; r < m; ++r) {
      const double fd = (gp[r] - gm[r]) / (2 * eps);
      ASSERT_LT(relErr(J(r, v), fd), 1e-7) << "row " << r << " col " << v;  // also catches missing entries
    }
  }
}

TEST(OcpDerivatives, LagrangianHessianMatchesCentralDifferencesOfGradients) {
  const HermiteSimpson nlp(model::Geometry{}, kN, 0.3);
  const int n = nlp.numVariables(), m = nlp.numConstraints();
  std::vector<double> z = testPoint(nlp);
  std::vector<double> lambda(m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-2.0, 2.0);
  for (double& l : lambda) l = d(rng);
  const double sigma = 0.7;
  for (const auto& p : {nlp.hessianPattern()}) {
    for (int e = 0; e < p.nnz(); ++e) ASSERT_GE(p.rows[e], p.cols[e]) << "entry " << e << " not in the lower triangle";
  }
  std::vector<double> hv(nlp.hessianPattern().nnz());
  nlp.hessianValues(z.data(), sigma, lambda.data(), hv.data());
  const Eigen::MatrixXd H = dense(nlp.hessianPattern(), hv, n, n, true);
  // Gradient of the Lagrangian: sigma grad f + J^T lambda.
  auto lagrangianGradient = [&](const std::vector<double>& x) {
    std::vector<double> g(n), jv(nlp.jacobianPattern().nnz());
    nlp.objectiveGradient(x.data(), g.data());
    nlp.jacobianValues(x.data(), jv.data());
    Eigen::VectorXd out = sigma * Eigen::Map<Eigen::VectorXd>(g.data(), n);
    const SparsityPattern& p = nlp.jacobianPattern();
    for (int e = 0; e < p.nnz(); ++e) out(p.cols[e]) += lambda[p.rows[e]] * jv[e];
    return out;
  };
  const double eps = 1e-6;
  for (int v = 0; v < n; ++v) {
    std::vector<double> zp = z, zm = z;
    zp[v] += eps;
    zm[v] -= eps;
    const Eigen::VectorXd fd = (lagrangianGradient(zp) - lagrangianGradient(zm)) / (2 * eps);
    for (int r = 0; r < n; ++r) ASSERT_LT(relErr(H(r, v), fd(r)), 1e-6) << "H(" << r << ", " << v << ")";
  }
}

TEST(OcpDerivatives, IpoptSecondOrderCheckerFindsNoErrors) {
  OcpOptions o;
  o.intervals = kN;  // Ipopt checks each constraint's Hessian separately: cost ~ n m Jacobian evaluations
  o.derivative_test = true;
  o.derivative_test_tol = 1e-5;
  o.max_iter = 3;  // the checker runs before the first iteration
  const OcpResult r = solve(leftTurn90(), o);
  EXPECT_EQ(r.derivative_errors, 0) << "largest relative error " << r.max_derivative_error;
  EXPECT_LT(r.max_derivative_error, 1e-5);
}

TEST(OcpDerivatives, CheckerJournalReadsFlaggedEntries) {
  // The journal is what makes the test above able to fail: feed it lines in Ipopt 3.11's format.
  Ipopt::SmartPtr<CheckerJournal> j = new CheckerJournal();
  Ipopt::Journal& base = *j;
  base.Print(Ipopt::J_NLP, Ipopt::J_WARNING, "Starting derivative checker for second derivatives.\n\n");
  base.Print(Ipopt::J_NLP, Ipopt::J_WARNING,
             "*             obj_hess[    3,    3] =  2.0e+00 v  ~  2.5e+00  [ 2.000e-01]\n");
  base.Print(Ipopt::J_NLP, Ipopt::J_WARNING, "* jac_g [   13,    7] = -9.8e-02 v  ~ -9.9e-02  [ 1.479e-02]\n");
  base.Print(Ipopt::J_NLP, Ipopt::J_WARNING, "\nDerivative checker detected 2 error(s).\n\n");
  EXPECT_EQ(j->flagged(), 2);
  EXPECT_EQ(j->reportedErrors(), 2);
  EXPECT_TRUE(j->sawSummary());
  EXPECT_DOUBLE_EQ(j->maxRelativeError(), 0.2);
}
