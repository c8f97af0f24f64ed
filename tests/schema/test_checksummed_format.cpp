// Libraries are written in HDF5's checksummed (1.8) format, so that damaged metadata behind a valid seal (a
// crafted file) is refused by HDF5's checksums before HDF5 interprets it; the old unchecksummed format is
// refused before HDF5 parses a byte (schema/README.md, "The seal" and "HDF5 file format").
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "g2t/schema/library_io.hpp"
#include "raw_hdf5.hpp"
#include "reseal.hpp"
#include "synthetic_library.hpp"

namespace g2t::schema::test {
namespace {

constexpr std::size_t kSeal = 512;

int run(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// readLibrary(path) must throw FormatError naming the file, without printing; returns its message.
std::string rejection(const std::string& path) {
  ::testing::internal::CaptureStderr();
  std::string msg;
  try {
    readLibrary(path);
    msg = "<no exception>";
  } catch (const FormatError& e) {
    msg = e.what();
  } catch (const std::exception& e) {
    msg = std::string("<wrong exception type> ") + e.what();
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << path;
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  return msg;
}

/// Offsets of every occurrence of the 4-byte signature `sig` at or after the seal.
std::vector<std::size_t> find(const std::vector<char>& bytes, const char* sig) {
  std::vector<std::size_t> at;
  for (std::size_t i = kSeal; i + 4 <= bytes.size(); ++i) {
    if (std::memcmp(&bytes[i], sig, 4) == 0) at.push_back(i);
  }
  return at;
}

unsigned le(const std::vector<char>& b, std::size_t at, int n) {
  unsigned v = 0;
  for (int k = n - 1; k >= 0; --k) v = (v << 8) | static_cast<unsigned char>(b[at + static_cast<std::size_t>(k)]);
  return v;
}

/// A byte in the middle of the messages of the version-2 object header at `at` (format spec: signature,
/// version, flags, optional times and phase-change values, chunk-0 size in 1 << (flags & 3) bytes).
std::size_t insideObjectHeader(const std::vector<char>& b, std::size_t at) {
  const unsigned flags = static_cast<unsigned char>(b[at + 5]);
  std::size_t p = at + 6 + ((flags & 0x20) ? 16 : 0) + ((flags & 0x10) ? 4 : 0);
  const int size_bytes = 1 << (flags & 3);
  const unsigned chunk = le(b, p, size_bytes);
  return p + static_cast<std::size_t>(size_bytes) + chunk / 2;
}

TEST(SchemaFormat, WrittenInTheChecksummedFormatAndReadByHdf5Tools) {
  const std::string dir = scratchDir("format_written");
  const std::string p = dir + "/lib.h5";
  writeLibrary(syntheticLibrary(), p);
  const auto b = fileBytes(p);
  ASSERT_GT(b.size(), kSeal + 16);
  EXPECT_EQ(std::string(b.data(), 18), "g2t-library-seal 1");
  EXPECT_EQ(std::string(&b[kSeal], 8), std::string("\x89HDF\r\n\x1a\n", 8));
  EXPECT_EQ(static_cast<int>(b[kSeal + 8]), 2) << "superblock version";
  EXPECT_FALSE(find(b, "OHDR").empty());  // version-2 object headers
  if (run("h5dump --version > /dev/null 2>&1") != 0) GTEST_SKIP() << "h5dump not installed";
  EXPECT_EQ(run("h5dump -H " + p + " > /dev/null 2>&1"), 0);
  EXPECT_EQ(run("h5dump -d /primitives/cost " + p + " > /dev/null 2>&1"), 0);
  EXPECT_EQ(run("h5ls -r " + p + " > /dev/null 2>&1"), 0);
}

// The old format limited an attribute to 64 KiB; in this one a larger attribute goes to dense storage.
TEST(SchemaFormat, TextAttributesAbove64KiBRoundTrip) {
  const std::string dir = scratchDir("format_large_attribute");
  Library lib = syntheticLibrary();
  lib.vehicle.name = std::string(100000, 'n');
  writeLibrary(lib, dir + "/lib.h5");
  EXPECT_EQ(readLibrary(dir + "/lib.h5").vehicle.name, lib.vehicle.name);
}

// One changed byte inside any object header or fractal-heap / B-tree block (behind a valid seal, as in a
// crafted file) is refused through HDF5's metadata checksum: a FormatError, nothing printed.
TEST(SchemaFormat, DamageInsideAnyMetadataBlockIsAFormatError) {
  const std::string dir = scratchDir("format_metadata");
  const std::string valid = dir + "/valid.h5";
  writeLibrary(syntheticLibrary(1, 6, true), valid);
  const auto bytes = fileBytes(valid);
  std::vector<std::pair<std::string, std::size_t>> targets;
  for (std::size_t at : find(bytes, "OHDR")) targets.emplace_back("OHDR", insideObjectHeader(bytes, at));
  for (const char* sig : {"FRHP", "FHDB", "FHIB", "BTHD", "BTLF", "BTIN"}) {
    for (std::size_t at : find(bytes, sig)) targets.emplace_back(sig, at + 6);
  }
  ASSERT_GT(targets.size(), 40u);
  int checksum_messages = 0;
  for (const auto& [sig, at] : targets) {
    auto damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x5a);
    const std::string p = dir + "/damaged.h5";
    writeBytes(p, damaged);
    g2t::test::resealLibrary(p);
    const std::string msg = rejection(p);
    EXPECT_EQ(msg.find("<no exception>"), std::string::npos) << sig << " at byte " << at;
    if (msg.find("checksum") != std::string::npos) ++checksum_messages;
  }
  EXPECT_GT(checksum_messages, 0);
}

/// The attribute message named `name` of a version-3 attribute message (dense attribute storage of the
/// 1.8 format: version 3, flags, name size, datatype size, dataspace size, encoding, then the name).
std::size_t attributeMessage(const std::vector<char>& b, const std::string& name) {
  const std::string z = name + '\0';
  for (std::size_t i = kSeal + 9; i + z.size() <= b.size(); ++i) {
    if (std::memcmp(&b[i], z.data(), z.size()) == 0 && b[i - 9] == 3 && le(b, i - 7, 2) == z.size()) return i - 9;
  }
  return 0;
}

// The two inputs that crashed HDF5 1.10.8 (fuzz/regressions/library_sealed/crash-*, old format: a damaged
// dataspace size and name in an attribute message of /vehicle) re-made in this format: the same damage to
// the same attribute message, resealed. HDF5 refuses the block by its checksum.
TEST(SchemaFormat, KnownHdf5CrashDamageRemadeInThisFormatIsRefused) {
  const std::string dir = scratchDir("format_crashes");
  const std::string valid = dir + "/valid.h5";
  writeLibrary(syntheticLibrary(), valid);
  const auto bytes = fileBytes(valid);
  struct Damage {
    const char* attribute;
    unsigned dataspace_size;
    std::vector<unsigned char> name_start;
  };
  const Damage damages[] = {{"footprint_dolly_x_max.description", 0xffff, {'e'}},          // crash-8cccc832...
                            {"footprint_truck_x_min.description", 0xfff5, {0x99, 0x90}}};  // crash-8a547480...
  for (const Damage& d : damages) {
    const std::size_t m = attributeMessage(bytes, d.attribute);
    ASSERT_GT(m, 0u) << d.attribute;
    auto damaged = bytes;
    damaged[m + 6] = static_cast<char>(d.dataspace_size & 0xff);
    damaged[m + 7] = static_cast<char>(d.dataspace_size >> 8);
    for (std::size_t k = 0; k < d.name_start.size(); ++k) damaged[m + 9 + k] = static_cast<char>(d.name_start[k]);
    const std::string p = dir + "/remade.h5";
    writeBytes(p, damaged);
    g2t::test::resealLibrary(p);
    const std::string msg = rejection(p);
    EXPECT_NE(msg.find("/vehicle"), std::string::npos) << d.attribute << ": " << msg;
    EXPECT_NE(msg.find("checksum"), std::string::npos) << d.attribute << ": " << msg;
  }
}

// Old-format files (superblock 0) are refused before HDF5 parses them, with the reason and the remedy:
// a foreign one, and the two real crash inputs sealed as a crafted file would be.
TEST(SchemaFormat, OldFormatIsRefusedWithAClearMessage) {
  const std::string dir = scratchDir("format_old");
  const std::string p = dir + "/old.h5";
  writeForeignHdf5(p, "g2t-primitive-library", /*seal=*/true, /*old_format=*/true);
  std::string msg = rejection(p);
  EXPECT_NE(msg.find("HDF5 superblock version 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rebuild the library"), std::string::npos) << msg;
  const std::filesystem::path crashes = std::filesystem::path(G2T_SOURCE_DIR) / "fuzz/regressions/library_sealed";
  int seen = 0;
  for (const auto& e : std::filesystem::directory_iterator(crashes)) {
    const std::string name = e.path().filename().string();
    if (name.rfind("crash-", 0) != 0) continue;
    auto b = fileBytes(e.path().string());
    b.insert(b.begin(), kSeal, '\0');
    const std::string q = dir + "/" + name + ".h5";
    writeBytes(q, b);
    g2t::test::resealLibrary(q);
    msg = rejection(q);
    EXPECT_NE(msg.find("HDF5 superblock version 0"), std::string::npos) << name << ": " << msg;
    ++seen;
  }
  EXPECT_EQ(seen, 2);
}

}  // namespace
}  // namespace g2t::schema::test
