/// @file scenario_loader.cpp
/// *.scenario.yaml -> Scenario, strict about keys and types.
#include "g2t/io/scenario_loader.hpp"

#include <filesystem>

#include "g2t/io/errors.hpp"
#include "yaml_map.hpp"

namespace g2t::io {

namespace fs = std::filesystem;

namespace {
ScenarioState readState(const detail::YamlMap& parent, const std::string& key, bool joints) {
  const detail::YamlMap m = parent.child(key);
  if (joints) {
    m.allowOnly({"x", "y", "heading", "steering", "beta3", "beta2"});
  } else {
    m.allowOnly({"x", "y", "heading", "steering"});
  }
  ScenarioState s{m.number("x"), m.number("y"), m.number("heading"), m.number("steering"), {}, {}};
  if (joints && m.has("beta3")) s.beta3 = m.number("beta3");
  if (joints && m.has("beta2")) s.beta2 = m.number("beta2");
  return s;
}
}  // namespace

Scenario loadScenario(const std::string& path) {
  const detail::YamlMap top(detail::loadYamlFile(path), path, "");
  top.allowOnly({"name", "description", "map", "start", "goal", "reference"});
  Scenario s;
  s.name = top.text("name");
  if (s.name.empty()) top.fail("name", "must not be empty");
  if (top.has("description")) s.description = top.text("description");

  const std::string map = top.text("map");
  if (map.empty()) top.fail("map", "must name the map's YAML file");
  fs::path map_path(map);
  if (map_path.is_relative()) map_path = fs::path(path).parent_path() / map_path;
  std::error_code ec;
  if (!fs::is_regular_file(map_path, ec)) top.fail("map", "map file '" + map_path.string() + "' not found");
  s.map_path = map_path.lexically_normal().string();

  s.start = readState(top, "start", true);
  s.goal = readState(top, "goal", false);

  if (top.has("reference")) {
    const detail::YamlMap ref = top.child("reference");
    ref.allowOnly({"planning_time_ms", "expanded_edges", "cpu"});
    ScenarioReference r;
    r.planning_time_ms = ref.number("planning_time_ms");
    if (r.planning_time_ms < 0.0) ref.fail("planning_time_ms", "must not be negative");
    const long long edges = ref.integer("expanded_edges");
    if (edges < 0 || edges > 2147483647LL) ref.fail("expanded_edges", "must be a non-negative integer");
    r.expanded_edges = static_cast<int>(edges);
    if (ref.has("cpu")) r.cpu = ref.text("cpu");
    s.reference = r;
  }
  return s;
}

}  // namespace g2t::io
