/// @file atomic_file.cpp
/// Temporary file + rename, so readers never see a partial plan file.
#include "atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "g2t/io/errors.hpp"

namespace g2t::io::detail {

namespace fs = std::filesystem;

void writeFileAtomically(const std::string& path, const std::string& contents) {
  static std::atomic<unsigned> counter{0};
  const fs::path target(path);
  if (target.filename().empty()) throw OutputError(path + ": not a file name");
  const fs::path tmp = target.parent_path() / ("." + target.filename().string() + ".tmp." +
                                               std::to_string(::getpid()) + "." + std::to_string(counter++));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(path + ": cannot create the temporary file " + tmp.string());
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.close();
    if (!out) {
      std::error_code ignore;
      fs::remove(tmp, ignore);
      throw OutputError(path + ": writing the temporary file " + tmp.string() + " failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove(tmp, ignore);
    throw OutputError(path + ": cannot rename the temporary file into place: " + ec.message());
  }
}

}  // namespace g2t::io::detail
