#pragma once
/// @file atomic_file.hpp
/// (private) Write a whole file under a temporary name in the same folder, then rename it into place.

#include <string>

namespace g2t::io::detail {

/// Throws OutputError naming `path` when writing or renaming fails; the temporary file is removed.
void writeFileAtomically(const std::string& path, const std::string& contents);

}  // namespace g2t::io::detail
