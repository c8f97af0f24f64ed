// Trajectory samples read from the library file on demand (runtime::LoadOptions::samples_on_demand,
// issue 12): the same samples and plans as a library read whole, each primitive read once and checked
// when read, safe from several threads.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "g2t/runtime/library_loader.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/stored_tables.hpp"
#include "g2t/schema/format_error.hpp"
#include "g2t/schema/library_io.hpp"
#include "g2t/runtime/lookup_heuristic.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "heuristic_table.hpp"
#include "synthetic_library.hpp"
#include "stored_files.hpp"
#include "temp_dir.hpp"

namespace g2t::runtime {
namespace {

using test_files::wallWithGap;

LoadOptions onDemand() {
  LoadOptions o;
  o.samples_on_demand = true;
  return o;
}

/// The synthetic library with its stored tables, written to `path` (deflate `level`).
schema::Library writeWithTables(const std::string& path, int level) {
  schema::Library lib = synth::makeSyntheticLibrary();
  lib.footprints = storedFootprintTable(lib);
  lib.bounds = storedBoundTable(lib);
  schema::WriteOptions w;
  w.deflate_level = level;
  schema::writeLibrary(lib, path, w);
  return lib;
}

TEST(SamplesOnDemand, SameSamplesAndPlansAsALibraryReadWhole) {
  const g2t::testing::TempDir dir("g2t_on_demand");
  const std::string path = (dir / "lib.h5").string();
  writeWithTables(path, 4);
  const schema::Library whole = loadLibrary(path);
  const schema::Library lazy = loadLibrary(path, {}, onDemand());
  ASSERT_TRUE(lazy.samples_on_demand);
  EXPECT_FALSE(whole.samples_on_demand);
  ASSERT_EQ(lazy.primitives.size(), whole.primitives.size());
  for (const schema::Primitive& p : lazy.primitives) EXPECT_EQ(p.samples(), 0u);
  EXPECT_EQ(lazy.samples_on_demand->held(), 0u);

  // The context needs no sample (both tables stored); a plan reads only its own primitives'.
  const PlanningContext cw(whole), cl(lazy);
  EXPECT_TRUE(cl.footprintsStored());
  EXPECT_TRUE(cl.boundsStored());
  EXPECT_EQ(lazy.samples_on_demand->held(), 0u);
  Planner pw(cw), pl(cl);
  const OccupancyGrid grid = wallWithGap(0.25);
  const PlanResult rw = pw.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
  const PlanResult rl = pl.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
  ASSERT_EQ(rw.status, PlanStatus::kFound);
  EXPECT_EQ(rl.status, rw.status);
  EXPECT_EQ(rl.cost, rw.cost);
  EXPECT_EQ(rl.stats.expanded, rw.stats.expanded);
  EXPECT_EQ(rl.clearance_m, rw.clearance_m);
  ASSERT_EQ(rl.path.size(), rw.path.size());
  for (std::size_t i = 0; i < rw.path.size(); ++i) {
    ASSERT_EQ(rl.path[i].x3, rw.path[i].x3) << i;
    ASSERT_EQ(rl.path[i].y3, rw.path[i].y3) << i;
    ASSERT_EQ(rl.path[i].theta3, rw.path[i].theta3) << i;
  }
  EXPECT_GT(lazy.samples_on_demand->held(), 0u);
  EXPECT_LE(lazy.samples_on_demand->held(), rl.motions.size());

  // Every primitive's samples, read one by one (uncompressed file) and all at once (compressed file),
  // equal those read whole.
  const std::string raw = (dir / "raw.h5").string();
  writeWithTables(raw, 0);
  const schema::Library lazy_raw = loadLibrary(raw, {}, onDemand());
  schema::holdAllSamples(lazy);
  EXPECT_EQ(lazy.samples_on_demand->held(), lazy.primitives.size());
  for (std::size_t i = 0; i < whole.primitives.size(); ++i) {
    const schema::Primitive& w = whole.primitives[i];
    for (const schema::Library* l : {&lazy, &lazy_raw}) {
      const schema::Primitive& p = schema::withSamples(*l, i);
      ASSERT_EQ(p.t, w.t) << i;
      ASSERT_EQ(p.states, w.states) << i;
      ASSERT_EQ(p.u, w.u) << i;
      ASSERT_EQ(schema::sampleCount(*l, i), w.samples());
      EXPECT_EQ(&schema::withSamples(*l, i), &p);  // read once, then kept
    }
  }
  EXPECT_THROW(schema::withSamples(lazy, lazy.primitives.size()), std::out_of_range);
  // A library whose samples are not in memory cannot be written.
  EXPECT_THROW(schema::writeLibrary(lazy, (dir / "copy.h5").string()), schema::FormatError);
}

TEST(SamplesOnDemand, WithoutStoredTablesTheContextReadsTheSamplesAndPlansTheSame) {
  const g2t::testing::TempDir dir("g2t_on_demand_old");
  const std::string path = (dir / "old.h5").string();
  schema::writeLibrary(synth::makeSyntheticLibrary(), path);  // no /footprints, no /bounds: an older file
  const schema::Library whole = loadLibrary(path);
  const schema::Library lazy = loadLibrary(path, {}, onDemand());
  const PlanningContext cw(whole), cl(lazy);
  EXPECT_FALSE(cl.footprintsStored());
  EXPECT_FALSE(cl.boundsStored());
  EXPECT_EQ(lazy.samples_on_demand->held(), lazy.primitives.size());
  Planner pw(cw), pl(cl);
  const OccupancyGrid grid = wallWithGap(0.1);
  const PlanResult rw = pw.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
  const PlanResult rl = pl.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
  ASSERT_EQ(rw.status, PlanStatus::kFound);
  EXPECT_EQ(rl.cost, rw.cost);
  EXPECT_EQ(rl.stats.expanded, rw.stats.expanded);
  EXPECT_EQ(rl.path.size(), rw.path.size());
}

TEST(HeuristicInPlace, SamePlansAsATableReadWhole) {
  // The heuristic table mapped from the file (LoadOptions::heuristic_in_place) gives the same look-ups.
  const g2t::testing::TempDir dir("g2t_heuristic_in_place");
  const std::string path = (dir / "lib.h5").string();
  schema::Library lib = synth::makeSyntheticLibrary();
  lib.heuristic = synth::buildHeuristicTable(PrimitiveSet(lib), 4, 16.0);
  lib.footprints = storedFootprintTable(lib);
  lib.bounds = storedBoundTable(lib);
  schema::writeLibrary(lib, path);  // contiguous, uncompressed: the default
  const schema::Library whole = loadLibrary(path);
  LoadOptions o = onDemand();
  o.heuristic_in_place = true;
  const schema::Library mapped = loadLibrary(path, {}, o);
  ASSERT_TRUE(mapped.heuristic && whole.heuristic);
  ASSERT_NE(mapped.heuristic->mapped, nullptr);
  EXPECT_TRUE(mapped.heuristic->cost.empty());
  EXPECT_EQ(whole.heuristic->mapped, nullptr);
  ASSERT_EQ(mapped.heuristic->valueCount(), whole.heuristic->cost.size());
  EXPECT_EQ(std::memcmp(mapped.heuristic->valueBytes(), whole.heuristic->cost.data(), whole.heuristic->cost.size() * sizeof(float)), 0);
  const LookupTableHeuristic hw(whole), hm(mapped);
  int finite = 0;
  for (int dx = -5; dx <= 5; ++dx) {
    for (int h = 0; h < 16; ++h) {
      const LatticeState from{0, 0, static_cast<int16_t>(h), static_cast<int16_t>(h % 3)}, to{dx, 2 - dx / 2, 3, 1};
      ASSERT_EQ(hm.tableValue(from, to), hw.tableValue(from, to));
      finite += std::isfinite(hw.tableValue(from, to)) ? 1 : 0;
    }
  }
  EXPECT_GT(finite, 100);  // the comparison saw table values, not only the window's outside
  const PlanningContext cw(whole), cm(mapped);
  Planner pw(cw), pm(cm);
  const OccupancyGrid grid = wallWithGap(0.25);
  for (const auto& [start, goal] : {std::pair<LatticeState, LatticeState>{{14, 30, 0, 1}, {44, 30, 0, 1}},
                                    {{20, 24, 4, 1}, {22, 27, 0, 1}}}) {
    const PlanResult rw = pw.plan(grid, start, goal);
    const PlanResult rm = pm.plan(grid, start, goal);
    ASSERT_EQ(rw.status, PlanStatus::kFound);
    EXPECT_EQ(rm.status, rw.status);
    EXPECT_EQ(rm.cost, rw.cost);
    EXPECT_EQ(rm.stats.expanded, rw.stats.expanded);
    EXPECT_EQ(rm.motions.size(), rw.motions.size());
  }
}

TEST(SamplesOnDemand, ConcurrentReadsGiveTheSameSamples) {
  const g2t::testing::TempDir dir("g2t_on_demand_mt");
  const std::string path = (dir / "lib.h5").string();
  writeWithTables(path, 4);
  const schema::Library whole = loadLibrary(path);
  const schema::Library lazy = loadLibrary(path, {}, onDemand());
  const std::size_t P = lazy.primitives.size();
  std::vector<std::vector<const schema::Primitive*>> seen(4, std::vector<const schema::Primitive*>(P));
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < seen.size(); ++k) {
    threads.emplace_back([&, k] {
      for (std::size_t j = 0; j < P; ++j) {
        const std::size_t i = (j * 7 + k * 13) % P;  // each thread in its own order
        seen[k][i] = &schema::withSamples(lazy, i);
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < P; ++i) {
    for (std::size_t k = 1; k < seen.size(); ++k) ASSERT_EQ(seen[k][i], seen[0][i]) << i;
    ASSERT_EQ(seen[0][i]->states, whole.primitives[i].states) << i;
  }
  EXPECT_EQ(lazy.samples_on_demand->held(), P);
}

TEST(SamplesOnDemand, ADamagedTrajectoryIsRefusedWhenRead) {
  const g2t::testing::TempDir dir("g2t_on_demand_bad");
  const std::string path = (dir / "lib.h5").string();
  const schema::Library lib = writeWithTables(path, 0);  // contiguous: the rows are findable
  // Move the last sample's x3 of a kept primitive by 1 m: no longer at its end lattice state.
  std::size_t k = 0;
  while (lib.primitives[k].reduced_away) ++k;
  const schema::Primitive& p = lib.primitives[k];
  std::string bytes;
  {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    ASSERT_NE(f, nullptr);
    std::fseek(f, 0, SEEK_END);
    bytes.resize(static_cast<std::size_t>(std::ftell(f)));
    std::fseek(f, 0, SEEK_SET);
    ASSERT_EQ(std::fread(bytes.data(), 1, bytes.size(), f), bytes.size());
    std::fclose(f);
  }
  const std::string needle(reinterpret_cast<const char*>(p.states.data()), p.states.size() * sizeof(double));
  const std::size_t at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos);
  double x = p.state(p.samples() - 1, 0) + 1.0;
  std::memcpy(bytes.data() + at + (p.samples() - 1) * 7 * sizeof(double), &x, sizeof x);
  const std::string bad = (dir / "bad.h5").string();
  {
    std::FILE* f = std::fopen(bad.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    ASSERT_EQ(std::fwrite(bytes.data(), 1, bytes.size(), f), bytes.size());
    std::fclose(f);
  }
  EXPECT_THROW(loadLibrary(bad), schema::FormatError);  // the seal's CRC refuses the edit at load
  g2t::test::resealLibrary(bad);  // an edit with a valid seal (a crafted file) reaches the checks behind it
  EXPECT_THROW(loadLibrary(bad), std::invalid_argument);  // read whole: refused at load
  const schema::Library lazy = loadLibrary(bad, {}, onDemand());  // on demand: refused when read
  try {
    schema::withSamples(lazy, k);
    ADD_FAILURE() << "a damaged trajectory was accepted";
  } catch (const schema::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/primitives/traj_states["), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace g2t::runtime
