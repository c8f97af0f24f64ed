// The interior-point solver on a small convex problem with a known KKT point, and its option checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "interior_point.hpp"

namespace {
using namespace g2t::refine::detail;
using Eigen::VectorXd;

/// min (x0 - 2)^2 + (x1 - 2)^2  s.t.  x0 + x1 = 1,  0 <= x0 <= 0.25,  x1 free. KKT point: x = (0.25, 0.75),
/// y = 2.5, upper bound multiplier of x0 = 1 (stationarity: 2 (x - 2) + y + z_u e0 = 0).
class BoxedQuadratic : public NlpProblem {
 public:
  BoxedQuadratic() {
    s_.n = 2;
    s_.m = 1;
    s_.jac_row = {0, 0};
    s_.jac_col = {0, 1};
    s_.hess_row = {0, 1};
    s_.hess_col = {0, 1};
    const double inf = std::numeric_limits<double>::infinity();
    s_.xl = VectorXd::Constant(2, -inf);
    s_.xu = VectorXd::Constant(2, inf);
    s_.xl[0] = 0.0;
    s_.xu[0] = 0.25;
  }
  const NlpStructure& structure() const override { return s_; }
  double objective(const VectorXd& x, VectorXd* g) override {
    if (g) *g = 2.0 * (x.array() - 2.0).matrix();
    return (x.array() - 2.0).square().sum();
  }
  void constraints(const VectorXd& x, VectorXd& c, std::vector<double>* jac) override {
    c = VectorXd::Constant(1, x[0] + x[1] - 1.0);
    if (jac) *jac = {1.0, 1.0};
  }
  void hessian(const VectorXd&, const VectorXd&, std::vector<double>& v) override { v = {2.0, 2.0}; }

 private:
  NlpStructure s_;
};

TEST(RefineInteriorPoint, ReachesTheKktPointOfABoxedQuadratic) {
  for (double mu_decrease : {0.2, 0.5}) {
    BoxedQuadratic p;
    InteriorPoint ipm;
    IpmOptions o;
    o.mu_decrease = mu_decrease;
    const IpmResult r = ipm.solve(p, VectorXd::Zero(2), o);
    ASSERT_TRUE(r.status == IpmStatus::kConverged || r.status == IpmStatus::kAcceptable) << toString(r.status);
    // The barrier floor (tol_compl / 10 = 1e-4) keeps x0 about mu / z_u = 1e-4 inside its active bound.
    EXPECT_NEAR(r.x[0], 0.25, 1e-3);
    EXPECT_NEAR(r.x[0] + r.x[1], 1.0, 1e-6);
    EXPECT_NEAR(r.y[0], 2.5, 1e-2);
    EXPECT_NEAR(r.zu[0], 1.0, 1e-2);
  }
}

TEST(RefineInteriorPoint, InvalidBarrierOptionsAreRefusedWithTheirName) {
  BoxedQuadratic p;
  InteriorPoint ipm;
  for (double bad : {0.0, 1.0, -0.5, std::nan("")}) {
    IpmOptions o;
    o.mu_decrease = bad;
    try {
      ipm.solve(p, VectorXd::Zero(2), o);
      FAIL() << "mu_decrease = " << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("mu_decrease"), std::string::npos) << e.what();
    }
  }
  IpmOptions o;
  o.mu_init = 0.0;
  EXPECT_THROW(ipm.solve(p, VectorXd::Zero(2), o), std::invalid_argument);
}
}  // namespace
