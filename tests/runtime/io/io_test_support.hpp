#pragma once
/// @file io_test_support.hpp
/// Helpers for the runtime/io tests: a temporary folder removed at the end, writing fixture files at run
/// time, and asserting that a call throws InputError whose message contains given fragments.

#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <string>

#include "g2t/io/errors.hpp"
#include "temp_dir.hpp"

namespace g2t::io::test {

class TempDir : public g2t::testing::TempDir {
 public:
  TempDir() : g2t::testing::TempDir("g2t_io_test") {}
  /// Writes `contents` (bytes) to `name` inside the folder and returns the full path.
  std::string write(const std::string& name, const std::string& contents) const {
    const std::string p = file(name);
    std::ofstream out(p, std::ios::binary);
    out << contents;
    return p;
  }
  std::string file(const std::string& name) const { return (path() / name).string(); }
};

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Asserts that `fn` throws InputError and that its message contains every fragment.
inline void expectInputError(const std::function<void()>& fn, std::initializer_list<std::string> fragments) {
  try {
    fn();
    ADD_FAILURE() << "no InputError thrown (expected one mentioning '" << *fragments.begin() << "')";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const std::string& f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
  }
}

inline std::string sourceDir() { return G2T_SOURCE_DIR; }

}  // namespace g2t::io::test
