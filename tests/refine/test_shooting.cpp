// The shooting correction (shooting.hpp) against an independent RK4 re-integration: a reversing path whose
// steering profile is perturbed far enough that undamped Gauss-Newton steps overshoot.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "g2t/model/integrate.hpp"
#include "shooting.hpp"

namespace {
using namespace g2t;
using refine::detail::ShootingPiece;
constexpr double kSubstep = 0.05;

/// The end state of the pieces from `start`, and omega at every switch, by RK4 with the same substeps as
/// correctByShooting's residual (max(1, ceil(d / kSubstep)) equal steps per piece).
std::array<double, 7> endOf(const model::Geometry& g, const std::array<double, 7>& start,
                            const std::vector<ShootingPiece>& pieces, std::vector<double>* omega_at_switch) {
  model::State<double> x;
  for (int i = 0; i < 7; ++i) x[i] = start[i];
  for (const ShootingPiece& p : pieces) {
    const int n = std::max(1, static_cast<int>(std::ceil(p.duration_m / kSubstep)));
    const double h = p.duration_m / n;
    const double u = p.u;
    for (int s = 0; s < n; ++s) x = model::rk4Step(g, x, s * h, h, p.direction, [u](double) { return u; });
    if (p.switch_after && omega_at_switch) omega_at_switch->push_back(x[6]);
  }
  return {x[0], x[1], x[2], x[3], x[4], x[5], x[6]};
}

/// 2-norm of the residual correctByShooting drives to zero (end - goal, heading wrapped; omega at switches).
double residualNorm(const model::Geometry& g, const std::array<double, 7>& start, const std::array<double, 7>& goal,
                    const std::vector<ShootingPiece>& pieces) {
  std::vector<double> omega;
  const std::array<double, 7> e = endOf(g, start, pieces, &omega);
  double s = 0.0;
  for (int i = 0; i < 7; ++i) {
    const double d = i == 2 ? std::remainder(e[i] - goal[i], 2 * M_PI) : e[i] - goal[i];
    s += d * d;
  }
  for (double w : omega) s += w * w;
  return std::sqrt(s);
}

/// 10 m straight ahead, a switch, 24 m straight back (1 m pieces, u = 0): the goal is where that ends; `pieces`
/// get the reversing steering perturbed by `amplitude` cos(0.5 k) rad/m^2, which the jack-knife mode grows
/// to an end error of ~0.23 m (2-norm) for the default.
void reversingCase(std::vector<ShootingPiece>* pieces, std::array<double, 7>* goal, double amplitude = 2e-5) {
  pieces->clear();
  for (int k = 0; k < 4; ++k) pieces->push_back({1, 2.5, 0.0, k == 3});
  for (int k = 0; k < 24; ++k) pieces->push_back({-1, 1.0, 0.0, false});
  *goal = endOf(model::Geometry{}, {}, *pieces, nullptr);
  for (int k = 4; k < 28; ++k) (*pieces)[k].u += amplitude * std::cos(0.5 * k);
}

TEST(Shooting, ConvergesOnAReversingSegmentAndHandsBackItsIntegration) {
  const model::Geometry g;
  std::vector<ShootingPiece> pieces;
  std::array<double, 7> goal;
  reversingCase(&pieces, &goal);
  const std::array<double, 7> start{};
  ASSERT_GT(residualNorm(g, start, goal, pieces), 0.1);  // far from the goal: not a linear correction
  double residual = -1.0;
  std::vector<std::array<double, 7>> states;
  refine::detail::correctByShooting(g, start, goal, kSubstep, 30, 1e-8, pieces, &residual, &states);
  EXPECT_LE(residual, 1e-8);
  EXPECT_LE(residualNorm(g, start, goal, pieces), 1e-7);
  ASSERT_FALSE(states.empty());
  const std::array<double, 7> e = endOf(g, start, pieces, nullptr);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(states.back()[i], e[i]) << i;
}

TEST(Shooting, NeverHandsBackAWorseProfileThanItWasGiven) {
  const model::Geometry g;
  std::vector<ShootingPiece> given;
  std::array<double, 7> goal;
  reversingCase(&given, &goal);
  const std::array<double, 7> start{};
  const double r0 = residualNorm(g, start, goal, given);
  double previous = r0;
  for (int max_steps = 0; max_steps <= 14; ++max_steps) {
    std::vector<ShootingPiece> pieces = given;
    double residual = -1.0;
    std::vector<std::array<double, 7>> states;
    const int steps = refine::detail::correctByShooting(g, start, goal, kSubstep, max_steps, 1e-8, pieces, &residual, &states);
    EXPECT_LE(steps, max_steps);
    const double r = residualNorm(g, start, goal, pieces);
    EXPECT_LE(r, previous * (1 + 1e-12)) << max_steps;  // accepted points only: monotone in the step budget
    previous = r;
    const std::array<double, 7> e = endOf(g, start, pieces, nullptr);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(states.back()[i], e[i]) << max_steps << " " << i;
  }
  EXPECT_LT(previous, 0.5 * r0);
}
}  // namespace
