#pragma once
/// @file temp_dir.hpp
/// TempDir: a fresh directory under the system's temporary directory (mkdtemp, so two test runs at once
/// never share one), removed with its contents on destruction. Throws std::runtime_error if mkdtemp fails.

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>
#include <string>

namespace g2t::testing {

class TempDir {
 public:
  /// `prefix`: the directory name before mkdtemp's six random characters.
  explicit TempDir(const std::string& prefix = "g2t_test") {
    std::string t = (std::filesystem::temp_directory_path() / (prefix + "_XXXXXX")).string();
    if (!mkdtemp(t.data())) throw std::runtime_error("mkdtemp failed for " + t);
    path_ = t;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  /// A path inside the directory (not created).
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace g2t::testing
