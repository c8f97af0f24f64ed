// Factory configs: the paper config loads to the paper's values; every bad input names file, key, reason.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "temp_dir.hpp"
#include "g2t/factory/config.hpp"

using namespace g2t::factory;

namespace {
const std::string kConfigs = std::string(G2T_SOURCE_DIR) + "/configs";

std::string paperText() {
  std::ifstream in(kConfigs + "/paper.yaml");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Parses `text` as if it were configs/bad.yaml and returns the error message ("" if it loads).
std::string errorOf(const std::string& text) {
  try {
    parseConfig(text, kConfigs + "/bad.yaml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  if (pos == std::string::npos) throw std::logic_error("fixture text not found: " + from);
  return text.replace(pos, from.size(), to);
}

void expectError(const std::string& text, const std::string& key, const std::string& reason_part) {
  const std::string msg = errorOf(text);
  ASSERT_FALSE(msg.empty()) << "expected an error for key " << key;
  EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'" + key + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(reason_part), std::string::npos) << msg;
}
}  // namespace

TEST(Config, PaperConfigHasThePapersValues) {
  const FactoryConfig c = loadConfig(kConfigs + "/paper.yaml");
  EXPECT_EQ(c.vehicle.geometry.L3, 7.59);
  EXPECT_EQ(c.vehicle.geometry.L2, 3.75);
  EXPECT_EQ(c.vehicle.geometry.L1, 4.66);
  EXPECT_EQ(c.vehicle.geometry.M1, 0.8);
  EXPECT_EQ(c.lattice.resolution_m, 0.5);
  EXPECT_EQ(c.lattice.headings, 16);
  ASSERT_EQ(c.lattice.alpha_e.size(), 3u);
  EXPECT_NEAR(c.lattice.alpha_e[2], 0.21150, 5e-6);
  EXPECT_EQ(c.lattice.alpha_e[0], -c.lattice.alpha_e[2]);
  EXPECT_EQ(c.lattice.alpha_e[1], 0.0);
  EXPECT_EQ(c.primitives.levels.size(), 3u);
  EXPECT_EQ(c.reduction.m, 1.2);
  EXPECT_NEAR(c.vehicle.limits.alphaBound(), 0.8 * M_PI / 4, 1e-15);
  EXPECT_EQ(c.vehicle.footprint.trailer.x_max, 7.59 + 1.0);
}

TEST(Config, ResolvedYamlLoadsBackToTheSameConfig) {
  const FactoryConfig c = loadConfig(kConfigs + "/paper.yaml");
  const std::string text = resolvedYaml(c);
  const FactoryConfig d = parseConfig(text, kConfigs + "/resolved.yaml");
  EXPECT_EQ(resolvedYaml(d), text);
  EXPECT_EQ(d.lattice.alpha_e, c.lattice.alpha_e);  // bit-exact through the text
}

TEST(Config, InlineVehicle) {
  const std::string text = replaced(paperText(), "vehicle: vehicles/paper_truck.yaml",
                                    "vehicle:\n  geometry: {L1: 5.0, L2: 4.0, L3: 9.0, M1: 0.5}");
  const FactoryConfig c = parseConfig(text, kConfigs + "/inline.yaml");
  EXPECT_EQ(c.vehicle.geometry.L3, 9.0);
}

TEST(Config, UnknownKeysAreErrors) {
  expectError(replaced(paperText(), "resolution_m:", "resolutoin_m:"), "lattice.resolutoin_m", "unknown key");
  expectError(replaced(paperText(), "cost:", "costs:"), "costs", "unknown key");
  expectError(replaced(paperText(), "{turn_radius_m: 24.0,", "{turn_radius: 24.0,"), "primitives.levels[0].turn_radius",
              "unknown key");
}

TEST(Config, WrongTypesAreErrors) {
  expectError(replaced(paperText(), "resolution_m: 0.5", "resolution_m: half"), "lattice.resolution_m", "must be a number");
  expectError(replaced(paperText(), "headings: 16", "headings: 16.5"), "lattice.headings", "must be an integer");
  expectError(replaced(paperText(), "heading_changes: [0, 1, -1, 2, -2, 4, -4]", "heading_changes: 3"),
              "primitives.heading_changes", "must be a list");
  expectError(replaced(paperText(), "straight: true", "straight: maybe"), "lattice.equilibria.straight", "true or false");
  expectError(replaced(paperText(), "resolution_m: 0.5", "resolution_m: .nan"), "lattice.resolution_m", "finite");
}

TEST(Config, OutOfRangeValuesAreErrors) {
  expectError(replaced(paperText(), "resolution_m: 0.5", "resolution_m: -0.5"), "lattice.resolution_m", "(0, 10]");
  expectError(replaced(paperText(), "headings: 16", "headings: 12"), "lattice.headings", "multiple of 8");
  expectError(replaced(paperText(), "m: 1.2", "m: 0.9"), "reduction.m", "[1, 100]");
  expectError(replaced(paperText(), "backward_factor: 1.5", "backward_factor: 0.5"), "cost.backward_factor", "[1, 1000]");
  expectError(replaced(paperText(), "intervals: 40", "intervals: 1"), "solver.intervals", "[4, 1000]");
  expectError(replaced(paperText(), "stall_iterations: 10", "stall_iterations: -1"), "solver.stall_iterations",
              "[0, 100000]");
  expectError(replaced(paperText(), "heading_changes: [0, 1, -1, 2, -2, 4, -4]", "heading_changes: [0, 1, 1]"),
              "primitives.heading_changes", "twice");
  expectError(replaced(paperText(), "heading_changes: [0, 1, -1, 2, -2, 4, -4]", "heading_changes: [0, 5]"),
              "primitives.heading_changes", "90 degrees");
  expectError(replaced(paperText(), "trailer_radii_m: [20.0]", "trailer_radii_m: [-20.0]"),
              "lattice.equilibria.trailer_radii_m[0]", "positive");
}

TEST(Config, ImpossibleEquilibriumNamesTheAngleAndTheLimit) {
  const std::string text = replaced(replaced(paperText(), "trailer_radii_m: [20.0]", "alpha_e: [-0.6, 0, 0.6]"),
                                    "    straight: true\n", "");
  expectError(text, "lattice.equilibria", "alpha_e = -0.6");
  expectError(text, "lattice.equilibria", "0.5050");  // the limit for this geometry, rad
  const std::string asym = replaced(replaced(paperText(), "trailer_radii_m: [20.0]", "alpha_e: [0, 0.2]"),
                                    "    straight: true\n", "");
  expectError(asym, "lattice.equilibria", "symmetric");
}

TEST(Config, ImpossibleGeometryIsAnError) {
  const std::string base = replaced(paperText(), "vehicle: vehicles/paper_truck.yaml",
                                    "vehicle:\n  geometry: {L1: 5.0, L2: 4.0, L3: 9.0, M1: 0.5}");
  expectError(replaced(base, "L1: 5.0", "L1: -5.0"), "vehicle.geometry.L1", "positive");
  expectError(replaced(base, "M1: 0.5", "M1: 4.5"), "vehicle.geometry.M1", "shorter than L2");
  expectError(replaced(base, "{L1: 5.0, L2: 4.0, L3: 9.0, M1: 0.5}", "{L1: 5.0, L2: 4.0, L3: 9.0}"), "vehicle.geometry.M1",
              "required");
}

TEST(Config, FileErrors) {
  EXPECT_THROW(loadConfig(kConfigs + "/does_not_exist.yaml"), ConfigError);
  expectError(replaced(paperText(), "vehicle: vehicles/paper_truck.yaml", "vehicle: vehicles/nope.yaml"), "vehicle",
              "not found");
  EXPECT_NE(errorOf("lattice: [1, 2\n").find("not valid YAML"), std::string::npos);
  EXPECT_NE(errorOf("").find("empty"), std::string::npos);
}

TEST(Config, VehicleFileTypoIsNamed) {
  const g2t::testing::TempDir tmp("g2t_test_config");
  const std::filesystem::path& dir = tmp.path();
  std::ofstream(dir / "v.yaml") << "name: x\ngeometry: {L1: 4.66, L2: 3.75, L3: 7.59, M1: 0.8}\nlimits: {omega_mx: 1.5}\n";
  try {
    loadVehicle((dir / "v.yaml").string());
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("'limits.omega_mx'"), std::string::npos) << e.what();
  }
}
