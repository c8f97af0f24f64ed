#pragma once
/// @file text_file.hpp
/// Whole-file text I/O for the factory's inputs and outputs. Reading throws ConfigError naming the file;
/// writing goes to `path.tmp.<pid>` and is renamed onto `path` only when complete, so an interrupted or
/// failed write never leaves a half-written file under the real name.

#include <string>

namespace g2t::factory {

/// The file's bytes; `what` names it in the error ("config", "vehicle", ...).
std::string readTextFile(const std::string& path, const std::string& what);

/// Writes `text` atomically (temporary name, then rename). Throws std::runtime_error.
void writeTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace g2t::factory
