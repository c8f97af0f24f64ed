// Sweeps: one library per point, an index, failed points reported, duplicates shared, reruns skip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "g2t/factory/sweep.hpp"

using namespace g2t::factory;
namespace fs = std::filesystem;

namespace {
const std::string kSweep = std::string(G2T_SOURCE_DIR) + "/tests/data/tiny_sweep.yaml";

SweepOptions options() {
  SweepOptions o;
  o.workers = 2;
  o.worker_executable = G2T_FACTORY_EXE;
  o.verbose = false;
  return o;
}
}  // namespace

TEST(Sweep, LoadsTheCrossProductAndPoints) {
  const SweepSpec s = loadSweep(kSweep);
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_NE(s.points[1].vehicle_path.find("city_rig"), std::string::npos);
  const SweepSpec fleet = loadSweep(std::string(G2T_SOURCE_DIR) + "/configs/sweeps/fleet.yaml");
  EXPECT_EQ(fleet.points.size(), 12u);
  EXPECT_EQ(fleet.points[0].headings, 8);
  EXPECT_EQ(fleet.points[0].heading_changes_yaml, "[0, 1, -1, 2, -2]");
  EXPECT_TRUE(fleet.points[2].heading_changes_yaml.empty());  // 16 headings: the base config's changes
}

TEST(Sweep, ImpossiblePointIsReportedOthersFinishRerunBuildsNothing) {
  const fs::path out = fs::temp_directory_path() / "g2t_test_sweep";
  fs::remove_all(out);
  const auto first = runSweep(loadSweep(kSweep), out.string(), options());
  ASSERT_EQ(first.size(), 4u);
  EXPECT_EQ(first[0].status, "built");
  EXPECT_EQ(first[1].status, "built");
  EXPECT_EQ(first[2].status, "duplicate");
  EXPECT_EQ(first[2].file, first[0].file);  // equal configs are one file
  EXPECT_EQ(first[3].status, "failed");
  EXPECT_NE(first[3].reason.find("alpha_e = -0.6"), std::string::npos) << first[3].reason;
  EXPECT_NE(first[0].file, first[1].file);
  for (int i : {0, 1}) {
    EXPECT_TRUE(fs::exists(out / first[i].file));
    EXPECT_GT(first[i].primitives, 0);
    EXPECT_EQ(first[i].config_sha256.size(), 64u);
    EXPECT_EQ(first[i].file.find(first[i].config_sha256.substr(0, 16)), 5u);  // "tiny-<hash>.h5"
  }
  // The index: CSV header + one row per point, JSON with the same statuses.
  std::ifstream csv(out / "index.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 5);
  std::ifstream js(out / "index.json");
  const auto j = nlohmann::json::parse(js);
  ASSERT_EQ(j.size(), 4u);
  EXPECT_EQ(j[3]["status"], "failed");
  const auto t0 = fs::last_write_time(out / first[0].file);

  const auto second = runSweep(loadSweep(kSweep), out.string(), options());
  EXPECT_EQ(second[0].status, "cached");
  EXPECT_EQ(second[1].status, "cached");
  EXPECT_EQ(second[0].primitives, first[0].primitives);
  EXPECT_EQ(fs::last_write_time(out / first[0].file), t0);  // not rewritten
  // A library cut short (an interrupted write cannot produce one, but a damaged file can) is rebuilt.
  fs::resize_file(out / first[1].file, 100);
  const auto third = runSweep(loadSweep(kSweep), out.string(), options());
  EXPECT_EQ(third[0].status, "cached");
  EXPECT_EQ(third[1].status, "built");
}

TEST(Sweep, BadSweepFilesNameTheKey) {
  const fs::path dir = fs::temp_directory_path() / "g2t_test_sweep_bad";
  fs::create_directories(dir);
  auto errorOf = [&](const std::string& text) {
    std::ofstream(dir / "s.yaml") << text;
    try {
      loadSweep((dir / "s.yaml").string());
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string base = "base: " + std::string(G2T_SOURCE_DIR) + "/tests/data/tiny_factory.yaml\n";
  EXPECT_NE(errorOf(base + "headingz: [8]\n").find("'headingz'"), std::string::npos);
  EXPECT_NE(errorOf(base + "headings: [eight]\n").find("'headings[0]'"), std::string::npos);
  EXPECT_NE(errorOf(base).find("no points"), std::string::npos);
  EXPECT_NE(errorOf("headings: [8]\n").find("'base'"), std::string::npos);
}
