// Bitwise reproducibility: same Library -> same bytes; provenance-only changes stay inside provenance bytes.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cstdlib>
#include <set>
#include <thread>

#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"

namespace g2t::schema::test {
namespace {

TEST(SchemaDeterminism, SameLibrarySameBytesAcrossTimeAndHeapState) {
  const std::string dir = scratchDir("determinism_same");
  const Library lib = syntheticLibrary();
  for (int level : {0, 4}) {
    WriteOptions opt;
    opt.deflate_level = level;
    const std::string a = dir + "/a" + std::to_string(level) + ".h5";
    const std::string b = dir + "/b" + std::to_string(level) + ".h5";
    writeLibrary(lib, a, opt);
    writeLibrary(syntheticLibrary(3, 7, false), dir + "/other.h5", opt);  // disturb HDF5 and heap state
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));       // any timestamp would now differ
    writeLibrary(lib, b, opt);
    const auto ba = fileBytes(a), bb = fileBytes(b);
    ASSERT_FALSE(ba.empty());
    EXPECT_TRUE(ba == bb) << "deflate " << level << ": " << ba.size() << " vs " << bb.size() << " bytes";
  }
}

// Equal-length provenance strings and different solve times: the files have the same size and every
// differing byte is one of those string characters, belongs to a solve time or to a metadata checksum.
TEST(SchemaDeterminism, ProvenanceOnlyChangeTouchesOnlyProvenanceBytes) {
  const std::string dir = scratchDir("determinism_provenance");
  Library a = syntheticLibrary();
  Library b = a;
  a.provenance.host = "hostAAAA";
  b.provenance.host = "hostBBBB";
  a.provenance.start_time = "2024-01-01T00:00:0AZ";
  b.provenance.start_time = "2024-01-01T00:00:0BZ";
  a.provenance.config_text += "AA";
  b.provenance.config_text += "BB";
  for (std::size_t i = 0; i < b.ocps.size(); ++i) b.ocps[i].solve_time_s = 1000.0 + i;
  writeLibrary(a, dir + "/a.h5");
  writeLibrary(b, dir + "/b.h5");
  const auto fa = fileBytes(dir + "/a.h5"), fb = fileBytes(dir + "/b.h5");
  ASSERT_EQ(fa.size(), fb.size());
  std::size_t char_diffs = 0, other_diffs = 0;
  for (std::size_t i = 0; i < fa.size(); ++i) {
    if (fa[i] == fb[i]) continue;
    if (fa[i] == 'A' && fb[i] == 'B') ++char_diffs;
    else ++other_diffs;
  }
  EXPECT_EQ(char_diffs, 4u + 1u + 2u);
  // Otherwise only the float64 solve times, and the 4-byte checksums of the (at most two) metadata blocks
  // that hold the changed attributes (/provenance's dense attribute storage).
  EXPECT_LE(other_diffs, 8 * a.ocps.size() + 2 * 4);
  EXPECT_GT(other_diffs, 0u);
}

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// The comparison documented in schema/README.md.
TEST(SchemaDeterminism, H5diffExcludingProvenanceSeesNoDifference) {
  if (run("h5diff --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "h5diff not installed";
  const std::string dir = scratchDir("determinism_h5diff");
  Library a = syntheticLibrary();
  Library b = a;
  b.provenance.host = "another-host-with-a-longer-name";
  b.provenance.end_time = "2031-12-31T23:59:59Z";
  b.ocps[0].solve_time_s = 99.0;
  writeLibrary(a, dir + "/a.h5");
  writeLibrary(b, dir + "/b.h5");
  const std::string files = " " + dir + "/a.h5 " + dir + "/b.h5 > /dev/null 2>&1";
  EXPECT_EQ(run("h5diff --exclude-path /provenance" + files), 0);
  EXPECT_EQ(run("h5diff" + files), 1);
  Library c = a;
  c.primitives[3].cost += 1.0;
  writeLibrary(c, dir + "/b.h5");
  EXPECT_EQ(run("h5diff --exclude-path /provenance" + files), 1);
}

}  // namespace
}  // namespace g2t::schema::test
