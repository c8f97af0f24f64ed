// Sweeps: one library per point, an index, failed points reported, duplicates shared, reruns skip.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "g2t/factory/sweep.hpp"
#include "temp_dir.hpp"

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
  const g2t::testing::TempDir tmp("g2t_test_sweep");
  const fs::path out = tmp / "out";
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

TEST(SweepShards, ParseShardChecksTheText) {
  EXPECT_EQ(parseShard("0/1"), std::make_pair(0, 1));
  EXPECT_EQ(parseShard("2/3"), std::make_pair(2, 3));
  for (const char* bad : {"3/3", "1", "-1/2", "a/2", "1/0", "1/", "/2", "1/2/3", ""}) {
    EXPECT_THROW(parseShard(bad), std::invalid_argument) << bad;
  }
}

TEST(SweepShards, PartitionIsCompleteBalancedAndKeepsDuplicatesTogether) {
  const SweepSpec fleet = loadSweep(std::string(G2T_SOURCE_DIR) + "/configs/sweeps/fleet.yaml");
  for (int n : {1, 3, 5, 12, 20}) {
    const ShardPlan plan = shardAssignment(fleet, n);
    ASSERT_EQ(plan.shard_of.size(), fleet.points.size());
    std::vector<long long> load(n, 0);
    long long heaviest = 0;
    for (std::size_t i = 0; i < plan.shard_of.size(); ++i) {
      ASSERT_GE(plan.shard_of[i], 0);
      ASSERT_LT(plan.shard_of[i], n);
      EXPECT_GT(plan.work[i], 0) << "every fleet point resolves and is distinct";
      load[plan.shard_of[i]] += plan.work[i];
      heaviest = std::max(heaviest, plan.work[i]);
    }
    const long long lo = *std::min_element(load.begin(), load.end()), hi = *std::max_element(load.begin(), load.end());
    // Greedy heaviest-first onto the lightest shard: no shard exceeds the lightest by more than one point.
    EXPECT_LE(hi - lo, heaviest) << n << " shards";
    const std::set<int> used(plan.shard_of.begin(), plan.shard_of.end());
    EXPECT_EQ(used.size(), static_cast<std::size_t>(std::min<int>(n, static_cast<int>(plan.shard_of.size()))));
  }
  // 8 headings are cheaper than 16: the estimate follows the lattice.
  const ShardPlan p2 = shardAssignment(fleet, 2);
  EXPECT_EQ(p2.shard_of, shardAssignment(fleet, 2).shard_of) << "not deterministic";
  EXPECT_LT(p2.work[0], p2.work[2]);
  const SweepSpec tiny = loadSweep(kSweep);
  const ShardPlan t = shardAssignment(tiny, 3);
  EXPECT_EQ(t.shard_of[2], t.shard_of[0]) << "a duplicate must be built in its first point's shard";
  EXPECT_EQ(t.work[2], 0);
  EXPECT_EQ(t.work[3], 0);  // the impossible point
}

namespace {
// Reads a whole file.
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
}  // namespace

TEST(SweepShards, ThreeShardsAtOnceInOneFolderMergeToTheUnshardedIndex) {
  const g2t::testing::TempDir tmp("g2t_test_sweep_shards");
  const fs::path whole = tmp / "whole";
  const fs::path dir = tmp / "shards";
  const SweepSpec spec = loadSweep(kSweep);
  const auto ref = runSweep(spec, whole.string(), options());
  EXPECT_THROW(mergeSweepIndex(dir.string()), std::runtime_error);  // nothing yet
  // Three shards concurrently into one folder (as three array tasks on a shared file system would).
  std::vector<std::thread> threads;
  std::vector<std::vector<SweepEntry>> got(3);
  for (int k = 0; k < 3; ++k) {
    threads.emplace_back([&, k] {
      SweepOptions o = options();
      o.workers = 1;
      o.shard = k;
      o.shards = 3;
      got[k] = runSweep(spec, dir.string(), o);
    });
  }
  for (auto& th : threads) th.join();
  std::size_t rows = 0;
  for (int k = 0; k < 3; ++k) {
    rows += got[k].size();
    EXPECT_TRUE(fs::exists(dir / "index.d" / ("shard-" + std::to_string(k) + "-of-3.json")));
  }
  EXPECT_EQ(rows, spec.points.size());
  EXPECT_FALSE(fs::exists(dir / "index.csv")) << "a shard must not write the merged index";
  const auto merged = mergeSweepIndex(dir.string());
  ASSERT_EQ(merged.size(), ref.size());
  for (std::size_t i = 0; i < ref.size(); ++i) {
    EXPECT_EQ(merged[i].point.index, static_cast<int>(i));
    EXPECT_EQ(merged[i].status, ref[i].status) << i;
    EXPECT_EQ(merged[i].file, ref[i].file) << i;
    EXPECT_EQ(merged[i].primitives, ref[i].primitives) << i;
    EXPECT_EQ(merged[i].primitives_reduced, ref[i].primitives_reduced) << i;
  }
  // The merged index equals the unsharded one except the build times.
  const auto jm = nlohmann::json::parse(slurp(dir / "index.json")), jw = nlohmann::json::parse(slurp(whole / "index.json"));
  ASSERT_EQ(jm.size(), jw.size());
  for (std::size_t i = 0; i < jm.size(); ++i) {
    auto a = jm[i], b = jw[i];
    a.erase("build_time_s");
    b.erase("build_time_s");
    EXPECT_EQ(a, b) << i;
  }

  // Resume per shard: rerunning a shard builds nothing.
  const int k0 = shardAssignment(spec, 3).shard_of[0];
  SweepOptions o = options();
  o.shard = k0;
  o.shards = 3;
  const auto again = runSweep(spec, dir.string(), o);
  for (const auto& e : again) EXPECT_NE(e.status, "built") << e.point.index;

  // A missing point: a shard's partial index gone.
  const fs::path p0 = dir / "index.d" / ("shard-" + std::to_string(k0) + "-of-3.json");
  const std::string saved = slurp(p0);
  fs::rename(p0, dir / "p0.saved");
  try {
    mergeSweepIndex(dir.string());
    ADD_FAILURE() << "merge with a shard missing succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing"), std::string::npos) << e.what();
  }
  // A point present twice: the same shard's rows under a second name (e.g. a stale shard count).
  fs::rename(dir / "p0.saved", p0);
  fs::copy_file(p0, dir / "index.d" / "shard-0-of-2.json");
  try {
    mergeSweepIndex(dir.string());
    ADD_FAILURE() << "merge with a point twice succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("present twice"), std::string::npos) << e.what();
  }
  fs::remove(dir / "index.d" / "shard-0-of-2.json");
  // A library that does not match its content name: point 1's file replaced by point 0's.
  ASSERT_EQ(merged[0].status, "built");
  ASSERT_EQ(merged[1].status, "built");
  fs::copy_file(dir / merged[0].file, dir / merged[1].file, fs::copy_options::overwrite_existing);
  try {
    mergeSweepIndex(dir.string());
    ADD_FAILURE() << "merge with a mismatching library succeeded";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not match its content name"), std::string::npos) << e.what();
  }
  // ... which the shard's rerun notices and rebuilds.
  o.shard = shardAssignment(spec, 3).shard_of[1];
  const auto rebuilt = runSweep(spec, dir.string(), o);
  bool saw = false;
  for (const auto& e : rebuilt) saw |= e.point.index == 1 && e.status == "built";
  EXPECT_TRUE(saw);
  EXPECT_NO_THROW(mergeSweepIndex(dir.string()));
  // A deleted library.
  fs::remove(dir / merged[0].file);
  EXPECT_THROW(mergeSweepIndex(dir.string()), std::runtime_error);
  (void)saved;
}

TEST(Sweep, BadSweepFilesNameTheKey) {
  const g2t::testing::TempDir tmp("g2t_test_sweep_bad");
  const fs::path dir = tmp.path();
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
