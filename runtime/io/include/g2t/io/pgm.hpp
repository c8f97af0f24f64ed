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

/// Reads a PGM file. Throws InputError naming the file and the problem (missing file, bad magic,
/// zero size, bad maxval, truncated or out-of-range pixel data).
PgmImage readPgm(const std::string& path);

}  // namespace g2t::io
