/// @file plan_checks.cpp
#include "plan_checks.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace g2t::io::detail {

void checkReport(const PlanReport& r) {
  bool known = false;
  for (const char* s : kPlanStatuses) known = known || r.status == s;
  if (!known) {
    std::string list;
    for (const char* s : kPlanStatuses) list += std::string(list.empty() ? "" : ", ") + s;
    throw std::invalid_argument("plan report: status '" + r.status + "' is not one of the documented values (" + list + ")");
  }
  for (std::size_t i = 0; i < r.primitives.size(); ++i) {
    const int d = r.primitives[i].direction;
    if (d != 1 && d != -1) {
      throw std::invalid_argument("plan report: primitive " + std::to_string(i) + " has direction " +
                                  std::to_string(d) + ", must be +1 or -1");
    }
  }
  for (std::size_t i = 0; i < r.path.size(); ++i) {
    const PlanSample& p = r.path[i];
    const std::string at = "plan report: path sample " + std::to_string(i);
    if (p.direction != 1 && p.direction != -1) {
      throw std::invalid_argument(at + " has direction " + std::to_string(p.direction) + ", must be +1 or -1");
    }
    for (double v : {p.x3, p.y3, p.theta3, p.beta3, p.beta2, p.alpha, p.s}) {
      if (!std::isfinite(v)) throw std::invalid_argument(at + " has a value that is not finite");
    }
    if (i > 0 && p.s < r.path[i - 1].s) throw std::invalid_argument(at + ": arc length s decreases");
  }
}

}  // namespace g2t::io::detail
