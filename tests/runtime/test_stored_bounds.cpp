// The heuristic's bound tables stored in a library (/bounds, issue 12): computed by the factory's code
// path, read back, used by a PlanningContext only when they are the tables its options give, and giving
// exactly the estimates and plans of tables computed at start-up.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "g2t/runtime/informed_heuristic.hpp"
#include "g2t/runtime/lateral_bound.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/planner_access.hpp"
#include "g2t/runtime/stored_tables.hpp"
#include "g2t/schema/format_error.hpp"
#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"
#include "stored_files.hpp"
#include "temp_dir.hpp"

namespace g2t::runtime {
namespace {

using test_files::writeResealed;
using test_files::wallWithGap;
using test_files::readFile;

TEST(StoredBounds, UsedAndIdenticalToComputedTables) {
  schema::Library lib = synth::makeSyntheticLibrary();
  const PlanningContext computed(lib);
  EXPECT_FALSE(computed.boundsStored());
  lib.bounds = storedBoundTable(lib);
  const g2t::testing::TempDir dir("g2t_stored_bounds");
  const std::string path = (dir / "stored.h5").string();
  schema::writeLibrary(lib, path);
  const schema::Library loaded = schema::readLibrary(path);
  ASSERT_TRUE(loaded.bounds.has_value());
  const PlanningContext stored(loaded);
  ASSERT_TRUE(stored.boundsStored());

  const InformedBounds& a = internal::Access::bounds(computed);
  const InformedBounds& b = internal::Access::bounds(stored);
  EXPECT_EQ(a.headingRate(), b.headingRate());
  ASSERT_TRUE(a.directional() && b.directional() && a.lateral() && b.lateral());
  EXPECT_EQ(a.directional()->table(), b.directional()->table());
  EXPECT_EQ(a.lateral()->tables(), b.lateral()->tables());
  EXPECT_EQ(a.lateral()->symmetric(), b.lateral()->symmetric());
  // Estimates from a spread of states agree exactly.
  const LatticeState goal{40, 20, 3, 1};
  for (int16_t h = 0; h < 16; h += 3) {
    for (int x = -60; x <= 60; x += 17) {
      const LatticeState from{x, -x / 2, h, static_cast<int16_t>(h % 3)};
      for (int last = 0; last < 3; ++last) {
        EXPECT_EQ(a.estimate(from, last, goal, 0), b.estimate(from, last, goal, 0));
      }
    }
  }
  Planner pa(computed), pb(stored);
  const OccupancyGrid grid = wallWithGap(0.25);
  const PlanResult ra = pa.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
  const PlanResult rb = pb.plan(grid, LatticeState{14, 30, 0, 1}, LatticeState{44, 30, 0, 1});
  ASSERT_EQ(ra.status, PlanStatus::kFound);
  EXPECT_EQ(rb.status, ra.status);
  EXPECT_EQ(rb.cost, ra.cost);
  EXPECT_EQ(rb.stats.expanded, ra.stats.expanded);
  EXPECT_EQ(rb.stats.evaluated_edges, ra.stats.evaluated_edges);
}

TEST(StoredBounds, IgnoredForOtherOptionsOrInputs) {
  schema::Library lib = synth::makeSyntheticLibrary();
  lib.bounds = storedBoundTable(lib);
  EXPECT_TRUE(PlanningContext(lib).boundsStored());
  ContextOptions fewer;
  fewer.informed.directions = 8;
  EXPECT_FALSE(PlanningContext(lib, fewer).boundsStored());
  ContextOptions narrower;
  narrower.informed.lateral_offset_cells = 32;
  EXPECT_FALSE(PlanningContext(lib, narrower).boundsStored());
  // Tables computed for other options are used by a context with those options.
  schema::Library other = synth::makeSyntheticLibrary();
  other.bounds = storedBoundTable(other, fewer);
  EXPECT_TRUE(PlanningContext(other, fewer).boundsStored());
  EXPECT_FALSE(PlanningContext(other).boundsStored());
  // A changed record of a kept primitive changes the key.
  schema::Library changed = lib;
  for (schema::Primitive& p : changed.primitives) {
    if (!p.reduced_away) {
      p.T += 1e-6;
      break;
    }
  }
  EXPECT_FALSE(PlanningContext(changed).boundsStored());
  schema::Library version = lib;
  version.bounds->version = kBoundTableVersion + 1;
  EXPECT_FALSE(PlanningContext(version).boundsStored());
}

TEST(StoredBounds, InconsistentTablesAreRefusedNamingTheObject) {
  schema::Library base = synth::makeSyntheticLibrary();
  base.bounds = storedBoundTable(base);
  const g2t::testing::TempDir dir("g2t_stored_bounds_bad");
  const std::string path = (dir / "bad.h5").string();
  auto refused = [&](const schema::Library& lib, const std::string& object) {
    try {
      schema::writeLibrary(lib, path);
      ADD_FAILURE() << "accepted; expected a complaint about " << object;
    } catch (const schema::FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(object), std::string::npos) << e.what();
    }
  };
  {
    schema::Library l = base;
    l.bounds->directional.pop_back();
    refused(l, "/bounds/directional");
  }
  {
    schema::Library l = base;
    l.bounds->lateral[7] = -1.0f;
    refused(l, "/bounds/lateral[7]");
  }
  {
    schema::Library l = base;
    l.bounds->heading_rate = -0.5;
    refused(l, "/bounds@heading_rate");
  }
}

TEST(StoredBounds, ADamagedValueFailsTheChecksum) {
  schema::Library lib = synth::makeSyntheticLibrary();
  lib.bounds = storedBoundTable(lib);
  const g2t::testing::TempDir dir("g2t_stored_bounds_sum");
  const std::string path = (dir / "lib.h5").string();
  schema::writeLibrary(lib, path);  // /bounds is stored contiguous at any deflate level
  std::string bytes = readFile(path);
  ASSERT_FALSE(bytes.empty());
  const std::vector<float>& d = lib.bounds->directional;
  const std::string needle(reinterpret_cast<const char*>(d.data()), d.size() * sizeof(float));
  const std::size_t at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos) << "directional dataset not found contiguous in the file";
  // A larger finite value: still a valid table, so only the checksum can tell.
  for (std::size_t i = 0; i < d.size(); ++i) {
    if (std::isfinite(d[i]) && d[i] > 1.0f) {
      const float bigger = d[i] + 1.0f;
      std::memcpy(bytes.data() + at + i * sizeof(float), &bigger, sizeof bigger);
      break;
    }
  }
  const std::string damaged = (dir / "damaged.h5").string();
  writeResealed(damaged, bytes);
  try {
    schema::readLibrary(damaged);
    ADD_FAILURE() << "a damaged bound value was accepted";
  } catch (const schema::FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("/bounds@checksum"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace g2t::runtime
