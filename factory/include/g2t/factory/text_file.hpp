#pragma once
/// @file text_file.hpp
/// Whole-file text I/O for the factory's inputs and outputs, on top of g2t/common/files.hpp.
/// Reading takes regular files of at most kMaxTextFileBytes only (a device, FIFO or huge file is refused at
/// once, naming it) and throws ConfigError. Writing is the project's one atomic writer: a temporary name
/// renamed onto `path` when complete (devices and FIFOs are written directly, "-" is standard output).

#include <cstddef>
#include <string>

namespace g2t::factory {

/// Largest config, vehicle or sweep file read (the real ones are a few KiB).
constexpr std::size_t kMaxTextFileBytes = 4u << 20;

/// The file's bytes; `what` names it in the error ("config", "vehicle", ...).
std::string readTextFile(const std::string& path, const std::string& what);

/// Writes `text` with g2t::common::writeFileAtomically. Throws std::runtime_error naming `path`.
void writeTextFileAtomically(const std::string& path, const std::string& text);

}  // namespace g2t::factory
