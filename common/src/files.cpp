// The one atomic-file writer and the capped whole-file reader. See files.hpp.
#include "g2t/common/files.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

namespace g2t::common {
namespace {

namespace fs = std::filesystem;

std::string errnoText(int err) { return std::strerror(err); }

std::string hostTag() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0 || buf[0] == '\0') return "localhost";
  std::string h(buf);
  for (char& c : h) {
    if (c == '/' || c == '.') c = '_';  // one path component, no dots: the suffix stays parseable
  }
  return h;
}

/// Writes all of `bytes` to `fd`; returns 0 or the errno of the failure.
int writeAll(int fd, std::string_view bytes) {
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return 0;
}

void writeDirect(const std::string& path, int fd, std::string_view bytes, bool close_fd) {
  const int err = writeAll(fd, bytes);
  if (close_fd && ::close(fd) != 0 && err == 0) throw FileError(path + ": closing failed: " + errnoText(errno));
  if (err != 0) throw FileError(path + ": writing failed: " + errnoText(err));
}

/// Parses "<pid>[.<n>[.<host>]]"; returns false when `rest` is not of that form.
bool parseTemporarySuffix(const std::string& rest, long* pid, std::string* host) {
  std::size_t i = 0;
  while (i < rest.size() && std::isdigit(static_cast<unsigned char>(rest[i]))) ++i;
  if (i == 0 || i > 9) return false;
  *pid = std::stol(rest.substr(0, i));
  host->clear();
  if (i == rest.size()) return true;
  if (rest[i] != '.') return false;
  std::size_t j = ++i;
  while (j < rest.size() && std::isdigit(static_cast<unsigned char>(rest[j]))) ++j;
  if (j == i) return false;
  if (j == rest.size()) return true;
  if (rest[j] != '.') return false;
  *host = rest.substr(j + 1);
  return !host->empty();
}

bool processAlive(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM); }

}  // namespace

int removeStaleTemporaries(const std::string& path) {
  int removed = 0;
  std::error_code ec;
  const fs::path target(path);
  const std::string prefix = target.filename().string() + ".tmp.";
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const std::string here = hostTag();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    long pid = 0;
    std::string host;
    if (!parseTemporarySuffix(name.substr(prefix.size()), &pid, &host)) continue;
    if (!host.empty() && host != here) continue;  // another machine's writer: its pid means nothing here
    if (processAlive(pid)) continue;
    std::error_code ignore;
    if (it->is_regular_file(ignore) && fs::remove(it->path(), ignore)) ++removed;
  }
  return removed;
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  if (path.empty()) throw FileError("output path is empty: give a file name (or - for standard output)");
  if (path == "-") {
    writeDirect("standard output", STDOUT_FILENO, bytes, false);
    return;
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw FileError(path + ": is a folder, not a file");
    // A device, FIFO or socket (or a link to one): write into it, never replace it.
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) throw FileError(path + ": cannot open for writing: " + errnoText(errno));
    writeDirect(path, fd, bytes, true);
    return;
  }
  // A regular file or a new name. Through a symbolic link, replace the file it points to.
  std::error_code ec;
  fs::path target(path);
  if (fs::is_symlink(fs::symlink_status(target, ec))) {
    const fs::path resolved = fs::weakly_canonical(target, ec);
    if (!ec) target = resolved;
  }
  if (target.filename().empty() || target.filename() == "." || target.filename() == "..") {
    throw FileError(path + ": not a file name");
  }
  removeStaleTemporaries(target.string());
  static std::atomic<unsigned> counter{0};
  const std::string tmp =
      target.string() + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++) + "." + hostTag();
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) throw FileError(path + ": cannot create the temporary file " + tmp + ": " + errnoText(errno));
  int err = writeAll(fd, bytes);
  const char* step = "writing";
  if (err == 0 && ::fsync(fd) != 0) {
    err = errno;
    step = "syncing";
  }
  if (::close(fd) != 0 && err == 0) {
    err = errno;
    step = "closing";
  }
  if (err == 0 && std::rename(tmp.c_str(), target.c_str()) != 0) {
    err = errno;
    step = "renaming into place";
  }
  if (err != 0) {
    ::unlink(tmp.c_str());
    throw FileError(path + ": " + step + " the temporary file " + tmp + " failed: " + errnoText(err) +
                    (err == ENOSPC || err == EFBIG || err == EDQUOT ? " (disk full or file size limit)" : ""));
  }
  // The new directory entry survives a crash once the folder is synced (best effort).
  const fs::path folder = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  const int dfd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    (void)::fsync(dfd);
    ::close(dfd);
  }
}

std::string readFileCapped(const std::string& path, std::size_t max_bytes, const std::string& what) {
  if (path.empty()) throw FileError(what + ": the file name is empty");
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below as not a regular file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    const int err = errno;
    throw FileError(what + " " + path + ": " + (err == ENOENT ? std::string("not found") : "cannot open: " + errnoText(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw FileError(what + " " + path + ": not a regular file" +
                    (S_ISDIR(st.st_mode) ? " (a folder)" : " (a device, FIFO or socket)"));
  }
  if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
    ::close(fd);
    throw FileError(what + " " + path + ": " + std::to_string(st.st_size) + " bytes, more than the limit of " +
                    std::to_string(max_bytes) + " bytes for this kind of file");
  }
  // The stated size is read into place; anything beyond it (the file grew since fstat) arrives through a
  // small buffer, so a small file costs no more than its own size (growing `out` by large steps would
  // allocate and clear them for every read).
  std::string out(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  char extra[4096];
  while (got <= max_bytes) {
    const bool in_place = got < out.size();
    const ssize_t n = in_place ? ::read(fd, &out[got], out.size() - got) : ::read(fd, extra, sizeof extra);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw FileError(what + " " + path + ": reading failed: " + errnoText(err));
    }
    if (n == 0) break;
    if (!in_place) out.append(extra, static_cast<std::size_t>(n));
    got += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (got > max_bytes) {
    throw FileError(what + " " + path + ": more than the limit of " + std::to_string(max_bytes) +
                    " bytes for this kind of file");
  }
  out.resize(got);
  return out;
}

bool sameOutput(const std::string& a, const std::string& b) {
  if (a == b) return true;
  if (a == "-" || b == "-") return false;
  std::error_code ec;
  const fs::path ca = fs::weakly_canonical(a, ec);
  if (ec) return false;
  const fs::path cb = fs::weakly_canonical(b, ec);
  if (ec) return false;
  return ca == cb;
}

}  // namespace g2t::common
