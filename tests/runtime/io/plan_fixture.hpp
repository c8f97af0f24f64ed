#pragma once
/// @file plan_fixture.hpp
/// A synthetic PlanReport for the writer tests: the paper rig driven with piecewise-constant steering
/// (forward, then backward) by integrating eq. (1), sampled every 0.1 m of truck travel. Not a planner
/// result, just a physically consistent path with both directions.

#include <cmath>
#include <utility>
#include <vector>

#include "g2t/io/plan_output.hpp"
#include "g2t/model/kinematics.hpp"

namespace g2t::io::test {

/// Appends `distance_m` of truck travel at steering `alpha` (rad) and direction `v` (+1/-1) to the path.
inline void drive(PlanReport& r, const model::VehicleParams& veh, double alpha, int v, double distance_m) {
  const double h = 0.1;
  PlanSample cur = r.path.back();
  for (double t = 0.0; t < distance_m - 1e-9; t += h) {
    model::Pose<double> p;
    p << cur.x3, cur.y3, cur.theta3, cur.beta3, cur.beta2;
    auto f = [&](const model::Pose<double>& q) { return model::poseRate<double>(veh.geometry, q, alpha, v); };
    const model::Pose<double> k1 = f(p), k2 = f(p + 0.5 * h * k1), k3 = f(p + 0.5 * h * k2), k4 = f(p + h * k3);
    const model::Pose<double> n = p + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    PlanSample s{n(0), n(1), n(2), n(3), n(4), alpha, v, cur.s + std::hypot(n(0) - cur.x3, n(1) - cur.y3)};
    r.path.push_back(s);
    cur = s;
  }
}

/// Starts at (x, y, heading) aligned, drives `legs` = {(alpha, direction, distance)} and fills the report.
inline PlanReport syntheticPlan(const model::VehicleParams& veh, double x, double y, double heading,
                                const std::vector<std::tuple<double, int, double>>& legs) {
  PlanReport r;
  r.status = "found";
  r.cost = 123.456;
  r.planning_time_ms = 76.5;
  r.expanded_states = 233;
  r.evaluated_edges = 4321;
  r.scenario = "synthetic";
  r.library = "paper_truck.h5";
  r.path.push_back(PlanSample{x, y, heading, 0.0, 0.0, 0.0, std::get<1>(legs.front()), 0.0});
  int id = 0;
  for (const auto& [alpha, dir, dist] : legs) {
    drive(r, veh, alpha, dir, dist);
    r.primitives.push_back({id++ * 7, dir});
  }
  r.start = {x, y, heading, 0.0, 0.0, 0.0, 0.0};
  const PlanSample& e = r.path.back();
  r.goal = {e.x3, e.y3, e.theta3, 0.0, 0.3, -0.2, 0.05};
  return r;
}

}  // namespace g2t::io::test
