// Independent re-integration of a solved OCP. See verify.hpp.
#include "g2t/factory/verify.hpp"

#include <algorithm>
#include <cmath>

#include "g2t/model/integrate.hpp"

namespace g2t::factory {

Verification verify(const ocp::OcpSpec& spec, const ocp::OcpResult& result, const VerifyConfig& config) {
  using namespace model;
  Verification v;
  const Limits& L = spec.limits;
  auto excess = [&](double value, double bound, const char* name) {
    const double e = std::abs(value) - bound;
    if (e > v.worst_bound_excess || v.worst_bound.empty()) {
      if (e > v.worst_bound_excess) {
        v.worst_bound_excess = e;
        v.worst_bound = name;
      }
    }
  };
  v.worst_bound_excess = -1e300;
  auto check = [&](const State<double>& x, double u) {
    excess(x(kBeta3), L.beta3_max, "beta3");
    excess(x(kBeta2), L.beta2_max, "beta2");
    excess(x(kAlpha), L.alphaBound(), "alpha");
    excess(x(kOmega), L.omega_max, "omega");
    excess(u, L.u_max, "u");
  };
  const auto control = [&](double t) { return ocp::controlAt(result, t); };
  check(spec.x0, control(0.0));
  const State<double> end = integrate(spec.geometry, spec.x0, result.T, +1.0, control, config.step_m, 1,
                                      [&](double t, const State<double>& x) { check(x, control(t)); });
  v.position_error_m = std::hypot(end(kX3) - spec.xf(kX3), end(kY3) - spec.xf(kY3));
  for (int i : {kTheta3, kBeta3, kBeta2, kAlpha, kOmega}) v.angle_error_rad = std::max(v.angle_error_rad, std::abs(end(i) - spec.xf(i)));
  const bool finite = end.allFinite();
  v.accepted = finite && v.position_error_m <= config.position_tol_m && v.angle_error_rad <= config.angle_tol_rad &&
               v.worst_bound_excess <= kBoundSlack;
  return v;
}

}  // namespace g2t::factory
