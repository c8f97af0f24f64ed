// Eq. (3): at the equilibrium of alpha_e the angle rates of eq. (1) vanish; the inverse map R3 -> alpha_e.
#include <gtest/gtest.h>

#include "g2t/model/equilibrium.hpp"
#include "g2t/model/kinematics.hpp"

using namespace g2t::model;

namespace {
const Geometry kPaper{};  // L1 = 4.66, L2 = 3.75, L3 = 7.59, M1 = 0.8

Pose<double> equilibriumPose(const Equilibrium& e) {
  Pose<double> p;
  p << 1.0, -2.0, 0.3, e.beta3e, e.beta2e;
  return p;
}
}  // namespace

TEST(Equilibrium, AngleRatesVanishForBothSignsAndDirections) {
  for (double a : {-0.5, -0.4, -0.2115, -0.05, 0.0, 0.01, 0.1, 0.2115, 0.33, 0.5}) {
    const Equilibrium e = equilibrium(kPaper, a);
    for (double v : {1.0, -1.0}) {
      const Pose<double> d = poseRate<double>(kPaper, equilibriumPose(e), a, v);
      EXPECT_NEAR(d(kBeta3), 0.0, 1e-12) << "alpha_e = " << a << ", v = " << v;
      EXPECT_NEAR(d(kBeta2), 0.0, 1e-12) << "alpha_e = " << a << ", v = " << v;
    }
  }
}

TEST(Equilibrium, TrailerFollowsCircleOfRadiusR3) {
  // On the equilibrium the trailer axle moves on a circle: curvature theta3' / speed3 = 1 / R3.
  for (double a : {-0.3, 0.1, 0.2115}) {
    const Equilibrium e = equilibrium(kPaper, a);
    const Pose<double> d = poseRate<double>(kPaper, equilibriumPose(e), a, 1.0);
    const double speed = std::hypot(d(kX3), d(kY3));
    EXPECT_NEAR(std::abs(d(kTheta3)) / speed, 1.0 / e.R3, 1e-12);
    EXPECT_EQ(d(kTheta3) > 0, a > 0);  // positive steering turns left
  }
}

TEST(Equilibrium, PaperRadiusGivesPaperSteering) {
  const double a = steeringForTrailerRadius(kPaper, 20.0);
  EXPECT_NEAR(a, 0.21150, 5e-6);
  EXPECT_NEAR(equilibrium(kPaper, a).R3, 20.0, 1e-9);
  // The paper rounds to 0.2117, which gives R3 = 19.98 m.
  EXPECT_NEAR(equilibrium(kPaper, 0.2117).R3, 19.98, 5e-3);
}

TEST(Equilibrium, ExistsOnlyBelowTheLimit) {
  const double limit = maxEquilibriumSteering(kPaper);
  EXPECT_NEAR(limit, 0.5051, 5e-5);
  EXPECT_NO_THROW(equilibrium(kPaper, limit - 1e-6));
  EXPECT_NO_THROW(equilibrium(kPaper, -(limit - 1e-6)));
  for (double a : {limit, -limit, 0.6, -0.7}) {
    try {
      equilibrium(kPaper, a);
      FAIL() << "expected no equilibrium for " << a;
    } catch (const std::domain_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("alpha_e"), std::string::npos) << msg;
      EXPECT_NE(msg.find("0.505"), std::string::npos) << msg;  // names the limit
    }
  }
  EXPECT_THROW(steeringForTrailerRadius(kPaper, 0.0), std::domain_error);
  EXPECT_THROW(steeringForTrailerRadius(kPaper, -3.0), std::domain_error);
}

TEST(Equilibrium, ZeroSteeringIsStraight) {
  const Equilibrium e = equilibrium(kPaper, 0.0);
  EXPECT_EQ(e.beta3e, 0.0);
  EXPECT_EQ(e.beta2e, 0.0);
  EXPECT_TRUE(std::isinf(e.R3));
}
