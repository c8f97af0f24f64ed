// Argument checks at the boundary of solve(): every message names the bad value.
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "g2t/factory/ocp/ocp.hpp"

namespace g2t::factory::ocp {
namespace {

const char* const kStateNames[model::kStateDim] = {"x3", "y3", "theta3", "beta3", "beta2", "alpha", "omega"};

[[noreturn]] void fail(const std::string& what, double value, const std::string& reason) {
  std::ostringstream os;
  os.precision(10);
  os << what << " = " << value << ": " << reason;
  throw std::invalid_argument(os.str());
}

void checkEndState(const model::State<double>& x, const model::Limits& lim, const std::string& name) {
  for (int i = 0; i < model::kStateDim; ++i) {
    if (!std::isfinite(x(i))) fail(name + "." + kStateNames[i], x(i), "must be finite");
  }
  const std::pair<int, double> bounds[] = {
      {model::kBeta3, lim.beta3_max}, {model::kBeta2, lim.beta2_max}, {model::kAlpha, lim.alphaBound()}};
  for (const auto& [i, bound] : bounds) {
    if (std::abs(x(i)) >= bound) {
      fail(name + "." + kStateNames[i], x(i), "must lie strictly inside the path bound " + std::to_string(bound));
    }
  }
  if (x(model::kOmega) != 0.0) fail(name + ".omega", x(model::kOmega), "eq. (4) starts and ends with omega = 0");
}

}  // namespace

void validate(const OcpSpec& spec, const OcpOptions& o) {
  model::VehicleParams rig;
  rig.geometry = spec.geometry;
  rig.limits = spec.limits;
  model::validate(rig);  // throws naming geometry.* / limits.*
  checkEndState(spec.x0, spec.limits, "x0");
  checkEndState(spec.xf, spec.limits, "xf");
  if (o.intervals < 2) fail("intervals", o.intervals, "must be >= 2");
  if (!std::isfinite(o.time_weight) || o.time_weight < 0.0) fail("time_weight", o.time_weight, "must be >= 0");
  if (!std::isfinite(o.T_min) || o.T_min <= 0.0) fail("T_min", o.T_min, "must be a positive length in metres");
  if (!std::isfinite(o.T_max) || o.T_max <= o.T_min) {
    fail("T_max", o.T_max, "must be finite and greater than T_min = " + std::to_string(o.T_min));
  }
  const std::pair<const char*, double> positives[] = {{"tol", o.tol},
                                                      {"constr_viol_tol", o.constr_viol_tol},
                                                      {"acceptable_tol", o.acceptable_tol},
                                                      {"acceptable_constr_viol_tol", o.acceptable_constr_viol_tol},
                                                      {"max_cpu_time_s", o.max_cpu_time_s},
                                                      {"derivative_test_tol", o.derivative_test_tol},
                                                      {"guess.tangent_scale", o.guess.tangent_scale},
                                                      {"T_max_factor", o.T_max_factor}};
  for (const auto& [name, v] : positives) {
    if (!std::isfinite(v) || v <= 0.0) fail(name, v, "must be positive and finite");
  }
  if (o.mumps_mem_percent < 0) fail("mumps_mem_percent", o.mumps_mem_percent, "must be >= 0");
  if (o.mu_strategy != "monotone" && o.mu_strategy != "adaptive") {
    throw std::invalid_argument("mu_strategy = " + o.mu_strategy + ": must be monotone or adaptive");
  }
  if (o.max_iter < 1) fail("max_iter", o.max_iter, "must be >= 1");
  if (o.stall_window < 0) fail("stall_window", o.stall_window, "must be >= 0");
  if (o.acceptable_iter < 0) fail("acceptable_iter", o.acceptable_iter, "must be >= 0");
  if (o.print_level < 0 || o.print_level > 12) fail("print_level", o.print_level, "must be in [0, 12]");
}

}  // namespace g2t::factory::ocp
