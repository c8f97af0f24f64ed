#pragma once
/// @file output_file.hpp
/// (private) The plan writers' output: g2t::common::writeFileAtomically (temporary + rename for regular
/// files, direct writes to devices and FIFOs, "-" = standard output, "" refused), its errors as OutputError.

#include <string>
#include <string_view>

#include "g2t/common/files.hpp"
#include "g2t/io/errors.hpp"

namespace g2t::io::detail {

inline void writeOutputFile(const std::string& path, std::string_view bytes) {
  try {
    common::writeFileAtomically(path, bytes);
  } catch (const common::FileError& e) {
    throw OutputError(e.what());
  }
}

}  // namespace g2t::io::detail
