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

/// 10 m straight ahead, a switch, 24 m straight back (1 m pieces, u = 0) from the origin on the default
/// geometry: the goal is where that ends; `pieces` get the reversing steering perturbed by
/// `amplitude` cos(0.5 k) rad/m^2, which the jack-knife mode grows to an end error of ~0.23 m (2-norm) for
/// the default.
struct ReversingCase {
  model::Geometry g;
  std::array<double, 7> start{};
  std::array<double, 7> goal{};
  std::vector<ShootingPiece> pieces;
};
ReversingCase reversingCase(double amplitude = 2e-5) {
  ReversingCase c;
  for (int k = 0; k < 4; ++k) c.pieces.push_back({1, 2.5, 0.0, k == 3});
  for (int k = 0; k < 24; ++k) c.pieces.push_back({-1, 1.0, 0.0, false});
  c.goal = endOf(c.g, c.start, c.pieces, nullptr);
  for (int k = 4; k < 28; ++k) c.pieces[k].u += amplitude * std::cos(0.5 * k);
  return c;
}

TEST(Shooting, ConvergesOnAReversingSegmentAndHandsBackItsIntegration) {
  ReversingCase c = reversingCase();
  ASSERT_GT(residualNorm(c.g, c.start, c.goal, c.pieces), 0.1);  // far from the goal: not a linear correction
  double residual = -1.0;
  std::vector<std::array<double, 7>> states;
  refine::detail::correctByShooting(c.g, c.start, c.goal, kSubstep, 30, 1e-8, c.pieces, &residual, &states);
  EXPECT_LE(residual, 1e-8);
  EXPECT_LE(residualNorm(c.g, c.start, c.goal, c.pieces), 1e-7);
  ASSERT_FALSE(states.empty());
  const std::array<double, 7> e = endOf(c.g, c.start, c.pieces, nullptr);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(states.back()[i], e[i]) << i;
}

TEST(Shooting, NeverHandsBackAWorseProfileThanItWasGiven) {
  const ReversingCase c = reversingCase();
  const double r0 = residualNorm(c.g, c.start, c.goal, c.pieces);
  double previous = r0;
  for (int max_steps = 0; max_steps <= 14; ++max_steps) {
    std::vector<ShootingPiece> pieces = c.pieces;
    double residual = -1.0;
    std::vector<std::array<double, 7>> states;
    const int steps = refine::detail::correctByShooting(c.g, c.start, c.goal, kSubstep, max_steps, 1e-8, pieces, &residual, &states);
    EXPECT_LE(steps, max_steps);
    const double r = residualNorm(c.g, c.start, c.goal, pieces);
    EXPECT_LE(r, previous * (1 + 1e-12)) << max_steps;  // accepted points only: monotone in the step budget
    previous = r;
    const std::array<double, 7> e = endOf(c.g, c.start, pieces, nullptr);
    for (int i = 0; i < 7; ++i) EXPECT_EQ(states.back()[i], e[i]) << max_steps << " " << i;
  }
  EXPECT_LT(previous, 0.5 * r0);
}
}  // namespace
