// Eq. (1): properties of the kinematics and Theorem 1 (symmetry) checked numerically with RK4.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include "g2t/model/equilibrium.hpp"
#include "g2t/model/integrate.hpp"
#include "g2t/model/kinematics.hpp"

using namespace g2t::model;

namespace {
const Geometry kPaper{};

// A smooth steering acceleration profile with a non-trivial shape.
// Scaled so that alpha stays well inside the steering limits over 12 m (checked in the test).
double profile(double t) { return 0.04 * std::sin(0.7 * t) + 0.03 * std::cos(1.9 * t + 0.4) - 0.02 * std::sin(0.13 * t * t); }
}  // namespace

TEST(Kinematics, StraightMotionWhenAligned) {
  Pose<double> p;
  p << 0, 0, 0.7, 0, 0;
  const Pose<double> d = poseRate<double>(kPaper, p, 0.0, 1.0);
  EXPECT_NEAR(d(kX3), std::cos(0.7), 1e-15);
  EXPECT_NEAR(d(kY3), std::sin(0.7), 1e-15);
  EXPECT_EQ(d(kTheta3), 0.0);
  EXPECT_EQ(d(kBeta3), 0.0);
  EXPECT_EQ(d(kBeta2), 0.0);
  const Pose<double> b = poseRate<double>(kPaper, p, 0.0, -1.0);
  EXPECT_NEAR(b(kX3), -std::cos(0.7), 1e-15);
}

TEST(Kinematics, DriftlessAndLinearInV) {
  Pose<double> p;
  p << 1, 2, 0.3, 0.2, -0.1;
  const Pose<double> f = poseRate<double>(kPaper, p, 0.15, 1.0);
  const Pose<double> b = poseRate<double>(kPaper, p, 0.15, -1.0);
  EXPECT_TRUE(((f + b).array().abs() < 1e-15).all());
}

TEST(Kinematics, AutoDiffMatchesFiniteDifferences) {
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 8, 1>>;
  State<double> x;
  x << 1, 2, 0.3, 0.2, -0.1, 0.12, 0.4;
  const double u = 2.0;
  State<AD> xa;
  for (int i = 0; i < 7; ++i) xa(i) = AD(x(i), 8, i);
  const AD ua(u, 8, 7);
  const State<AD> da = stateRate<AD>(kPaper, xa, ua, -1.0);
  for (int j = 0; j < 8; ++j) {
    State<double> xp = x, xm = x;
    double up = u, um = u;
    const double h = 1e-6;
    if (j < 7) {
      xp(j) += h;
      xm(j) -= h;
    } else {
      up += h;
      um -= h;
    }
    const State<double> fd = (stateRate<double>(kPaper, xp, up, -1.0) - stateRate<double>(kPaper, xm, um, -1.0)) / (2 * h);
    for (int i = 0; i < 7; ++i) EXPECT_NEAR(da(i).derivatives()(j), fd(i), 1e-7) << "d f" << i << " / d z" << j;
  }
}

TEST(Kinematics, SymmetryTheoremReturnsToStart) {
  // Theorem 1: integrate forward with u(t); from the end state apply v = -1 and u(T - t): back to the start.
  const double T = 12.0;
  const Equilibrium e = equilibrium(kPaper, 0.1);
  State<double> x0;
  x0 << 3.0, -1.0, 0.4, e.beta3e, e.beta2e, 0.1, -0.02;
  const double h = 1e-3;
  double max_alpha = 0.0, max_beta = 0.0;
  const State<double> x1 = integrate(kPaper, x0, T, +1.0, profile, h, 1, [&](double, const State<double>& x) {
    max_alpha = std::max(max_alpha, std::abs(x(kAlpha)));
    max_beta = std::max({max_beta, std::abs(x(kBeta3)), std::abs(x(kBeta2))});
  });
  EXPECT_LT(max_alpha, 0.8 * M_PI / 4);  // a physically meaningful trajectory
  EXPECT_LT(max_beta, M_PI / 2);
  EXPECT_GT(max_alpha, 0.2);             // that really steers
  // Under time reversal the steering rate omega changes sign (d alpha / dt reverses), u does not.
  State<double> x1r = x1;
  x1r(kOmega) = -x1(kOmega);
  const State<double> back = integrate(kPaper, x1r, T, -1.0, [&](double t) { return profile(T - t); }, h);
  EXPECT_GT((x1 - x0).head<5>().norm(), 1.0);  // the test moved the rig
  for (int i = 0; i < kAlpha + 1; ++i) EXPECT_NEAR(back(i), x0(i), 1e-6) << "state " << i;
  EXPECT_NEAR(-back(kOmega), x0(kOmega), 1e-6);
}

TEST(Kinematics, BackwardMotionIsUnstableForwardIsNot) {
  // A small beta3 perturbation grows when reversing with straight steering and decays when driving forward.
  State<double> x0;
  x0 << 0, 0, 0, 0.01, 0, 0, 0;
  const auto zero = [](double) { return 0.0; };
  const State<double> fwd = integrate(kPaper, x0, 30.0, +1.0, zero, 1e-2);
  const State<double> bwd = integrate(kPaper, x0, 10.0, -1.0, zero, 1e-2);
  EXPECT_LT(std::abs(fwd(kBeta3)), 0.01);
  EXPECT_GT(std::abs(bwd(kBeta3)), 0.01);
}

TEST(Kinematics, IntegrateFollowsTheAnalyticEquilibriumCircle) {
  // model::integrate against a closed-form solution: in the circular equilibrium of eq. (3) the rig turns
  // rigidly about one centre at angular rate v / R1 (the truck's rear axle drives at |v| = 1 on radius R1),
  // so after truck travel T the trailer axle is the start rotated about the centre (at R3, to the left
  // of the trailer for alpha_e > 0) by T / R1, and beta3, beta2, alpha stay put.
  for (double a : {-0.3, 0.1, 0.2115}) {
    for (double v : {1.0, -1.0}) {
      const Equilibrium e = equilibrium(kPaper, a);
      State<double> x0 = State<double>::Zero();
      x0(kX3) = 3.0;
      x0(kY3) = -2.0;
      x0(kTheta3) = 0.4;
      x0(kBeta3) = e.beta3e;
      x0(kBeta2) = e.beta2e;
      x0(kAlpha) = a;
      const double T = 25.0, s = a > 0 ? 1.0 : -1.0;
      const double cx = x0(kX3) - s * e.R3 * std::sin(x0(kTheta3)), cy = x0(kY3) + s * e.R3 * std::cos(x0(kTheta3));
      const double turn = s * v * T / e.R1;
      const double th = x0(kTheta3) + turn;
      const State<double> x = integrate(kPaper, x0, T, v, [](double) { return 0.0; }, 1e-2);
      EXPECT_NEAR(x(kTheta3), th, 1e-9) << "alpha_e " << a << ", v " << v;
      EXPECT_NEAR(x(kX3), cx + s * e.R3 * std::sin(th), 1e-8) << "alpha_e " << a << ", v " << v;
      EXPECT_NEAR(x(kY3), cy - s * e.R3 * std::cos(th), 1e-8) << "alpha_e " << a << ", v " << v;
      EXPECT_NEAR(x(kBeta3), e.beta3e, 1e-9);
      EXPECT_NEAR(x(kBeta2), e.beta2e, 1e-9);
      EXPECT_EQ(x(kAlpha), a);
    }
  }
}
