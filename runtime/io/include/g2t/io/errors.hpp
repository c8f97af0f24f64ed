#pragma once
/// @file errors.hpp
/// Exceptions of the file parsers and writers. Messages always start with the file's path, then the
/// problem (and, for YAML files, the key and line), so a user can fix the file without reading code.

#include <stdexcept>
#include <string>

namespace g2t::io {

/// A map, image or scenario file is missing, malformed or holds an invalid value.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// An output file (plan JSON, SVG) could not be written.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace g2t::io
