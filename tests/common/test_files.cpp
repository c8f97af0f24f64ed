// The one atomic writer and the capped reader (g2t/common/files.hpp): issue 13 items 2, 6 and 10.
#include "temp_dir.hpp"
#include "g2t/common/files.hpp"

#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>

namespace g2t::common {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  static const g2t::testing::TempDir root("g2t_common");
  const fs::path d = root / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}
std::vector<std::string> names(const fs::path& d) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(d)) v.push_back(e.path().filename().string());
  std::sort(v.begin(), v.end());
  return v;
}
/// A pid that is certainly not running: a child that has exited and been reaped.
long deadPid() {
  const pid_t p = ::fork();
  if (p == 0) ::_exit(0);
  ::waitpid(p, nullptr, 0);
  return p;
}

TEST(AtomicWriter, RegularFileReplacedWholeNoTemporaryLeft) {
  const fs::path d = scratch("regular");
  writeFileAtomically((d / "a.txt").string(), "one");
  writeFileAtomically((d / "a.txt").string(), "two");
  EXPECT_EQ(slurp(d / "a.txt"), "two");
  EXPECT_EQ(names(d), std::vector<std::string>{"a.txt"});
}

TEST(AtomicWriter, EmptyPathAndFolderAreRefused) {
  EXPECT_THROW(writeFileAtomically("", "x"), FileError);
  const fs::path d = scratch("folder");
  EXPECT_THROW(writeFileAtomically(d.string(), "x"), FileError);
}

TEST(AtomicWriter, DevNullStaysADevice) {  // item 6: as root, rename would have replaced it
  writeFileAtomically("/dev/null", "bytes");
  struct stat st {};
  ASSERT_EQ(::lstat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST(AtomicWriter, StaleTemporariesOfDeadWritersAreRemoved) {  // item 10
  const fs::path d = scratch("stale");
  const std::string dead = std::to_string(deadPid()), live = std::to_string(::getpid());
  for (const std::string& n : {"lib.h5.tmp." + dead, "lib.h5.tmp." + dead + ".3", "lib.h5.tmp." + live,
                               "lib.h5.tmp." + dead + ".0.otherhost", "other.h5.tmp." + dead}) {
    std::ofstream(d / n) << "partial";
  }
  writeFileAtomically((d / "lib.h5").string(), "new");
  std::vector<std::string> want{"lib.h5", "lib.h5.tmp." + dead + ".0.otherhost", "lib.h5.tmp." + live, "other.h5.tmp." + dead};
  std::sort(want.begin(), want.end());
  EXPECT_EQ(names(d), want);
}

TEST(AtomicWriter, FileSizeLimitFailsCleanly) {  // disk full stand-in: RLIMIT_FSIZE in a child
  const fs::path d = scratch("fsize");
  std::ofstream(d / "keep.bin") << "old";
  const pid_t p = ::fork();
  if (p == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit rl{4096, 4096};
    ::setrlimit(RLIMIT_FSIZE, &rl);
    try {
      writeFileAtomically((d / "keep.bin").string(), std::string(1 << 20, 'x'));
      ::_exit(2);
    } catch (const FileError& e) {
      ::_exit(std::string(e.what()).find("file size limit") != std::string::npos ? 0 : 3);
    }
  }
  int status = 0;
  ::waitpid(p, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_EQ(slurp(d / "keep.bin"), "old");
  EXPECT_EQ(names(d), std::vector<std::string>{"keep.bin"});
}

TEST(CappedReader, RefusesDevicesFifosAndLargeFiles) {  // item 2
  const fs::path d = scratch("reader");
  EXPECT_THROW(readFileCapped("/dev/zero", 1 << 20, "config"), FileError);
  ASSERT_EQ(::mkfifo((d / "fifo").c_str(), 0600), 0);
  EXPECT_THROW(readFileCapped((d / "fifo").string(), 1 << 20, "config"), FileError);  // does not block
  std::ofstream(d / "big") << std::string(2000, 'x');
  EXPECT_THROW(readFileCapped((d / "big").string(), 1000, "config"), FileError);
  EXPECT_EQ(readFileCapped((d / "big").string(), 2000, "config").size(), 2000u);
}

TEST(CappedReader, ReadsExactBytesAndFilesLargerThanTheirStatedSize) {
  const fs::path d = scratch("reader_bytes");
  std::string bytes(70000, '\0');
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<char>((i * 131) % 251);
  std::ofstream(d / "bin", std::ios::binary) << bytes;
  EXPECT_EQ(readFileCapped((d / "bin").string(), bytes.size(), "image"), bytes);
  std::ofstream(d / "empty").close();
  EXPECT_EQ(readFileCapped((d / "empty").string(), 10, "config"), "");
  // procfs files state a size of 0 and have content: read past the stated size, still capped.
  const std::string status = readFileCapped("/proc/self/status", 1 << 20, "status");
  EXPECT_NE(status.find("Name:"), std::string::npos);
  EXPECT_THROW(readFileCapped("/proc/self/status", 16, "status"), FileError);
}

}  // namespace
}  // namespace g2t::common
