#include "g2t/runtime/vehicle_state.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "g2t/model/equilibrium.hpp"

namespace g2t::runtime {

namespace {
std::string notFinite(const char* name) { return std::string(name) + " is not a finite number"; }

std::string beyond(const char* name, double value, const char* bound_name, double bound) {
  std::ostringstream os;
  os.precision(6);
  os << "|" << name << "| = " << std::abs(value) << " rad exceeds " << bound_name << " = " << bound << " rad";
  return os.str();
}
}  // namespace

std::string startStateProblem(const VehicleState& s, const model::VehicleParams& v) {
  const std::pair<const char*, double> fields[] = {{"x3", s.x3},       {"y3", s.y3},       {"theta3", s.theta3},
                                                   {"beta3", s.beta3}, {"beta2", s.beta2}, {"alpha", s.alpha},
                                                   {"omega", s.omega}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value)) return notFinite(name);
  }
  const model::Limits& l = v.limits;
  if (std::abs(s.beta3) > l.beta3_max) return beyond("beta3", s.beta3, "beta3_max", l.beta3_max);
  if (std::abs(s.beta2) > l.beta2_max) return beyond("beta2", s.beta2, "beta2_max", l.beta2_max);
  if (std::abs(s.alpha) > l.alpha_max) return beyond("alpha", s.alpha, "alpha_max", l.alpha_max);
  if (std::abs(s.omega) > l.omega_max) {
    std::ostringstream os;
    os << "|omega| = " << std::abs(s.omega) << " rad/m exceeds omega_max = " << l.omega_max << " rad/m";
    return os.str();
  }
  return {};
}

std::string goalPoseProblem(const GoalPose& g, const model::VehicleParams& v) {
  const std::pair<const char*, double> fields[] = {
      {"x3", g.x3}, {"y3", g.y3}, {"theta3", g.theta3}, {"alpha_e", g.alpha_e}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value)) return notFinite(name);
  }
  if (std::abs(g.alpha_e) > v.limits.alpha_max) return beyond("alpha_e", g.alpha_e, "alpha_max", v.limits.alpha_max);
  if (std::abs(g.alpha_e) >= model::maxEquilibriumSteering(v.geometry)) {
    return beyond("alpha_e", g.alpha_e, "the largest steering with a circular equilibrium",
                  model::maxEquilibriumSteering(v.geometry));
  }
  return {};
}

VehicleState equilibriumState(const model::Geometry& g, double x3, double y3, double theta3, double alpha_e) {
  const model::Equilibrium e = model::equilibrium(g, alpha_e);
  return {x3, y3, theta3, e.beta3e, e.beta2e, alpha_e, 0.0};
}

}  // namespace g2t::runtime
