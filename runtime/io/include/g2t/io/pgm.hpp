#pragma once
/// @file pgm.hpp
/// Reader for netpbm grey-scale images (PGM): binary P5 with 8-bit (maxval <= 255) or 16-bit big-endian
/// (maxval 256..65535) samples, and ASCII P2. '#' comments are allowed anywhere in the header.
/// Used by the map loader; exposed for tests and tools.

#include <cstdint>
#include <string>
#include <vector>

namespace g2t::io {

/// A grey-scale image exactly as stored: row 0 is the top row of the picture.
struct PgmImage {
  int width = 0;
  int height = 0;
  int maxval = 0;                 ///< the largest possible sample value (1..65535)
  std::vector<uint16_t> samples;  ///< width * height values in 0..maxval, row-major from the top row
};

/// Largest image read: the occupancy grid's cell limit (runtime::OccupancyGrid::kMaxCells).
constexpr std::int64_t kMaxPgmPixels = std::int64_t{1} << 25;

/// Reads a PGM file. Throws InputError naming the file and the problem (missing, not a regular file,
/// larger than max_pixels pixels or than a file of that many pixels can be, bad magic, zero size, bad
/// maxval, truncated or out-of-range pixel data). The pixel count is checked before pixels are stored.
PgmImage readPgm(const std::string& path, std::int64_t max_pixels = kMaxPgmPixels);

/// The same for the bytes of a PGM file held in memory; `name` is used in messages.
PgmImage parsePgm(std::string bytes, const std::string& name, std::int64_t max_pixels = kMaxPgmPixels);

}  // namespace g2t::io
