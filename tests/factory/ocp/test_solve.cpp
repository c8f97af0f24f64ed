// Solving eq. (4): the 90-degree turn meets its boundary conditions and bounds, and its control re-integrated
// by RK4 reaches the target (the factory's acceptance criterion); hopeless targets fail fast.
#include <gtest/gtest.h>

#include "g2t/model/integrate.hpp"
#include "g2t/factory/ocp/end_states.hpp"
#include "g2t/factory/ocp/ocp.hpp"
#include "ocp_fixtures.hpp"

using namespace g2t;
using namespace g2t::factory::ocp;

using namespace g2t::factory::ocp::testing;

namespace {

const OcpResult& turnResult() {
  static const OcpResult r = solve(leftTurn90(), OcpOptions{});
  return r;
}

}  // namespace

TEST(OcpSolve, LeftTurn90Converges) {
  const OcpResult& r = turnResult();
  ASSERT_TRUE(r.converged) << "Ipopt status " << r.ipopt_status;
  EXPECT_FALSE(r.infeasible);
  // Converged on its own, not stopped at the cap: the measured spread of feasible lattice solves is
  // median 13, at most 36 iterations (OcpOptions::max_iter's comment), below the cap of 60.
  EXPECT_GT(r.iterations, 0);
  EXPECT_LT(r.iterations, OcpOptions{}.max_iter);
  EXPECT_GT(r.T, 28.0);  // at least the chord (28.3 m) of truck travel ...
  EXPECT_LT(r.T, 60.0);  // ... and no loop
  EXPECT_GT(r.objective, 0.0);
  ASSERT_EQ(r.t.size(), 81u);
  ASSERT_EQ(r.u.size(), 81u);
  ASSERT_EQ(r.states.size(), 81u * 7);
  EXPECT_DOUBLE_EQ(r.t.front(), 0.0);
  EXPECT_DOUBLE_EQ(r.t.back(), r.T);
}

TEST(OcpSolve, LeftTurn90MeetsBoundaryConditions) {
  const OcpResult& r = turnResult();
  const OcpSpec spec = leftTurn90();
  ASSERT_TRUE(r.converged);
  for (int i = 0; i < model::kStateDim; ++i) {
    EXPECT_NEAR(r.state(0)(i), spec.x0(i), 1e-6) << "x0 component " << i;
    EXPECT_NEAR(r.state(80)(i), spec.xf(i), 1e-6) << "xf component " << i;
  }
  EXPECT_NEAR(r.state(0)(model::kOmega), 0.0, 1e-9);
  EXPECT_NEAR(r.state(80)(model::kOmega), 0.0, 1e-9);
}

TEST(OcpSolve, LeftTurn90RespectsEveryBoundAtEverySample) {
  const OcpResult& r = turnResult();
  const model::Limits lim;
  ASSERT_TRUE(r.converged);
  for (int j = 0; j < static_cast<int>(r.u.size()); ++j) {
    const model::State<double> x = r.state(j);
    EXPECT_LE(std::abs(x(model::kBeta3)), lim.beta3_max) << "sample " << j;
    EXPECT_LE(std::abs(x(model::kBeta2)), lim.beta2_max) << "sample " << j;
    EXPECT_LE(std::abs(x(model::kAlpha)), lim.alphaBound()) << "sample " << j;
    EXPECT_LE(std::abs(x(model::kOmega)), lim.omega_max) << "sample " << j;
    EXPECT_LE(std::abs(r.u[j]), lim.u_max) << "sample " << j;
  }
}

TEST(OcpSolve, ReintegratedControlReachesTarget) {
  const OcpResult& r = turnResult();
  const OcpSpec spec = leftTurn90();
  ASSERT_TRUE(r.converged);
  const model::State<double> x =
      model::integrate(spec.geometry, spec.x0, r.T, 1.0, [&](double t) { return controlAt(r, t); }, 1e-3);
  EXPECT_LT(std::hypot(x(model::kX3) - spec.xf(model::kX3), x(model::kY3) - spec.xf(model::kY3)), 1e-3);
  for (int i = model::kTheta3; i <= model::kOmega; ++i) EXPECT_LT(std::abs(x(i) - spec.xf(i)), 1e-3) << "component " << i;
}

TEST(OcpSolve, ControlAtInterpolatesTheSamples) {
  const OcpResult& r = turnResult();
  ASSERT_TRUE(r.converged);
  for (int j = 0; j < static_cast<int>(r.u.size()); ++j) EXPECT_NEAR(controlAt(r, r.t[j]), r.u[j], 1e-12) << j;
  EXPECT_DOUBLE_EQ(controlAt(r, -5.0), r.u.front());  // clamped
  EXPECT_DOUBLE_EQ(controlAt(r, r.T + 5.0), r.u.back());
}

TEST(OcpSolve, StraightTargetNeedsNoSteering) {
  OcpSpec spec;
  spec.x0 = eqState(0, 0, 0, 0);
  spec.xf = eqState(8, 0, 0, 0);
  const OcpResult r = solve(spec);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.T, 8.0, 1e-6);
  EXPECT_NEAR(r.objective, 0.0, 1e-8);
}

TEST(OcpSolve, UnwrappedTargetHeadingIsKept) {
  // Heading 2 pi + pi/2 is a different problem than pi/2 (a full extra turn): the solver must not wrap it.
  OcpSpec spec = leftTurn90();
  spec.x0(model::kTheta3) += 2 * M_PI;
  spec.xf(model::kTheta3) += 2 * M_PI;
  const OcpResult r = solve(spec);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.state(0)(model::kTheta3), 2 * M_PI, 1e-9);
  EXPECT_NEAR(r.state(80)(model::kTheta3), 2.5 * M_PI, 1e-9);
  EXPECT_NEAR(r.T, turnResult().T, 1e-4);  // same manoeuvre, rotated heading frame only
}

TEST(OcpSolve, InfeasibleLaneChangeFailsQuicklyWithoutThrowing) {
  OcpSpec spec;  // 2 m lateral within 20 m: more than the rig can do between straight equilibria
  spec.x0 = eqState(0, 0, 0, 0);
  spec.xf = eqState(20, 2, 0, 0);
  OcpResult r;
  ASSERT_NO_THROW(r = solve(spec));
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.ipopt_status, 0);
  // "Quickly" without a clock: the iteration cap stops it (the CPU-time cap is only a backstop on a
  // loaded machine, so a few iterations fewer are allowed).
  EXPECT_LE(r.iterations, OcpOptions{}.max_iter);
  EXPECT_GT(r.iterations, 0);
}

// The stall stop (OcpOptions::stall_window): a hopeless target stops earlier, as User_Requested_Stop, and
// no later than 2 W iterations after its infeasibility last halved; a converging solve is not touched at all
// (bit-identical result).
TEST(OcpSolve, StallStopEndsHopelessSolvesEarlyAndLeavesConvergingOnesAlone) {
  OcpSpec spec;  // the infeasible lane change above
  spec.x0 = eqState(0, 0, 0, 0);
  spec.xf = eqState(20, 2, 0, 0);
  OcpOptions capped;
  capped.max_cpu_time_s = 100.0;  // the iteration cap (or the stall stop) must decide, not the clock
  OcpOptions stalled = capped;
  stalled.stall_window = 5;
  const OcpResult full = solve(spec, capped), cut = solve(spec, stalled);
  EXPECT_FALSE(cut.converged);
  EXPECT_EQ(cut.ipopt_status, 5) << "Ipopt::User_Requested_Stop";
  EXPECT_GE(cut.iterations, 2 * stalled.stall_window);
  EXPECT_LT(cut.iterations, full.iterations);

  const OcpResult a = solve(leftTurn90(), capped), b = solve(leftTurn90(), stalled);
  ASSERT_TRUE(a.converged);
  ASSERT_TRUE(b.converged);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.T, b.T);
  EXPECT_EQ(a.states, b.states);
  EXPECT_EQ(a.u, b.u);

  OcpOptions bad;
  bad.stall_window = -1;
  EXPECT_THROW(solve(leftTurn90(), bad), std::invalid_argument);
}
