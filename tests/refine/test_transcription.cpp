// The refinement NLP's derivatives against central finite differences, and the Hermite-Simpson
// transcription against the model on a constant-steering arc.
#include <gtest/gtest.h>

#include <random>

#include "g2t/model/equilibrium.hpp"
#include "transcription.hpp"

namespace {
using namespace g2t;
using refine::detail::CornerRow;
using refine::detail::OcpData;
using refine::detail::Transcription;
using Eigen::VectorXd;

OcpData smallProblem() {
  OcpData d;
  d.segments = {{3, 1.0, 1.0, 0.2, 2.0}, {2, -1.0, 1.5, 0.2, 2.0}};
  d.start = {0, 0, 0, 0, 0, 0, 0};
  d.goal = {3, 0.5, 0.1, 0, 0, 0, 0};
  d.alpha_bound.assign(2 * 5 + 1, 0.6);
  d.w_omega = 1.0;
  d.w_u = 0.1;
  d.corners.push_back({3, 0, 1, 0, 1.0, 2.0, 0.3, -20.0, 20.0});
  d.corners.push_back({4, 2, 2, 1, -1.0, 0.5, -0.7, -20.0, 20.0});
  d.corners.push_back({4, 1, 3, 0, 0.0, 0.0, 1.2, -20.0, 20.0});
  return d;
}

VectorXd randomPoint(const Transcription& t, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-0.4, 0.4);
  VectorXd x(t.structure().n);
  for (int i = 0; i < x.size(); ++i) x[i] = U(rng);
  for (int j = 0; j < 2; ++j) x[t.hOffset(j)] = 0.8 + U(rng);
  return x;
}

TEST(RefineTranscription, JacobianMatchesFiniteDifferences) {
  Transcription t(smallProblem());
  const VectorXd x = randomPoint(t, 1);
  VectorXd c;
  std::vector<double> jac(t.structure().jac_row.size());
  t.constraints(x, c, &jac);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(t.structure().m, t.structure().n);
  for (std::size_t k = 0; k < jac.size(); ++k) J(t.structure().jac_row[k], t.structure().jac_col[k]) += jac[k];
  const double e = 1e-6;
  for (int i = 0; i < t.structure().n; ++i) {
    VectorXd xp = x, xm = x, cp, cm;
    xp[i] += e;
    xm[i] -= e;
    t.constraints(xp, cp, nullptr);
    t.constraints(xm, cm, nullptr);
    const VectorXd fd = (cp - cm) / (2 * e);
    EXPECT_LT((fd - J.col(i)).lpNorm<Eigen::Infinity>(), 1e-6) << "column " << i;
  }
}

TEST(RefineTranscription, HessianMatchesFiniteDifferencesOfTheLagrangianGradient) {
  Transcription t(smallProblem());
  const VectorXd x = randomPoint(t, 2);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  VectorXd y(t.structure().m);
  for (int i = 0; i < y.size(); ++i) y[i] = U(rng);
  auto gradL = [&](const VectorXd& z) {
    VectorXd g, c;
    std::vector<double> jac(t.structure().jac_row.size());
    t.objective(z, &g);
    t.constraints(z, c, &jac);
    for (std::size_t k = 0; k < jac.size(); ++k) g[t.structure().jac_col[k]] += jac[k] * y[t.structure().jac_row[k]];
    return g;
  };
  std::vector<double> hv(t.structure().hess_row.size());
  t.hessian(x, y, hv);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(t.structure().n, t.structure().n);
  for (std::size_t k = 0; k < hv.size(); ++k) {
    const int r = t.structure().hess_row[k], c = t.structure().hess_col[k];
    H(r, c) += hv[k];
    if (r != c) H(c, r) += hv[k];
  }
  const double e = 1e-6;
  for (int i = 0; i < t.structure().n; ++i) {
    VectorXd xp = x, xm = x;
    xp[i] += e;
    xm[i] -= e;
    const VectorXd fd = (gradL(xp) - gradL(xm)) / (2 * e);
    EXPECT_LT((fd - H.col(i)).lpNorm<Eigen::Infinity>(), 1e-5) << "column " << i;
  }
}

TEST(RefineTranscription, ObjectiveGradientMatchesFiniteDifferences) {
  Transcription t(smallProblem());
  const VectorXd x = randomPoint(t, 4);
  VectorXd g;
  t.objective(x, &g);
  const double e = 1e-6;
  for (int i = 0; i < t.structure().n; ++i) {
    VectorXd xp = x, xm = x;
    xp[i] += e;
    xm[i] -= e;
    EXPECT_NEAR((t.objective(xp, nullptr) - t.objective(xm, nullptr)) / (2 * e), g[i], 1e-6) << i;
  }
}

// objective(), constraints() and hessian() share per-point evaluations cached by x: whatever was evaluated
// before (another x, values only at the same x), each must return exactly what a fresh problem returns.
TEST(RefineTranscription, SharedPointEvaluationsNeverGoStale) {
  struct Eval {
    double f = 0.0;
    VectorXd g, c, cv;
    std::vector<double> jac, hess;
  };
  auto eval = [](Transcription& t, const VectorXd& x, const VectorXd& y, bool values_first) {
    Eval e;
    e.jac.resize(t.structure().jac_row.size());
    e.hess.resize(t.structure().hess_row.size());
    if (values_first) {  // as after a line search that accepted x
      t.objective(x, nullptr);
      t.constraints(x, e.cv, nullptr);
    }
    e.f = t.objective(x, &e.g);
    t.constraints(x, e.c, &e.jac);
    t.hessian(x, y, e.hess);
    t.constraints(x, e.cv, nullptr);
    return e;
  };
  Transcription used(smallProblem());
  const VectorXd x1 = randomPoint(used, 5), x2 = randomPoint(used, 6);
  VectorXd y = VectorXd::Constant(used.structure().m, 0.3);
  for (bool values_first : {false, true}) {
    for (const VectorXd* x : {&x1, &x2, &x1}) {
      Transcription fresh(smallProblem());
      const Eval a = eval(used, *x, y, values_first), b = eval(fresh, *x, y, false);
      EXPECT_EQ(a.f, b.f);
      EXPECT_EQ(a.g, b.g);
      EXPECT_EQ(a.c, b.c);
      EXPECT_EQ(a.cv, b.c);
      EXPECT_EQ(a.jac, b.jac);
      EXPECT_EQ(a.hess, b.hess);
    }
    y = -y;
  }
}

}  // namespace
