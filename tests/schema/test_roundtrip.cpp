// Round trip: everything written reads back bit-exactly; ReadOptions skip what they say; compression sizes.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstring>

#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"

namespace g2t::schema::test {
namespace {

TEST(SchemaRoundTrip, AllFieldsBitExactWithAndWithoutCompression) {
  const std::string dir = scratchDir("roundtrip_all");
  const Library lib = syntheticLibrary();
  ASSERT_TRUE(lib.heuristic.has_value());
  for (int level : {0, 4}) {
    const std::string path = dir + "/lib" + std::to_string(level) + ".h5";
    WriteOptions opt;
    opt.deflate_level = level;
    writeLibrary(lib, path, opt);
    const Library back = readLibrary(path);
    EXPECT_EQ(firstDifference(lib, back), "") << "deflate level " << level;
  }
}

TEST(SchemaRoundTrip, HeuristicInPlaceMapsTheStoredTableOrReadsIt) {
  const std::string dir = scratchDir("roundtrip_in_place");
  const Library lib = syntheticLibrary();
  ReadOptions in_place;
  in_place.heuristic_in_place = true;
  for (int level : {0, 4}) {
    const std::string path = dir + "/lib" + std::to_string(level) + ".h5";
    WriteOptions opt;
    opt.deflate_level = level;
    writeLibrary(lib, path, opt);
    const Library back = readLibrary(path, in_place);
    ASSERT_TRUE(back.heuristic.has_value());
    // Contiguous and unfiltered: mapped, nothing copied; compressed: read as usual.
    EXPECT_EQ(back.heuristic->mapped != nullptr, level == 0) << "deflate level " << level;
    EXPECT_EQ(back.heuristic->cost.empty(), level == 0) << "deflate level " << level;
    EXPECT_EQ(firstDifference(lib, back), "") << "deflate level " << level;
  }
  // An in-memory image is always read.
  const std::string contiguous = dir + "/lib0.h5";
  const std::vector<char> bytes = fileBytes(contiguous);
  const Library image = readLibraryImage(bytes.data(), bytes.size(), "image", in_place);
  EXPECT_EQ(image.heuristic->mapped, nullptr);
  EXPECT_EQ(firstDifference(lib, image), "");
  // A copy of the table keeps the mapping after its Library is gone; a mapped table writes back as it was.
  HeuristicTable kept;
  {
    const Library back = readLibrary(contiguous, in_place);
    kept = *back.heuristic;
    writeLibrary(back, dir + "/rewritten.h5");
  }
  ASSERT_NE(kept.mapped, nullptr);
  ASSERT_EQ(kept.valueCount(), lib.heuristic->cost.size());
  EXPECT_EQ(std::memcmp(kept.valueBytes(), lib.heuristic->cost.data(), kept.valueCount() * sizeof(float)), 0);
  EXPECT_EQ(firstDifference(lib, readLibrary(dir + "/rewritten.h5")), "");
}

TEST(SchemaRoundTrip, DifferenceDetectorSeesADifference) {
  // Guards the comparison used above: a one-ulp change in one sample must be reported.
  const Library a = syntheticLibrary();
  Library b = a;
  b.primitives[7].states[12] = std::nextafter(b.primitives[7].states[12], 1e9);
  EXPECT_NE(firstDifference(a, b), "");
  // ... and so must the reduction's traceability fields.
  Library c = a;
  c.primitives[3].replaced_by = {1, 2};
  EXPECT_NE(firstDifference(a, c).find("replaced_by"), std::string::npos) << firstDifference(a, c);
  Library e = a;
  e.heuristic->cost_cap_m = std::nextafter(e.heuristic->cost_cap_m, 1e9);
  EXPECT_NE(firstDifference(a, e).find("cost_cap_m"), std::string::npos) << firstDifference(a, e);
}

TEST(SchemaRoundTrip, NoHeuristicAndEmptyTables) {
  const std::string dir = scratchDir("roundtrip_empty");
  Library lib = syntheticLibrary(1, 5, false);
  writeLibrary(lib, dir + "/noheur.h5");
  const Library back = readLibrary(dir + "/noheur.h5");
  EXPECT_FALSE(back.heuristic.has_value());
  EXPECT_EQ(firstDifference(lib, back), "");

  lib.primitives.clear();
  lib.ocps.clear();
  writeLibrary(lib, dir + "/empty.h5");
  const Library empty = readLibrary(dir + "/empty.h5");
  EXPECT_TRUE(empty.primitives.empty());
  EXPECT_EQ(firstDifference(lib, empty), "");
}

TEST(SchemaRoundTrip, RuntimeOptionsSkipOcpsOnly) {
  const std::string dir = scratchDir("roundtrip_runtime");
  const Library lib = syntheticLibrary();
  writeLibrary(lib, dir + "/lib.h5");
  Library back = readLibrary(dir + "/lib.h5", ReadOptions::runtime());
  EXPECT_TRUE(back.ocps.empty());
  ASSERT_FALSE(back.primitives.empty());
  EXPECT_FALSE(back.primitives[0].t.empty());
  back.ocps = lib.ocps;
  EXPECT_EQ(firstDifference(lib, back), "");
}

TEST(SchemaRoundTrip, SkipTrajectoriesAndHeuristic) {
  const std::string dir = scratchDir("roundtrip_skip");
  const Library lib = syntheticLibrary();
  writeLibrary(lib, dir + "/lib.h5");
  ReadOptions opt;
  opt.load_trajectories = false;
  opt.load_heuristic = false;
  Library back = readLibrary(dir + "/lib.h5", opt);
  EXPECT_FALSE(back.heuristic.has_value());
  ASSERT_EQ(back.primitives.size(), lib.primitives.size());
  for (std::size_t i = 0; i < back.primitives.size(); ++i) {
    EXPECT_TRUE(back.primitives[i].t.empty() && back.primitives[i].states.empty() && back.primitives[i].u.empty());
    back.primitives[i].t = lib.primitives[i].t;
    back.primitives[i].states = lib.primitives[i].states;
    back.primitives[i].u = lib.primitives[i].u;
  }
  back.heuristic = lib.heuristic;
  EXPECT_EQ(firstDifference(lib, back), "");
}

// A paper-sized library (|P| ~ 4096, 100 samples each): sizes and times with and without compression.
TEST(SchemaRoundTrip, CompressionSizesOfAPaperSizedLibrary) {
  const std::string dir = scratchDir("roundtrip_sizes");
  const Library lib = syntheticLibrary(86, 100, true);
  std::uintmax_t size0 = 0, size4 = 0;
  for (int level : {0, 1, 4, 9}) {
    const std::string path = dir + "/lib" + std::to_string(level) + ".h5";
    WriteOptions opt;
    opt.deflate_level = level;
    const auto t0 = std::chrono::steady_clock::now();
    writeLibrary(lib, path, opt);
    const auto t1 = std::chrono::steady_clock::now();
    const Library back = readLibrary(path, ReadOptions::runtime());
    const auto t2 = std::chrono::steady_clock::now();
    const std::uintmax_t size = fileBytes(path).size();
    std::printf("deflate %d: %zu primitives, %ju bytes, write %.0f ms, read %.0f ms\n", level, lib.primitives.size(),
                size, std::chrono::duration<double, std::milli>(t1 - t0).count(),
                std::chrono::duration<double, std::milli>(t2 - t1).count());
    ASSERT_EQ(back.primitives.size(), lib.primitives.size());
    EXPECT_EQ(back.primitives.back().states, lib.primitives.back().states);
    if (level == 0) size0 = size;
    if (level == 4) size4 = size;
  }
  EXPECT_LT(size4, size0);
}

}  // namespace
}  // namespace g2t::schema::test
