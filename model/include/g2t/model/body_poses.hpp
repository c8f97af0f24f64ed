#pragma once
/// @file body_poses.hpp
/// World poses of the three bodies and their footprint rectangles from the generalized coordinates
/// p = (x3, y3, theta3, beta3, beta2). theta2 = theta3 + beta3 (dolly), theta1 = theta2 + beta2 (truck).
/// Points in metres in the world frame of p.

#include <array>
#include <cmath>

#include "g2t/model/kinematics.hpp"
#include "g2t/model/vehicle.hpp"

namespace g2t::model {

template <typename T> struct Point {
  T x{};
  T y{};
};

/// Axle and hitch positions and body headings for one configuration.
template <typename T> struct BodyPoses {
  T theta3{}, theta2{}, theta1{};  ///< trailer, dolly, truck headings, rad
  Point<T> trailer_axle;           ///< (x3, y3)
  Point<T> dolly_axle;             ///< L3 ahead of the trailer axle along theta3
  Point<T> hitch;                  ///< L2 ahead of the dolly axle along theta2
  Point<T> truck_rear_axle;        ///< M1 ahead of the hitch along theta1
  Point<T> truck_front_axle;       ///< L1 ahead of the truck's rear axle along theta1
};

template <typename T>
BodyPoses<T> bodyPoses(const Geometry& g, const T& x3, const T& y3, const T& theta3, const T& beta3, const T& beta2) {
  using std::cos;
  using std::sin;
  BodyPoses<T> b;
  b.theta3 = theta3;
  b.theta2 = theta3 + beta3;
  b.theta1 = b.theta2 + beta2;
  auto ahead = [](const Point<T>& o, const T& heading, double dist) {
    return Point<T>{o.x + dist * cos(heading), o.y + dist * sin(heading)};
  };
  b.trailer_axle = {x3, y3};
  b.dolly_axle = ahead(b.trailer_axle, b.theta3, g.L3);
  b.hitch = ahead(b.dolly_axle, b.theta2, g.L2);
  b.truck_rear_axle = ahead(b.hitch, b.theta1, g.M1);
  b.truck_front_axle = ahead(b.truck_rear_axle, b.theta1, g.L1);
  return b;
}

template <typename T>
BodyPoses<T> bodyPoses(const Geometry& g, const Pose<T>& p) {
  return bodyPoses<T>(g, p(kX3), p(kY3), p(kTheta3), p(kBeta3), p(kBeta2));
}

/// Corners of a body rectangle placed at `origin` with heading `heading`, counter-clockwise from the
/// rear-right corner.
inline std::array<Point<double>, 4> rectangleCorners(const BodyRect& r, const Point<double>& origin, double heading) {
  const double c = std::cos(heading), s = std::sin(heading), hw = 0.5 * r.width;
  auto at = [&](double bx, double by) { return Point<double>{origin.x + c * bx - s * by, origin.y + s * bx + c * by}; };
  return {at(r.x_min, -hw), at(r.x_max, -hw), at(r.x_max, hw), at(r.x_min, hw)};
}

/// The three footprint rectangles (trailer, dolly, truck) of one configuration, in the world frame.
struct FootprintPolygons {
  std::array<Point<double>, 4> trailer, dolly, truck;
};

inline FootprintPolygons footprintPolygons(const VehicleParams& v, const Pose<double>& p) {
  const BodyPoses<double> b = bodyPoses<double>(v.geometry, p);
  return {rectangleCorners(v.footprint.trailer, b.trailer_axle, b.theta3),
          rectangleCorners(v.footprint.dolly, b.dolly_axle, b.theta2),
          rectangleCorners(v.footprint.truck, b.truck_rear_axle, b.theta1)};
}

}  // namespace g2t::model
