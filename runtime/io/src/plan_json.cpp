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
  json doc = {{"format", "g2t-plan"},
                    {"format_version", 1},
                    {"scenario", r.scenario},
                    {"library", r.library},
                    {"status", r.status},
                    {"cost", finiteOrNull(r.cost)},
                    {"planning_time_ms", finiteOrNull(r.planning_time_ms)},
                    {"expanded_states", r.expanded_states},
                    {"evaluated_edges", r.evaluated_edges},
                    {"margin_m", r.margin_m},
                    {"clearance_m", finiteOrNull(r.clearance_m)},
                    {"path_length_m", r.path.empty() ? 0.0 : r.path.back().s - r.path.front().s},
                    {"start", endpoint(r.start)},
                    {"goal", endpoint(r.goal)},
                    {"primitives", prims},
                    {"path", samples}};
  if (!r.reason.empty()) doc["reason"] = r.reason;
  if (r.start_state) {
    const PlanVehicleState& v = *r.start_state;
    doc["start_state"] = {{"x3", v.x3},       {"y3", v.y3},       {"theta3", v.theta3}, {"beta3", v.beta3},
                          {"beta2", v.beta2}, {"alpha", v.alpha}, {"omega", v.omega}};
  }
  if (r.refinement) {
    const PlanRefinement& f = *r.refinement;
    doc["refinement"] = {{"status", f.status},
                         {"reason", f.reason},
                         {"iterations", f.iterations},
                         {"time_ms", finiteOrNull(f.time_ms)},
                         {"lattice_cost", finiteOrNull(f.lattice_cost)},
                         {"refined_cost", f.status == "refined" ? finiteOrNull(f.refined_cost) : json(nullptr)},
                         {"max_violation", finiteOrNull(f.max_violation)},
                         {"start_error_m", finiteOrNull(f.start_error_m)},
                         {"start_error_rad", finiteOrNull(f.start_error_rad)},
                         {"goal_error_m", finiteOrNull(f.goal_error_m)},
                         {"goal_error_rad", finiteOrNull(f.goal_error_rad)}};
  }
  detail::writeOutputFile(path, doc.dump(1) + "\n");
}

}  // namespace g2t::io
