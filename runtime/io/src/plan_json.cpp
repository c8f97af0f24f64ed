/// @file plan_json.cpp
/// PlanReport -> JSON (schema/plan_format.md).
#include <cmath>
#include <nlohmann/json.hpp>

#include "output_file.hpp"
#include "g2t/io/plan_output.hpp"
#include "plan_checks.hpp"

namespace g2t::io {

namespace {
using nlohmann::json;

json finiteOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json endpoint(const PlanEndpoint& e) {
  return json{{"x", e.x},   {"y", e.y},   {"heading", e.heading}, {"steering", e.steering},
              {"dx", e.dx}, {"dy", e.dy}, {"dheading", e.dheading}};
}
}  // namespace

void writePlanJson(const PlanReport& r, const std::string& path) {
  detail::checkReport(r);
  json prims = json::array();
  for (const PlanPrimitive& p : r.primitives) prims.push_back({{"id", p.id}, {"direction", p.direction}});
  json samples = json::array();
  for (const PlanSample& p : r.path) {
    samples.push_back({{"x3", p.x3},
                       {"y3", p.y3},
                       {"theta3", p.theta3},
                       {"beta3", p.beta3},
                       {"beta2", p.beta2},
                       {"alpha", p.alpha},
                       {"direction", p.direction},
                       {"s", p.s}});
  }
  const json doc = {{"format", "g2t-plan"},
                    {"format_version", 1},
                    {"scenario", r.scenario},
                    {"library", r.library},
                    {"status", r.status},
                    {"cost", finiteOrNull(r.cost)},
                    {"planning_time_ms", finiteOrNull(r.planning_time_ms)},
                    {"expanded_states", r.expanded_states},
                    {"evaluated_edges", r.evaluated_edges},
                    {"path_length_m", r.path.empty() ? 0.0 : r.path.back().s - r.path.front().s},
                    {"start", endpoint(r.start)},
                    {"goal", endpoint(r.goal)},
                    {"primitives", prims},
                    {"path", samples}};
  detail::writeOutputFile(path, doc.dump(1) + "\n");
}

}  // namespace g2t::io
