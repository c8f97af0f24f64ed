#pragma once
// The seal: the first 512 bytes of every library file (an HDF5 user block, which HDF5 and its tools skip)
// hold a short text header with the CRC-32 (zlib) and the length of the HDF5 bytes after it. readLibrary()
// checks it, streaming, before HDF5 parses a single byte, so accidental damage (bit rot, truncation, a
// partial copy, a tool editing the file) is refused with a clear error and never reaches HDF5's parser.
// A deliberately crafted file with a valid seal reaches HDF5, whose metadata checksums (the file is in the
// 1.8 format, layout.hpp) then refuse damaged metadata. Layout: schema/README.md.
// Errors: FormatError naming the file and "/(seal)". Thread safe (no state).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace g2t::schema::detail {

inline constexpr std::size_t kSealBytes = 512;

/// The 512-byte seal of `hdf5` (the bytes that follow it in the file).
std::string sealFor(std::string_view hdf5);

/// Checks the seal of the file at `path` (regular, `file_size` bytes) by reading it in blocks; returns the
/// first 16 bytes after the seal (the start of the HDF5 superblock; fewer in a shorter file).
std::string checkSealedFile(const std::string& path, std::uint64_t file_size);

/// Checks the seal of an in-memory file; returns a view of its HDF5 bytes (after the seal).
std::string_view checkSealedImage(const void* bytes, std::size_t size, const std::string& name);

}  // namespace g2t::schema::detail
