#pragma once
/// @file format_error.hpp
/// The one exception type of the schema library. Every failure to write or read a primitive library
/// (I/O error, missing or malformed object, out-of-range value, unsupported schema version, a Library that
/// fails validation before writing) throws FormatError. Its message always names the file, the object path
/// inside the file (HDF5 path such as "/primitives/start_heading[3]", "/" for the file itself) and the
/// problem: "<file>: <object>: <problem>".

#include <stdexcept>
#include <string>

namespace g2t::schema {

class FormatError : public std::runtime_error {
 public:
  FormatError(std::string file, std::string object, std::string problem);

  const std::string& file() const noexcept { return file_; }        ///< file path as given by the caller
  const std::string& object() const noexcept { return object_; }    ///< object path inside the file
  const std::string& problem() const noexcept { return problem_; }  ///< what is wrong

 private:
  std::string file_, object_, problem_;
};

}  // namespace g2t::schema
