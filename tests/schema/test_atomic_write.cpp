// writeLibrary() writes a temporary file and renames it: no file at `path` unless the write completed.
#include <gtest/gtest.h>

#include "g2t/schema/library_io.hpp"
#include "synthetic_library.hpp"

namespace g2t::schema::test {
namespace {

std::string messageOf(const Library& lib, const std::string& path, const WriteOptions& opt = {}) {
  try {
    writeLibrary(lib, path, opt);
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

TEST(SchemaAtomicWrite, SuccessLeavesOnlyTheLibrary) {
  const std::string dir = scratchDir("atomic_success");
  writeLibrary(syntheticLibrary(), dir + "/lib.h5");
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"lib.h5"});
}

TEST(SchemaAtomicWrite, InvalidLibraryWritesNothing) {
  const std::string dir = scratchDir("atomic_invalid");
  Library lib = syntheticLibrary();
  lib.primitives[5].end_heading = 16;
  const std::string msg = messageOf(lib, dir + "/lib.h5");
  EXPECT_NE(msg.find("/primitives/end_heading[5]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find(dir + "/lib.h5"), std::string::npos) << msg;
  EXPECT_TRUE(listDir(dir).empty());
}

TEST(SchemaAtomicWrite, FailureDuringHdf5WriteRemovesTempAndKeepsOldFile) {
  const std::string dir = scratchDir("atomic_midwrite");
  const std::string path = dir + "/lib.h5";
  writeLibrary(syntheticLibrary(1, 4, false), path);
  const auto before = fileBytes(path);
  Library lib = syntheticLibrary();
  lib.vehicle.name = std::string(100000, 'n');  // attributes are limited to 64 KiB: fails inside HDF5
  const std::string msg = messageOf(lib, path);
  EXPECT_NE(msg.find("/vehicle@name"), std::string::npos) << msg;
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"lib.h5"});
  EXPECT_TRUE(fileBytes(path) == before);
}

TEST(SchemaAtomicWrite, MissingDirectoryThrows) {
  const std::string dir = scratchDir("atomic_nodir");
  const std::string msg = messageOf(syntheticLibrary(), dir + "/no/such/dir/lib.h5");
  EXPECT_NE(msg.find("cannot create the temporary file"), std::string::npos) << msg;
  EXPECT_TRUE(listDir(dir).empty());
}

TEST(SchemaAtomicWrite, BadDeflateLevelThrows) {
  const std::string dir = scratchDir("atomic_deflate");
  WriteOptions opt;
  opt.deflate_level = 10;
  EXPECT_NE(messageOf(syntheticLibrary(), dir + "/lib.h5", opt).find("deflate_level"), std::string::npos);
  EXPECT_TRUE(listDir(dir).empty());
}

}  // namespace
}  // namespace g2t::schema::test
