// Scenario loader: values, path resolution, optional parts and strictness.
#include "g2t/io/scenario_loader.hpp"

#include <cmath>

#include "io_test_support.hpp"

namespace g2t::io::test {
namespace {

const std::string kScenario =
    "name: test\n"
    "description: >-\n  two words\n"
    "map: maps/m.yaml\n"
    "start: {x: 1.5, y: -2, heading: 0.25, steering: -0.1}\n"
    "goal: {x: 10, y: 20, heading: -1.5707963267948966, steering: 0}\n"
    "reference:\n  planning_time_ms: 39\n  expanded_edges: 102\n  cpu: some cpu\n";

class ScenarioLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    std::filesystem::create_directory(dir.file("maps"));
    dir.write("maps/m.yaml", "placeholder: the loader only checks that the map file exists\n");
  }
  std::string replace(const std::string& from, const std::string& to) {
    std::string s = kScenario;
    const std::size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return at == std::string::npos ? s : s.replace(at, from.size(), to);
  }
  void expectError(const std::string& yaml, std::initializer_list<std::string> fragments) {
    const std::string p = dir.write("bad.scenario.yaml", yaml);
    try {
      loadScenario(p);
      ADD_FAILURE() << "no InputError for:\n" << yaml;
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("bad.scenario.yaml"), std::string::npos) << msg;
      for (const std::string& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' in " << msg;
    }
  }
  TempDir dir;
};

TEST_F(ScenarioLoader, ReadsAllFields) {
  const Scenario s = loadScenario(dir.write("s.scenario.yaml", kScenario));
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.description, "two words");
  EXPECT_EQ(s.map_path, dir.file("maps/m.yaml"));
  EXPECT_DOUBLE_EQ(s.start.x, 1.5);
  EXPECT_DOUBLE_EQ(s.start.y, -2.0);
  EXPECT_DOUBLE_EQ(s.start.heading, 0.25);
  EXPECT_DOUBLE_EQ(s.start.steering, -0.1);
  EXPECT_DOUBLE_EQ(s.goal.x, 10.0);
  EXPECT_DOUBLE_EQ(s.goal.y, 20.0);
  EXPECT_DOUBLE_EQ(s.goal.heading, -1.5707963267948966);
  EXPECT_DOUBLE_EQ(s.goal.steering, 0.0);
  ASSERT_TRUE(s.reference.has_value());
  EXPECT_DOUBLE_EQ(s.reference->planning_time_ms, 39.0);
  EXPECT_EQ(s.reference->expanded_edges, 102);
  EXPECT_EQ(s.reference->cpu, "some cpu");
}

TEST_F(ScenarioLoader, OptionalPartsMayBeOmitted) {
  std::string yaml = kScenario.substr(0, kScenario.find("reference:"));
  yaml.erase(yaml.find("description"), yaml.find("map:") - yaml.find("description"));
  const Scenario s = loadScenario(dir.write("s.scenario.yaml", yaml));
  EXPECT_TRUE(s.description.empty());
  EXPECT_FALSE(s.reference.has_value());
}

TEST_F(ScenarioLoader, MapPathRelativeToScenarioFolder) {
  std::filesystem::create_directory(dir.file("sub"));
  const Scenario s = loadScenario(dir.write("sub/s.scenario.yaml", replace("maps/m.yaml", "../maps/m.yaml")));
  EXPECT_EQ(s.map_path, dir.file("maps/m.yaml"));
  expectError(replace("maps/m.yaml", "maps/absent.yaml"), {"'map'", "absent.yaml", "not found"});
}

TEST_F(ScenarioLoader, Errors) {
  expectInputError([&] { loadScenario(dir.file("none.scenario.yaml")); }, {"none.scenario.yaml", "not found"});
  expectError(kScenario + "nmae: typo\n", {"unknown key 'nmae'"});
  expectError(replace("steering: -0.1", "steering: -0.1, steer: 0"), {"unknown key 'start.steer'"});
  expectError(replace("cpu:", "cpus:"), {"unknown key 'reference.cpus'"});
  expectError(replace("name: test\n", ""), {"missing required key 'name'"});
  expectError(replace("goal: {x: 10, y: 20, heading: -1.5707963267948966, steering: 0}\n", ""),
              {"missing required key 'goal'"});
  expectError(replace(", steering: -0.1", ""), {"missing required key 'start.steering'"});
  expectError(replace("x: 1.5", "x: one"), {"'start.x'", "number"});
  expectError(replace("x: 1.5", "x: .nan"), {"'start.x'", "finite"});
  expectError(replace("heading: 0.25", "heading: -.inf"), {"'start.heading'", "finite"});
  expectError(replace("y: 20", "y: 1e400"), {"'goal.y'"});
  expectError(replace("start: {x: 1.5, y: -2, heading: 0.25, steering: -0.1}", "start: [1, 2]"),
              {"'start'", "mapping"});
  expectError(replace("expanded_edges: 102", "expanded_edges: 10.5"), {"'reference.expanded_edges'", "integer"});
  expectError(replace("expanded_edges: 102", "expanded_edges: -3"), {"'reference.expanded_edges'"});
  expectError(replace("planning_time_ms: 39", "planning_time_ms: -1"), {"'reference.planning_time_ms'"});
  expectError(replace("name: test", "name: ''"), {"'name'", "empty"});
}

}  // namespace
}  // namespace g2t::io::test
