// Plan JSON writer: parses back with every documented key and value; bad reports are rejected.
#include <nlohmann/json.hpp>

#include "g2t/io/plan_output.hpp"
#include "io_test_support.hpp"
#include "plan_fixture.hpp"

namespace g2t::io::test {
namespace {

using nlohmann::json;

PlanReport example() {
  return syntheticPlan(model::VehicleParams{}, 10.0, 20.0, 0.3, {{0.2, 1, 15.0}, {-0.1, -1, 8.0}});
}

TEST(PlanJson, RoundTripsAllKeys) {
  TempDir dir;
  const PlanReport r = example();
  const std::string p = dir.file("plan.json");
  writePlanJson(r, p);
  const json j = json::parse(readFile(p));
  for (const char* key : {"format", "format_version", "scenario", "library", "status", "cost", "planning_time_ms",
                          "expanded_states", "evaluated_edges", "path_length_m", "start", "goal", "primitives",
                          "path"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["format"], "g2t-plan");
  EXPECT_EQ(j["status"], "found");
  EXPECT_EQ(j["scenario"], "synthetic");
  EXPECT_EQ(j["library"], "paper_truck.h5");
  EXPECT_DOUBLE_EQ(j["cost"].get<double>(), 123.456);
  EXPECT_DOUBLE_EQ(j["planning_time_ms"].get<double>(), 76.5);
  EXPECT_EQ(j["expanded_states"].get<long>(), 233);
  EXPECT_EQ(j["evaluated_edges"].get<long>(), 4321);
  EXPECT_DOUBLE_EQ(j["path_length_m"].get<double>(), r.path.back().s);
  for (const char* which : {"start", "goal"}) {
    for (const char* key : {"x", "y", "heading", "steering", "dx", "dy", "dheading"}) {
      EXPECT_TRUE(j[which].contains(key)) << which << "." << key;
    }
  }
  EXPECT_DOUBLE_EQ(j["goal"]["x"].get<double>(), r.goal.x);
  EXPECT_DOUBLE_EQ(j["goal"]["dy"].get<double>(), -0.2);
  EXPECT_DOUBLE_EQ(j["goal"]["dheading"].get<double>(), 0.05);
  ASSERT_EQ(j["primitives"].size(), 2u);
  EXPECT_EQ(j["primitives"][1]["id"], 7);
  EXPECT_EQ(j["primitives"][1]["direction"], -1);
  ASSERT_EQ(j["path"].size(), r.path.size());
  // Full precision survives: every sample's every number reads back bit for bit.
  for (std::size_t k = 0; k < r.path.size(); ++k) {
    const json& s = j["path"][k];
    EXPECT_EQ(s["x3"].get<double>(), r.path[k].x3) << k;
    EXPECT_EQ(s["y3"].get<double>(), r.path[k].y3) << k;
    EXPECT_EQ(s["theta3"].get<double>(), r.path[k].theta3) << k;
    EXPECT_EQ(s["beta3"].get<double>(), r.path[k].beta3) << k;
    EXPECT_EQ(s["beta2"].get<double>(), r.path[k].beta2) << k;
    EXPECT_EQ(s["alpha"].get<double>(), r.path[k].alpha) << k;
    EXPECT_EQ(s["s"].get<double>(), r.path[k].s) << k;
  }
  EXPECT_EQ(j["path"][r.path.size() - 5]["direction"], -1);
  EXPECT_EQ(j["path"][1]["direction"], 1);
  // No temporary file is left beside the output.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.file(""))) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(PlanJson, FailedPlanHasNullCostAndEmptyPath) {
  TempDir dir;
  PlanReport r;
  r.status = "no_path";
  r.cost = std::numeric_limits<double>::infinity();
  const std::string p = dir.file("fail.json");
  writePlanJson(r, p);
  const json j = json::parse(readFile(p));
  EXPECT_TRUE(j["cost"].is_null());
  EXPECT_TRUE(j["path"].is_array());
  EXPECT_TRUE(j["path"].empty());
  EXPECT_TRUE(j["primitives"].empty());
}

TEST(PlanJson, OverwritesAtomicallyAndRejectsBadReports) {
  TempDir dir;
  const std::string p = dir.write("plan.json", "old contents");
  PlanReport r = example();
  writePlanJson(r, p);
  EXPECT_NO_THROW(json::parse(readFile(p)));
  r.path[3].direction = 0;
  EXPECT_THROW(writePlanJson(r, dir.file("bad.json")), std::invalid_argument);
  r = example();
  r.path[3].s = -1.0;
  EXPECT_THROW(writePlanJson(r, dir.file("bad.json")), std::invalid_argument);
  r = example();
  r.primitives[0].direction = 2;
  EXPECT_THROW(writePlanJson(r, dir.file("bad.json")), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir.file("bad.json")));
  EXPECT_THROW(writePlanJson(example(), dir.file("no/such/folder/plan.json")), OutputError);
}

}  // namespace
}  // namespace g2t::io::test
