// Argument validation at the boundary: std::invalid_argument naming the bad value.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "g2t/factory/ocp/end_states.hpp"
#include "g2t/factory/ocp/ocp.hpp"
#include "ocp_fixtures.hpp"

using namespace g2t;
using namespace g2t::factory::ocp;

using namespace g2t::factory::ocp::testing;

namespace {

/// Expects solve() to throw std::invalid_argument whose message contains `name`.
void expectRejected(const OcpSpec& spec, const OcpOptions& o, const std::string& name) {
  try {
    solve(spec, o);
    ADD_FAILURE() << "no exception for " << name;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(OcpArguments, TooFewIntervals) {
  OcpOptions o;
  o.intervals = 1;
  expectRejected(leftTurn90(), o, "intervals = 1");
}

TEST(OcpArguments, NaNInStartState) {
  OcpSpec s = leftTurn90();
  s.x0(model::kBeta2) = std::numeric_limits<double>::quiet_NaN();
  expectRejected(s, OcpOptions{}, "x0.beta2");
}

TEST(OcpArguments, TimeBoundsOutOfOrder) {
  OcpOptions o;
  o.T_min = 50.0;
  o.T_max = 50.0;
  expectRejected(leftTurn90(), o, "T_max = 50");
}

TEST(OcpArguments, NonZeroEndSteeringRate) {
  OcpSpec s = leftTurn90();
  s.xf(model::kOmega) = 0.1;
  expectRejected(s, OcpOptions{}, "xf.omega");
}

TEST(OcpArguments, EndStateOutsidePathBound) {
  OcpSpec s = leftTurn90();
  s.x0(model::kAlpha) = 0.7;  // above 0.8 * pi/4
  expectRejected(s, OcpOptions{}, "x0.alpha");
}

TEST(OcpArguments, BadRigIsRejected) {
  OcpSpec s = leftTurn90();
  s.geometry.L3 = -1.0;
  expectRejected(s, OcpOptions{}, "geometry.L3");
}
