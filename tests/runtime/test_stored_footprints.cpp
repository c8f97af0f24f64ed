// The swept-footprint table stored in a library (/footprints, issue 12): written by the factory's code
// path, read back, used in place by a PlanningContext only when it is the table the context's options
// give, and giving exactly the plans and checks of a table built at start-up.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "g2t/runtime/stored_tables.hpp"
#include "g2t/runtime/swept_footprint.hpp"
#include "g2t/schema/format_error.hpp"
#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"
#include "stored_files.hpp"
#include "temp_dir.hpp"

namespace g2t::runtime {
namespace {

using test_files::writeResealed;
using test_files::wallWithGap;

schema::Library readBack(const schema::Library& lib, const g2t::testing::TempDir& dir) {
  const std::string path = (dir / "stored.h5").string();
  schema::writeLibrary(lib, path);
  return schema::readLibrary(path);
}

TEST(StoredFootprints, UsedInPlaceAndIdenticalToABuiltTable) {
  schema::Library lib = synth::makeSyntheticLibrary();
  const PlanningContext built(lib);  // no stored table: built at construction
  EXPECT_FALSE(built.footprintsStored());
  lib.footprints = storedFootprintTable(lib);
  const g2t::testing::TempDir dir("g2t_stored_fp");
  const schema::Library loaded = readBack(lib, dir);
  ASSERT_TRUE(loaded.footprints.has_value());
  const PlanningContext stored(loaded);
  ASSERT_TRUE(stored.footprintsStored());
  EXPECT_EQ(stored.checkerResolution(), built.checkerResolution());

  // Every motion's and standing rig's cells agree with the table built from the library.
  const SweptFootprints& a = internal::Access::footprints(built);
  const SweptFootprints& b = internal::Access::footprints(stored);
  ASSERT_EQ(a.motionCount(), b.motionCount());
  EXPECT_EQ(a.totalCells(), b.totalCells());
  EXPECT_EQ(a.totalRuns(), b.totalRuns());
  EXPECT_EQ(a.totalBlocks(), b.totalBlocks());
  for (uint32_t m = 0; m < a.motionCount(); ++m) {
    ASSERT_EQ(a.motionRunsEnd(m) - a.motionRunsBegin(m), b.motionRunsEnd(m) - b.motionRunsBegin(m)) << m;
    for (auto p = a.motionRunsBegin(m), q = b.motionRunsBegin(m); p != a.motionRunsEnd(m); ++p, ++q) {
      ASSERT_TRUE(p->dy == q->dy && p->dx_begin == q->dx_begin && p->dx_end == q->dx_end) << m;
    }
  }

  // Plans on a map at the checker resolution and on a finer offset one: same status, cost, expansions.
  Planner pa(built), pb(stored);
  for (const double res : {0.25, 0.1}) {
    const OccupancyGrid grid = wallWithGap(res);
    const PlanResult ra = pa.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
    const PlanResult rb = pb.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
    ASSERT_EQ(ra.status, PlanStatus::kFound) << res;
    EXPECT_EQ(rb.status, ra.status);
    EXPECT_EQ(rb.cost, ra.cost);
    EXPECT_EQ(rb.stats.expanded, ra.stats.expanded);
    EXPECT_EQ(rb.stats.evaluated_edges, ra.stats.evaluated_edges);
    EXPECT_EQ(rb.motions.size(), ra.motions.size());
  }
}

TEST(StoredFootprints, IgnoredForOtherOptionsOrInputs) {
  schema::Library lib = synth::makeSyntheticLibrary();
  lib.footprints = storedFootprintTable(lib);
  ContextOptions margin;
  margin.footprint.margin_m = 0.5;  // another table: built, the stored one is not used
  EXPECT_FALSE(PlanningContext(lib, margin).footprintsStored());
  ContextOptions fine;
  fine.checker_resolution_m = lib.lattice.resolution_m / 4;
  EXPECT_FALSE(PlanningContext(lib, fine).footprintsStored());
  EXPECT_TRUE(PlanningContext(lib).footprintsStored());
  // A changed sample of a kept primitive keeps the key (the key covers the trajectory's record, not its
  // samples - a planner reading samples on demand has none; `lattice-factory verify` rebuilds the table)...
  for (schema::Primitive& p : lib.primitives) {
    if (!p.reduced_away && p.samples() > 2) {
      p.states[7 * 1 + 1] += 1e-6;  // y3 of sample 1
      break;
    }
  }
  EXPECT_TRUE(PlanningContext(lib).footprintsStored());
  // ... a changed record of its trajectory does not: the table is rebuilt, not trusted.
  for (schema::Primitive& p : lib.primitives) {
    if (!p.reduced_away) {
      p.T += 1e-6;
      break;
    }
  }
  EXPECT_FALSE(PlanningContext(lib).footprintsStored());
  // Another table layout version is not used either.
  schema::Library other = synth::makeSyntheticLibrary();
  other.footprints = storedFootprintTable(other);
  other.footprints->version = kFootprintTableVersion + 1;
  EXPECT_FALSE(PlanningContext(other).footprintsStored());
}

TEST(StoredFootprints, InconsistentTablesAreRefusedNamingTheDataset) {
  const schema::Library base = [] {
    schema::Library l = synth::makeSyntheticLibrary();
    l.footprints = storedFootprintTable(l);
    return l;
  }();
  const g2t::testing::TempDir dir("g2t_stored_fp_bad");
  const std::string path = (dir / "bad.h5").string();
  auto refused = [&](schema::Library lib, const std::string& object) {
    try {
      schema::writeLibrary(lib, path);
      ADD_FAILURE() << "accepted; expected a complaint about " << object;
    } catch (const schema::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(object), std::string::npos) << e.what();
    }
  };
  {
    schema::Library l = base;  // a run outside its footprint's box
    l.footprints->runs[l.footprints->run_offset[3]].dx_end = static_cast<int16_t>(l.footprints->box[3].max_dx + 5);
    refused(l, "/footprints/runs[");
  }
  {
    schema::Library l = base;  // a block whose runs reach past the table
    l.footprints->blocks.back().run_count = 60000;
    refused(l, "/footprints/block_run_begin[");
  }
  {
    schema::Library l = base;  // one footprint missing
    l.footprints->box.pop_back();
    refused(l, "/footprints/box");
  }
  {
    schema::Library l = base;
    l.footprints->run_offset.back() += 1;
    refused(l, "/footprints/run_offset[");
  }
}

TEST(StoredFootprints, ADamagedValueFailsTheChecksum) {
  schema::Library lib = synth::makeSyntheticLibrary();
  lib.footprints = storedFootprintTable(lib);
  schema::WriteOptions raw;
  raw.deflate_level = 0;
  const g2t::testing::TempDir dir("g2t_stored_fp_sum");
  const std::string path = (dir / "lib.h5").string();
  schema::writeLibrary(lib, path, raw);
  // Find the stored box rows of footprint 0 in the file and change max_dx by one: still a valid table
  // (the run bounds stay inside the larger box), so only the checksum can tell.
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
  const std::vector<schema::CellBox>& box = lib.footprints->box;
  const std::string needle(reinterpret_cast<const char*>(box.data()), box.size() * sizeof(schema::CellBox));
  const std::size_t at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos) << "box dataset not found contiguous in the file";
  int32_t max_dx = 0;
  std::memcpy(&max_dx, bytes.data() + at + sizeof(int32_t), sizeof max_dx);
  ++max_dx;
  std::memcpy(bytes.data() + at + sizeof(int32_t), &max_dx, sizeof max_dx);
  const std::string damaged = (dir / "damaged.h5").string();
  writeResealed(damaged, bytes);
  try {
    schema::readLibrary(damaged);
    ADD_FAILURE() << "a damaged footprint value was accepted";
  } catch (const schema::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/footprints@checksum"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace g2t::runtime
