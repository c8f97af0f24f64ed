// Body poses from (x3, y3, theta3, beta3, beta2), hand-computed cases.
#include <gtest/gtest.h>

#include "g2t/model/body_poses.hpp"

using namespace g2t::model;

namespace {
const Geometry kPaper{};
void expectPoint(const Point<double>& p, double x, double y) {
  EXPECT_NEAR(p.x, x, 1e-12);
  EXPECT_NEAR(p.y, y, 1e-12);
}
}  // namespace

TEST(BodyPoses, StraightAlongX) {
  const auto b = bodyPoses<double>(kPaper, 1.0, 2.0, 0.0, 0.0, 0.0);
  expectPoint(b.trailer_axle, 1.0, 2.0);
  expectPoint(b.dolly_axle, 1.0 + 7.59, 2.0);
  expectPoint(b.hitch, 1.0 + 7.59 + 3.75, 2.0);
  expectPoint(b.truck_rear_axle, 1.0 + 7.59 + 3.75 + 0.8, 2.0);
  expectPoint(b.truck_front_axle, 1.0 + 7.59 + 3.75 + 0.8 + 4.66, 2.0);
}

TEST(BodyPoses, StraightAlongY) {
  const auto b = bodyPoses<double>(kPaper, 0.0, 0.0, M_PI / 2, 0.0, 0.0);
  expectPoint(b.truck_front_axle, 0.0, 7.59 + 3.75 + 0.8 + 4.66);
}

TEST(BodyPoses, RightAngleInBeta2) {
  // Trailer and dolly along +x, truck turned 90 degrees left at the hitch.
  const auto b = bodyPoses<double>(kPaper, 0.0, 0.0, 0.0, 0.0, M_PI / 2);
  EXPECT_NEAR(b.theta2, 0.0, 1e-15);
  EXPECT_NEAR(b.theta1, M_PI / 2, 1e-15);
  expectPoint(b.hitch, 7.59 + 3.75, 0.0);
  expectPoint(b.truck_rear_axle, 7.59 + 3.75, 0.8);
  expectPoint(b.truck_front_axle, 7.59 + 3.75, 0.8 + 4.66);
}

TEST(BodyPoses, Beta3RotatesDollyAndTruck) {
  const auto b = bodyPoses<double>(kPaper, 0.0, 0.0, 0.0, -M_PI / 2, 0.0);
  expectPoint(b.dolly_axle, 7.59, 0.0);
  expectPoint(b.hitch, 7.59, -3.75);
  EXPECT_NEAR(b.theta1, -M_PI / 2, 1e-15);
}

TEST(BodyPoses, FootprintRectangles) {
  VehicleParams v;
  Pose<double> p;
  p << 0, 0, 0, 0, 0;
  const auto f = footprintPolygons(v, p);
  // Trailer: from 1.5 m behind its axle to 1.0 m beyond the dolly axle, 2.6 m wide.
  expectPoint(f.trailer[0], -1.5, -1.3);
  expectPoint(f.trailer[2], 7.59 + 1.0, 1.3);
  // Dolly: 2 m square on its axle.
  expectPoint(f.dolly[0], 7.59 - 1.0, -1.0);
  expectPoint(f.dolly[2], 7.59 + 1.0, 1.0);
  // Truck: from 1.0 m behind its rear axle to 1.5 m ahead of its front axle.
  const double rear = 7.59 + 3.75 + 0.8;
  expectPoint(f.truck[0], rear - 1.0, -1.3);
  expectPoint(f.truck[2], rear + 4.66 + 1.5, 1.3);
}
