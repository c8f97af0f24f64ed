#pragma once
/// @file files.hpp
/// The project's one way to write an output file and to read a whole input file.
///
/// writeFileAtomically(path, bytes):
///   - "" is refused; "-" writes to standard output.
///   - A regular file (or a path that does not exist yet) is written under a temporary name in the same
///     folder, `<name>.tmp.<pid>.<n>.<host>`, flushed, fsync'ed and renamed onto the target, so a reader
///     sees the old file or the complete new one, never a part. A symbolic link to a regular file is kept:
///     the file it points to is replaced.
///   - A target that exists and is not a regular file (a character device such as /dev/stdout or
///     /dev/null, a FIFO, or a symbolic link to one) is written directly: renaming over it would replace
///     the device or link with a regular file.
///   - Before writing, temporaries of the same target left by dead processes on this host (a killed
///     writer) are removed (see removeStaleTemporaries).
///   - Any failure (disk full, no permission, missing folder) throws FileError naming the path and the
///     system's reason; the temporary file is removed and the target is untouched.
/// readFileCapped(path, max_bytes, what): the bytes of a regular file of at most `max_bytes`; a missing
///   file, a device, a FIFO, a folder or a larger file throws FileError naming `what` and the path (so a
///   stray /dev/zero neither blocks nor fills memory).
/// Thread safety: all functions may be called concurrently (distinct temporary names per call).
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace g2t::common {

/// Every failure of this header's functions; what() names the path and the problem.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// See the file comment. `path` "-" = standard output.
void writeFileAtomically(const std::string& path, std::string_view bytes);

/// Removes `<dir>/<name>.tmp.<pid>[.<n>[.<host>]]` files of `path` whose writer process is no longer
/// running on this host (temporaries tagged with another host are left alone: shared folders). Returns
/// how many were removed. Best effort: never throws.
int removeStaleTemporaries(const std::string& path);

/// See the file comment.
std::string readFileCapped(const std::string& path, std::size_t max_bytes, const std::string& what);

/// True when `a` and `b` name the same output (same string, or the same existing file); used to refuse
/// two outputs of one run going to one place. "-" equals only "-".
bool sameOutput(const std::string& a, const std::string& b);

}  // namespace g2t::common
