// The reduction's traceability fields: Primitive::replaced_by (/primitives/replaced_by_offset +
// /primitives/replaced_by) and HeuristicTable::cost_cap_m (/heuristic@cost_cap_m) round-trip exactly,
// deterministically, are optional on read (older files) and are validated on write and read.
#include <gtest/gtest.h>

#include "g2t/schema/library_io.hpp"
#include "raw_hdf5.hpp"
#include "synthetic_library.hpp"

namespace g2t::schema::test {
namespace {

// The synthetic library with a kept twin appended for every reduced primitive, each reduced primitive
// replaced by its twin (a valid one-element chain) and a cost cap on the table.
Library withReplacements() {
  Library lib = syntheticLibrary(4);  // primitive j of each start is reduced when j % 4 == 3
  const std::size_t n = lib.primitives.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!lib.primitives[i].reduced_away) continue;
    Primitive twin = lib.primitives[i];
    twin.reduced_away = false;
    lib.primitives.push_back(twin);
    lib.primitives[i].replaced_by = {static_cast<int32_t>(lib.primitives.size() - 1)};
  }
  lib.heuristic->cost_cap_m = 12.5;
  return lib;
}

TEST(SchemaReplacement, RoundTripsExactlyAndDeterministically) {
  const std::string dir = scratchDir("replacement_roundtrip");
  const Library lib = withReplacements();
  int with = 0;
  for (const Primitive& p : lib.primitives) with += !p.replaced_by.empty();
  ASSERT_GT(with, 2);
  for (int level : {0, 4}) {
    WriteOptions opt;
    opt.deflate_level = level;
    const std::string a = dir + "/a" + std::to_string(level) + ".h5", b = dir + "/b" + std::to_string(level) + ".h5";
    writeLibrary(lib, a, opt);
    writeLibrary(lib, b, opt);
    EXPECT_EQ(fileBytes(a), fileBytes(b)) << "not deterministic";
    const Library back = readLibrary(a);
    EXPECT_EQ(firstDifference(lib, back), "");
    ASSERT_EQ(back.primitives.size(), lib.primitives.size());
    for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
      EXPECT_EQ(back.primitives[i].replaced_by, lib.primitives[i].replaced_by) << "primitive " << i;
    }
    ASSERT_TRUE(back.heuristic.has_value());
    EXPECT_EQ(back.heuristic->cost_cap_m, 12.5);
  }
}

TEST(SchemaReplacement, OptionalOnRead) {
  const std::string dir = scratchDir("replacement_optional");
  const std::string p = dir + "/old.h5";
  writeLibrary(syntheticLibrary(), p);
  deleteLink(p, "/primitives/replaced_by_offset");
  deleteLink(p, "/primitives/replaced_by");
  ASSERT_NE(syntheticLibrary().heuristic->cost_cap_m, 0.0);  // else the check below could not fail
  deleteAttr(p, "/heuristic", "cost_cap_m");
  const Library back = readLibrary(p);
  for (const Primitive& q : back.primitives) EXPECT_TRUE(q.replaced_by.empty());
  EXPECT_EQ(back.heuristic->cost_cap_m, 0.0);
}

TEST(SchemaReplacement, InvalidReplacementsAreRejected) {
  const std::string dir = scratchDir("replacement_invalid");
  const Library good = withReplacements();
  std::size_t reduced = 0;
  while (reduced < good.primitives.size() && good.primitives[reduced].replaced_by.empty()) ++reduced;
  ASSERT_LT(reduced, good.primitives.size());
  auto rejectWrite = [&](Library lib, const std::string& part) {
    try {
      writeLibrary(lib, dir + "/bad.h5");
      ADD_FAILURE() << "accepted: " << part;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  Library lib = good;
  lib.primitives[reduced].replaced_by = {static_cast<int32_t>(lib.primitives.size())};
  rejectWrite(lib, "out of range");
  lib = good;
  lib.primitives[reduced].replaced_by.push_back(lib.primitives[reduced].replaced_by[0]);  // overshoots the end
  rejectWrite(lib, "does not");
  lib = good;
  lib.primitives[reduced].reduced_away = false;
  rejectWrite(lib, "not reduced_away");
  lib = good;
  lib.primitives[static_cast<std::size_t>(lib.primitives[reduced].replaced_by[0])].reduced_away = true;
  rejectWrite(lib, "reduced away");
  lib = good;
  lib.heuristic->cost_cap_m = -1;
  rejectWrite(lib, "/heuristic@cost_cap_m");

  // Damaged files: an offset past the entries, an entry pointing nowhere.
  const std::string p = dir + "/good.h5";
  writeLibrary(good, p);
  auto rejectRead = [&](const std::string& file, const std::string& part) {
    try {
      readLibrary(file);
      ADD_FAILURE() << "accepted: " << part;
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const std::string q1 = dir + "/offset.h5";
  writeBytes(q1, fileBytes(p));
  overwrite<uint64_t>(q1, "/primitives/replaced_by_offset", good.primitives.size(), 1u << 20);
  rejectRead(q1, "/primitives/replaced_by_offset");
  const std::string q2 = dir + "/entry.h5";
  writeBytes(q2, fileBytes(p));
  overwrite<int32_t>(q2, "/primitives/replaced_by", 0, -5);
  rejectRead(q2, "/primitives/replaced_by");
}

}  // namespace
}  // namespace g2t::schema::test
