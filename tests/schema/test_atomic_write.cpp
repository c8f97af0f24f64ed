// writeLibrary() writes a temporary file and renames it: no file at `path` unless the write completed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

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

/// Size of `lib` written without a limit.
std::uintmax_t writeSize(const Library& lib) {
  const std::string dir = scratchDir("atomic_midwrite_size");
  writeLibrary(lib, dir + "/lib.h5");
  return fileBytes(dir + "/lib.h5").size();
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

TEST(SchemaAtomicWrite, FailureDuringTheWriteRemovesTempAndKeepsOldFile) {
  const std::string dir = scratchDir("atomic_midwrite");
  const std::string path = dir + "/lib.h5";
  writeLibrary(syntheticLibrary(1, 4, false), path);
  const auto before = fileBytes(path);
  const Library big = syntheticLibrary(8, 400, true);
  const std::uintmax_t size = writeSize(big);
  ASSERT_GT(size, std::uintmax_t{3} << 20);
  // In a child with a file size limit (a full disk's stand-in) the write of the temporary file fails
  // (EFBIG) after part of it: a small limit and one at half the file.
  for (const std::uintmax_t limit : {std::uintmax_t{16384}, size / 2}) {
    const pid_t child = ::fork();
    if (child == 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit rl{static_cast<rlim_t>(limit), static_cast<rlim_t>(limit)};
      ::setrlimit(RLIMIT_FSIZE, &rl);
      const std::string msg = messageOf(big, path);
      ::_exit(msg.find(path) != std::string::npos && msg.find("file size limit") != std::string::npos ? 0 : 3);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFEXITED(status)) << "limit " << limit << ": the child died of signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 0) << "limit " << limit << ": no clean error naming the file and the size limit";
    EXPECT_EQ(listDir(dir), std::vector<std::string>{"lib.h5"});
    EXPECT_TRUE(fileBytes(path) == before);
  }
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
