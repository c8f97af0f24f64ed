#pragma once
// Helpers shared by the stored-table and on-demand tests (test_stored_bounds, test_stored_footprints,
// test_samples_on_demand): the 30 m test map with a 1 m wall at x = 15 m and a 6 m gap in it, and a library
// file's bytes read and written back re-sealed (the seal's CRC would otherwise refuse an edit before the
// checks behind it).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "g2t/runtime/occupancy_grid.hpp"
#include "reseal.hpp"

namespace g2t::runtime::test_files {

/// 30 m x 30 m at `res` m per cell, origin (0, 0); occupied where 14.5 < x < 15.5 and y outside [12, 18].
inline OccupancyGrid wallWithGap(double res) {
  const int n = static_cast<int>(30.0 / res);
  std::vector<uint8_t> cells(static_cast<std::size_t>(n) * n, 0);
  for (int iy = 0; iy < n; ++iy) {
    for (int ix = 0; ix < n; ++ix) {
      const double x = (ix + 0.5) * res, y = (iy + 0.5) * res;
      if (x > 14.5 && x < 15.5 && (y < 12.0 || y > 18.0)) cells[static_cast<std::size_t>(iy) * n + ix] = 1;
    }
  }
  return OccupancyGrid(n, n, res, 0.0, 0.0, cells);
}

/// The file's bytes; empty if it cannot be read.
inline std::string readFile(const std::string& path) {
  std::string bytes;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return bytes;
  std::fseek(f, 0, SEEK_END);
  bytes.resize(static_cast<std::size_t>(std::ftell(f)));
  std::fseek(f, 0, SEEK_SET);
  if (std::fread(bytes.data(), 1, bytes.size(), f) != bytes.size()) bytes.clear();
  std::fclose(f);
  return bytes;
}

/// Writes `bytes` to `path` and re-seals it (a gtest failure if the file cannot be written).
inline void writeResealed(const std::string& path, const std::string& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  ASSERT_EQ(std::fwrite(bytes.data(), 1, bytes.size(), f), bytes.size());
  std::fclose(f);
  g2t::test::resealLibrary(path);
}

}  // namespace g2t::runtime::test_files
