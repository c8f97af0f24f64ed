#pragma once
// Independent checks of a refined plan, written from the paper's equations and the map semantics, not
// from the refine component's code: an RK4 re-simulation of eq. (1) + the steering chain driven by the
// plan's own steering profile, and a footprint test that samples every body rectangle densely; and
// expectValidRefinedPlan, the one set of checks every refined plan in the tests must pass.
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "g2t/model/equilibrium.hpp"

#include "g2t/model/vehicle.hpp"
#include "g2t/refine/refiner.hpp"
#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::refine::testing {

using X = std::array<double, 7>;  // x3, y3, theta3, beta3, beta2, alpha, omega

/// Refinement options without a wall-clock budget (max_time_s = +inf): a test's outcome depends only on its
/// inputs, never on the machine's load (sanitizers, CI). Tests of the budget itself set it explicitly.
inline RefineOptions untimed(RefineOptions o = {}) {
  o.max_time_s = std::numeric_limits<double>::infinity();
  return o;
}

/// Eq. (1a-e) of Ljungqvist et al. with alpha' = omega, omega' = u.
inline X paperRates(const model::Geometry& g, const X& x, double u, double v) {
  const double th = x[2], b3 = x[3], b2 = x[4], a = x[5];
  const double k = 1.0 + g.M1 / g.L1 * std::tan(b2) * std::tan(a);
  X d;
  d[0] = v * std::cos(b3) * std::cos(b2) * k * std::cos(th);
  d[1] = v * std::cos(b3) * std::cos(b2) * k * std::sin(th);
  d[2] = v * std::sin(b3) * std::cos(b2) / g.L3 * k;
  d[3] = v * std::cos(b2) * ((std::tan(b2) - g.M1 / g.L1 * std::tan(a)) / g.L2 - std::sin(b3) / g.L3 * k);
  d[4] = v * (std::tan(a) / g.L1 - std::sin(b2) / g.L2 + g.M1 / (g.L1 * g.L2) * std::cos(b2) * std::tan(a));
  d[5] = x[6];
  d[6] = u;
  return d;
}

struct Trace {
  std::vector<X> states;  ///< every `step` m of truck travel
  X end{};
  double max_abs_u = 0.0;
};

/// Classical RK4 with steps of at most `step` m through every control piece, from `start`.
inline Trace resimulate(const model::Geometry& g, const runtime::VehicleState& start,
                        const std::vector<ControlPiece>& controls, double step) {
  Trace t;
  X x = {start.x3, start.y3, start.theta3, start.beta3, start.beta2, start.alpha, start.omega};
  t.states.push_back(x);
  for (const ControlPiece& c : controls) {
    t.max_abs_u = std::max(t.max_abs_u, std::abs(c.u));
    const int n = std::max(1, static_cast<int>(std::ceil(c.duration_m / step)));
    const double h = c.duration_m / n;
    for (int i = 0; i < n; ++i) {
      auto add = [](const X& a, double f, const X& b) {
        X r;
        for (int k = 0; k < 7; ++k) r[k] = a[k] + f * b[k];
        return r;
      };
      const X k1 = paperRates(g, x, c.u, c.direction);
      const X k2 = paperRates(g, add(x, h / 2, k1), c.u, c.direction);
      const X k3 = paperRates(g, add(x, h / 2, k2), c.u, c.direction);
      const X k4 = paperRates(g, add(x, h, k3), c.u, c.direction);
      for (int k = 0; k < 7; ++k) x[k] += h / 6 * (k1[k] + 2 * k2[k] + 2 * k3[k] + k4[k]);
      t.states.push_back(x);
    }
  }
  t.end = x;
  return t;
}

/// True when every body rectangle of state x lies in free cells: its outline sampled every 0.02 m and
/// its inside every 0.2 m (finer than the 0.25 m cells), outside the grid counting as occupied.
inline bool bodiesFree(const model::VehicleParams& v, const runtime::OccupancyGrid& grid, const X& x) {
  const model::Geometry& g = v.geometry;
  const double th3 = x[2], th2 = x[2] + x[3], th1 = th2 + x[4];
  const double dx = x[0] + g.L3 * std::cos(th3), dy = x[1] + g.L3 * std::sin(th3);
  const double hx = dx + g.L2 * std::cos(th2), hy = dy + g.L2 * std::sin(th2);
  const double tx = hx + g.M1 * std::cos(th1), ty = hy + g.M1 * std::sin(th1);
  struct Body {
    model::BodyRect r;
    double ox, oy, th;
  } bodies[3] = {{v.footprint.trailer, x[0], x[1], th3}, {v.footprint.dolly, dx, dy, th2}, {v.footprint.truck, tx, ty, th1}};
  for (const Body& b : bodies) {
    const double c = std::cos(b.th), s = std::sin(b.th), hw = b.r.width / 2;
    auto hit = [&](double bx, double by) { return grid.occupiedAt(b.ox + c * bx - s * by, b.oy + s * bx + c * by); };
    const double len = b.r.x_max - b.r.x_min;
    const int nl = static_cast<int>(std::ceil(len / 0.02)), nw = static_cast<int>(std::ceil(b.r.width / 0.02));
    for (int i = 0; i <= nl; ++i) {
      const double bx = b.r.x_min + len * i / nl;
      if (hit(bx, -hw) || hit(bx, hw)) return false;
    }
    for (int j = 0; j <= nw; ++j) {
      const double by = -hw + b.r.width * j / nw;
      if (hit(b.r.x_min, by) || hit(b.r.x_max, by)) return false;
    }
    for (double bx = b.r.x_min + 0.1; bx < b.r.x_max; bx += 0.2)
      for (double by = -hw + 0.1; by < hw; by += 0.2)
        if (hit(bx, by)) return false;
  }
  return true;
}

/// Every independent check of a refined plan (gtest assertions): status refined; its own steering profile
/// re-simulated by RK4 (0.01 m) from `start` ends within 1e-3 m / 1e-3 rad of the goal (with the goal's
/// equilibrium beta3, beta2, alpha_e, omega = 0); |u| <= u_max and every bound along the path; every body
/// free (bodiesFree, every 0.04 m); omega = 0 at every change of direction; the returned path starts at
/// the vehicle state, ends at the goal, samples <= 0.1 m apart; its cost within 1.5x the lattice plan's.
inline void expectValidRefinedPlan(const schema::Library& lib, const runtime::OccupancyGrid& grid, const RefinedPlan& p,
                                   const runtime::VehicleState& start, const runtime::GoalPose& goal) {
  ASSERT_EQ(p.status, "found") << p.reason;
  ASSERT_EQ(p.refinement.status, RefineStatus::kRefined) << p.refinement.reason;
  const Trace t = resimulate(lib.vehicle.geometry, start, p.refinement.controls, 0.01);
  const model::Equilibrium e = model::equilibrium(lib.vehicle.geometry, goal.alpha_e);
  EXPECT_LT(std::hypot(t.end[0] - goal.x3, t.end[1] - goal.y3), 1e-3);
  EXPECT_LT(std::abs(std::remainder(t.end[2] - goal.theta3, 2 * M_PI)), 1e-3);
  EXPECT_LT(std::abs(t.end[3] - e.beta3e), 1e-3);
  EXPECT_LT(std::abs(t.end[4] - e.beta2e), 1e-3);
  EXPECT_LT(std::abs(t.end[5] - goal.alpha_e), 1e-3);
  EXPECT_LT(std::abs(t.end[6]), 1e-3);
  const model::Limits& L = lib.vehicle.limits;
  EXPECT_LE(t.max_abs_u, L.u_max);
  bool bounds = true, free = true;
  for (std::size_t i = 0; i < t.states.size(); ++i) {
    const X& x = t.states[i];
    bounds = bounds && std::abs(x[3]) <= L.beta3_max && std::abs(x[4]) <= L.beta2_max &&
             std::abs(x[5]) <= std::max(L.alphaBound(), std::abs(start.alpha)) + 1e-9 && std::abs(x[6]) <= L.omega_max + 1e-9;
    if (i % 4 == 0 || i + 1 == t.states.size()) free = free && bodiesFree(lib.vehicle, grid, x);
  }
  EXPECT_TRUE(bounds);
  EXPECT_TRUE(free);
  // Omega is zero at every change of direction (re-simulated up to the switch).
  std::vector<ControlPiece> before;
  for (std::size_t k = 0; k + 1 < p.refinement.controls.size(); ++k) {
    before.push_back(p.refinement.controls[k]);
    if (p.refinement.controls[k].direction != p.refinement.controls[k + 1].direction) {
      const X w = resimulate(lib.vehicle.geometry, start, before, 0.01).end;
      EXPECT_LT(std::abs(w[6]), 1e-6) << "omega at a switch";
    }
  }
  // The returned path is the re-simulated one: it starts at the vehicle state and ends at the goal.
  ASSERT_FALSE(p.path().empty());
  EXPECT_NEAR(p.path().front().x3, start.x3, 1e-12);
  EXPECT_NEAR(p.path().front().y3, start.y3, 1e-12);
  EXPECT_NEAR(p.path().back().x3, goal.x3, 1e-3);
  EXPECT_NEAR(p.path().back().y3, goal.y3, 1e-3);
  for (std::size_t i = 1; i < p.path().size(); ++i) {
    EXPECT_LE(std::hypot(p.path()[i].x3 - p.path()[i - 1].x3, p.path()[i].y3 - p.path()[i - 1].y3), 0.1 + 1e-9);
  }
  EXPECT_LT(p.refinement.refined_cost, p.lattice.cost * 1.5);
}

}  // namespace g2t::refine::testing
