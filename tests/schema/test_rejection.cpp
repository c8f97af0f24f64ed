// readLibrary() rejects every corrupt, truncated or foreign file with a FormatError naming the problem,
// and HDF5 prints nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>

#include "g2t/schema/library_io.hpp"
#include "raw_hdf5.hpp"
#include "reseal.hpp"
#include "synthetic_library.hpp"

namespace g2t::schema::test {
namespace {

class SchemaRejection : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = scratchDir(std::string("reject_") + info->name());
    lib_ = syntheticLibrary();
    valid_ = dir_ + "/valid.h5";
    writeLibrary(lib_, valid_);
  }
  /// A copy of the valid file to damage.
  std::string copy(const std::string& name) {
    const std::string p = dir_ + "/" + name;
    writeBytes(p, fileBytes(valid_));
    return p;
  }
  /// readLibrary(path) must throw FormatError without printing; returns its message.
  static std::string rejection(const std::string& path, const ReadOptions& opt = {}) {
    ::testing::internal::CaptureStderr();
    std::string msg;
    try {
      readLibrary(path, opt);
      msg = "<no exception>";
    } catch (const FormatError& e) {
      msg = e.what();
    } catch (const std::exception& e) {
      msg = std::string("<wrong exception type> ") + e.what();
    }
    const std::string err = ::testing::internal::GetCapturedStderr();
    EXPECT_EQ(err, "") << "stderr output while reading " << path;
    EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the file: " << msg;
    return msg;
  }
  std::string dir_, valid_;
  Library lib_;
};

#define EXPECT_CONTAINS(msg, part) EXPECT_NE((msg).find(part), std::string::npos) << (msg)

TEST_F(SchemaRejection, NonexistentFile) { EXPECT_CONTAINS(rejection(dir_ + "/missing.h5"), "No such file"); }

TEST_F(SchemaRejection, EmptyFile) {
  writeBytes(dir_ + "/empty.h5", {});
  EXPECT_CONTAINS(rejection(dir_ + "/empty.h5"), "empty file");
}

TEST_F(SchemaRejection, TextFile) {
  std::ofstream(dir_ + "/text.h5") << "lattice:\n  headings: 16\n";
  EXPECT_CONTAINS(rejection(dir_ + "/text.h5"), "/(seal): shorter than the 512-byte seal");
  // A valid seal over bytes that are not HDF5: refused by the signature check, not by HDF5's parser.
  std::ofstream(dir_ + "/sealed_text.h5", std::ios::binary) << std::string(512, '\0') << "lattice:\n  headings: 16\n";
  g2t::test::resealLibrary(dir_ + "/sealed_text.h5");
  EXPECT_CONTAINS(rejection(dir_ + "/sealed_text.h5"), "not an HDF5 file");
}

TEST_F(SchemaRejection, DamagedSealHeaderIsRefused) {
  const auto bytes = fileBytes(valid_);
  for (std::size_t at : {std::size_t{0}, std::size_t{20}, std::size_t{27}, std::size_t{40}, std::size_t{300}}) {
    auto damaged = bytes;
    damaged[at] = static_cast<char>(damaged[at] ^ 0x01);
    const std::string p = dir_ + "/seal" + std::to_string(at) + ".h5";
    writeBytes(p, damaged);
    EXPECT_CONTAINS(rejection(p), "/(seal)");
  }
}

TEST_F(SchemaRejection, TruncatedCopies) {
  const auto bytes = fileBytes(valid_);
  ASSERT_GT(bytes.size(), 4000u);
  for (std::size_t cut : {std::size_t{1}, std::size_t{8}, std::size_t{96}, std::size_t{800}, bytes.size() / 4,
                          bytes.size() / 2, bytes.size() - 100, bytes.size() - 1}) {
    const std::string p = dir_ + "/cut" + std::to_string(cut) + ".h5";
    writeBytes(p, std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(cut)));
    const std::string msg = rejection(p);
    EXPECT_CONTAINS(msg, "/(seal)");
    EXPECT_TRUE(msg.find("truncated") != std::string::npos || msg.find("shorter than the 512-byte seal") != std::string::npos ||
                msg.find("damaged seal header") != std::string::npos)
        << "cut at " << cut << ": " << msg;
    // Resealed, the cut reaches HDF5 and the layout checks, which must refuse it too.
    if (cut < 512) continue;
    g2t::test::resealLibrary(p);
    const std::string inner = rejection(p);
    EXPECT_TRUE(inner.find("truncated") != std::string::npos || inner.find("not an HDF5 file") != std::string::npos)
        << "resealed cut at " << cut << ": " << inner;
  }
}

TEST_F(SchemaRejection, ForeignHdf5WithoutFormat) {
  writeForeignHdf5(dir_ + "/foreign.h5");
  EXPECT_CONTAINS(rejection(dir_ + "/foreign.h5"), "/(seal): no g2t library seal");
  writeForeignHdf5(dir_ + "/foreign.h5", "", /*seal=*/true);
  const std::string msg = rejection(dir_ + "/foreign.h5");
  EXPECT_CONTAINS(msg, "/@format");
  EXPECT_CONTAINS(msg, "not a g2t primitive library");
}

TEST_F(SchemaRejection, ForeignHdf5WithOtherFormat) {
  writeForeignHdf5(dir_ + "/foreign.h5", "some-other-format", /*seal=*/true);
  EXPECT_CONTAINS(rejection(dir_ + "/foreign.h5"), "'some-other-format'");
}

TEST_F(SchemaRejection, WrongSchemaVersionNamesBothVersions) {
  const std::string p = copy("v2.h5");
  setRootInt(p, "schema_version", kSchemaVersion + 1);
  const std::string msg = rejection(p);
  EXPECT_CONTAINS(msg, "schema_version " + std::to_string(kSchemaVersion + 1));
  EXPECT_CONTAINS(msg, "schema_version " + std::to_string(kSchemaVersion) + " only");
}

TEST_F(SchemaRejection, HeadingIndexOutOfRange) {
  const std::string p = copy("bad_heading.h5");
  overwrite<int32_t>(p, "/primitives/end_heading", 3, 16);
  const std::string msg = rejection(p);
  EXPECT_CONTAINS(msg, "/primitives/end_heading[3]");
  EXPECT_CONTAINS(msg, "out of range [0, 16)");
}

TEST_F(SchemaRejection, AlphaSymmetryAndOcpIndicesOutOfRange) {
  std::string p = copy("bad_alpha.h5");
  overwrite<int32_t>(p, "/primitives/start_alpha", 0, -1);
  EXPECT_CONTAINS(rejection(p), "/primitives/start_alpha[0]");
  p = copy("bad_symmetry.h5");
  overwrite<int8_t>(p, "/primitives/symmetry", 2, 8);
  EXPECT_CONTAINS(rejection(p), "/primitives/symmetry[2]");
  p = copy("bad_ocp.h5");
  overwrite<int32_t>(p, "/primitives/ocp", 1, static_cast<int32_t>(lib_.ocps.size()));
  EXPECT_CONTAINS(rejection(p), "/primitives/ocp[1]");
  // Also when the OCP records themselves are not loaded.
  EXPECT_CONTAINS(rejection(p, ReadOptions::runtime()), "/primitives/ocp[1]");
}

TEST_F(SchemaRejection, EnumValuesOutOfRange) {
  std::string p = copy("bad_direction.h5");
  overwrite<int8_t>(p, "/primitives/direction", 4, 7);
  EXPECT_CONTAINS(rejection(p), "/primitives/direction[4]");
  p = copy("bad_status.h5");
  overwrite<int8_t>(p, "/ocps/status", 2, 9);
  EXPECT_CONTAINS(rejection(p), "/ocps/status[2]");
}

TEST_F(SchemaRejection, TrajOffsetDecreasing) {
  const std::string p = copy("offset_decreasing.h5");
  overwrite<uint64_t>(p, "/primitives/traj_offset", 2, 3);  // offset[1] = 12 samples
  const std::string msg = rejection(p);
  EXPECT_CONTAINS(msg, "/primitives/traj_offset[2]");
  EXPECT_CONTAINS(msg, "must not decrease");
}

TEST_F(SchemaRejection, TrajOffsetNotEndingAtSampleCount) {
  const std::string p = copy("offset_end.h5");
  const std::size_t P = lib_.primitives.size();
  overwrite<uint64_t>(p, "/primitives/traj_offset", P, 5);
  overwrite<uint64_t>(p, "/primitives/traj_offset", P, 12 * P + 1);
  const std::string msg = rejection(p);
  EXPECT_CONTAINS(msg, "/primitives/traj_offset[" + std::to_string(P) + "]");
  EXPECT_CONTAINS(msg, "does not equal");
}

TEST_F(SchemaRejection, ColumnLengthMismatch) {
  const std::string p = copy("short_column.h5");
  replaceDataset(p, "/primitives/cost", H5T_IEEE_F64LE, {lib_.primitives.size() - 1});
  const std::string msg = rejection(p);
  EXPECT_CONTAINS(msg, "/primitives/cost");
  EXPECT_CONTAINS(msg, "has shape");
}

TEST_F(SchemaRejection, WrongRankShapeAndType) {
  std::string p = copy("states6.h5");
  const hsize_t S = 12 * lib_.primitives.size();
  replaceDataset(p, "/primitives/traj_states", H5T_IEEE_F64LE, {S, 6});
  EXPECT_CONTAINS(rejection(p), "expected [" + std::to_string(S) + " x 7]");
  p = copy("rank.h5");
  replaceDataset(p, "/lattice/alpha_e", H5T_IEEE_F64LE, {3, 1});
  EXPECT_CONTAINS(rejection(p), "has rank 2, expected 1");
  p = copy("float32.h5");
  replaceDataset(p, "/primitives/T", H5T_IEEE_F32LE, {lib_.primitives.size()});
  EXPECT_CONTAINS(rejection(p), "has type float32, expected float64");
  p = copy("int_status.h5");
  replaceDataset(p, "/ocps/status", H5T_STD_I8LE, {lib_.ocps.size()});
  EXPECT_CONTAINS(rejection(p), "expected an int8 enum");
}

TEST_F(SchemaRejection, MissingObjects) {
  std::string p = copy("no_cost.h5");
  deleteLink(p, "/primitives/cost");
  EXPECT_CONTAINS(rejection(p), "/primitives/cost: missing dataset");
  p = copy("no_vehicle.h5");
  deleteLink(p, "/vehicle");
  EXPECT_CONTAINS(rejection(p), "/vehicle: missing group");
}

TEST_F(SchemaRejection, NonFiniteAndInvalidValues) {
  std::string p = copy("nan_T.h5");
  overwrite<double>(p, "/primitives/T", 6, std::numeric_limits<double>::quiet_NaN());
  EXPECT_CONTAINS(rejection(p), "/primitives/T[6]: value nan is not finite");
  p = copy("inf_state.h5");
  overwrite<double>(p, "/primitives/traj_states", 7 * 30 + 3, std::numeric_limits<double>::infinity());
  EXPECT_CONTAINS(rejection(p), "/primitives/traj_states[30][3]");
  p = copy("resolution.h5");
  setDoubleAttr(p, "/lattice", "resolution_m", 0.0);
  EXPECT_CONTAINS(rejection(p), "/lattice@resolution_m");
  p = copy("vehicle.h5");
  setDoubleAttr(p, "/vehicle", "L1", -4.0);
  const std::string msg = rejection(p);
  EXPECT_CONTAINS(msg, "/vehicle: invalid vehicle");
  EXPECT_CONTAINS(msg, "geometry.L1");
  p = copy("reduced.h5");
  overwrite<uint8_t>(p, "/primitives/reduced_away", 0, 2);
  EXPECT_CONTAINS(rejection(p), "/primitives/reduced_away[0]");
  p = copy("heuristic_nan.h5");
  overwrite<float>(p, "/heuristic/cost", 5, std::numeric_limits<float>::quiet_NaN());
  EXPECT_CONTAINS(rejection(p), "/heuristic/cost");
  ReadOptions in_place;  // the same check on a table mapped from the file
  in_place.heuristic_in_place = true;
  EXPECT_CONTAINS(rejection(p, in_place), "/heuristic/cost (flat index 5)");
}

TEST_F(SchemaRejection, ImplausibleSizeIsNotAllocated) {
  // A dataspace claiming far more data than the file (or, compressed, its stored chunks) can hold must be
  // refused before allocating: an extendible chunked /primitives/traj_t of 2^36 samples, never written.
  for (bool compressed : {false, true}) {
    const std::string p = copy(compressed ? "huge_deflate.h5" : "huge.h5");
    const hid_t f = H5Fopen(p.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Ldelete(f, "/primitives/traj_t", H5P_DEFAULT), 0);
    const hsize_t dims = hsize_t{1} << 36, chunk = 1024;
    const hid_t s = H5Screate_simple(1, &dims, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);
    if (compressed) H5Pset_deflate(dcpl, 4);
    const hid_t d = H5Dcreate2(f, "/primitives/traj_t", H5T_IEEE_F64LE, s, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    ASSERT_GE(d, 0);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(s);
    H5Fclose(f);
    g2t::test::resealLibrary(p);
    const std::string msg = rejection(p);
    EXPECT_CONTAINS(msg, "/primitives/traj_t: claims 68719476736 elements");
    EXPECT_CONTAINS(msg, compressed ? "stored compressed bytes" : "bytes can hold");
  }
}

// Random byte damage anywhere in the file: every read either succeeds with a valid Library (the damage
// hit bytes that are still plausible, e.g. inside a description string) or throws FormatError, silently.
// Known HDF5 1.10.8 behaviour: a few damaged object headers make HDF5 print "infinite loop closing
// library" when the process exits (h5dump does the same on those files); nothing is printed during the call.
// Damage is not always detectable: HDF5's checksums cover the metadata, not raw data.
TEST_F(SchemaRejection, RandomByteDamageGivesFormatErrorOrValidLibrary) {
#if defined(__SANITIZE_ADDRESS__)
  // Damaged headers make HDF5 itself attempt terabyte mallocs (which ASan aborts on instead of returning
  // null) and leak on its error paths; neither is ours to fix, so this test runs in normal builds only.
  GTEST_SKIP() << "HDF5's error paths are not sanitizer-clean";
#endif
  for (int level : {0, 4}) {
    WriteOptions opt;
    opt.deflate_level = level;
    writeLibrary(syntheticLibrary(1, 6, true), valid_, opt);
    const auto bytes = fileBytes(valid_);
    uint64_t state = 12345 + level;
    auto next = [&state] { return (state = state * 6364136223846793005ULL + 1442695040888963407ULL) >> 33; };
    int rejected = 0;
    for (int i = 0; i < 150; ++i) {
      auto damaged = bytes;
      for (int k = 0; k < 1 + i % 8; ++k) damaged[next() % damaged.size()] = static_cast<char>(next() & 0xff);
      const std::string p = dir_ + "/damaged.h5";
      writeBytes(p, damaged);
      if (damaged != bytes) {
        EXPECT_CONTAINS(rejection(p), "/(seal)") << "damage round " << i;
      }
      // Resealed, the damage reaches HDF5 and the layout checks: a FormatError or a valid library.
      g2t::test::resealLibrary(p);
      ::testing::internal::CaptureStderr();
      try {
        readLibrary(p);
      } catch (const FormatError& e) {
        ++rejected;
        EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
      }
      EXPECT_EQ(::testing::internal::GetCapturedStderr(), "") << "damage round " << i;
    }
    EXPECT_GT(rejected, 10) << "deflate " << level;
  }
}

}  // namespace
}  // namespace g2t::schema::test
