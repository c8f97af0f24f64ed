#pragma once
/// @file occupancy_grid.hpp
/// A 2-D occupancy grid in memory: the world the planner checks the rig's footprint against.
///
/// Frame and units: cell (ix, iy) covers [origin_x + ix * resolution, origin_x + (ix + 1) * resolution) x
/// [origin_y + iy * resolution, ...) in metres, world frame. Row iy = 0 is the lowest y (unlike an image,
/// whose row 0 is the top; the map parsers flip). Everything outside the grid counts as occupied.
/// Limits (refused at construction with std::invalid_argument, before any planning work): resolution at
/// least kMinResolution_m (1 cm), at most kMaxCells cells (2^25, e.g. 5792 x 5792: 32 MiB of cells, and the
/// per-map tables of the planner grow with it), every corner within kMaxCoordinate_m (1000 km) of the
/// world origin so that cell and lattice indices fit in 32 bits.
/// Header-only, so that the map parsers (runtime/io) use it without linking the planning core.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace g2t::runtime {

class OccupancyGrid {
 public:
  static constexpr double kMinResolution_m = 0.01;
  static constexpr std::int64_t kMaxCells = std::int64_t{1} << 25;
  static constexpr double kMaxCoordinate_m = 1e6;

  OccupancyGrid() : hash_(computeHash()) {}
  /// `occupied` has width * height entries, row-major from the lowest row; non-zero = occupied.
  OccupancyGrid(int width, int height, double resolution_m, double origin_x_m, double origin_y_m,
                std::vector<uint8_t> occupied)
      : width_(width), height_(height), resolution_(resolution_m), origin_x_(origin_x_m), origin_y_(origin_y_m),
        cells_(std::move(occupied)) {
    if (width <= 0 || height <= 0) {
      throw std::invalid_argument("occupancy grid size " + std::to_string(width) + " x " + std::to_string(height) +
                                  ": both must be positive");
    }
    if (!(std::isfinite(resolution_m) && resolution_m >= kMinResolution_m)) {
      throw std::invalid_argument("occupancy grid resolution " + std::to_string(resolution_m) +
                                  " m: must be at least " + std::to_string(kMinResolution_m) + " m");
    }
    if (static_cast<std::int64_t>(width) * height > kMaxCells) {
      throw std::invalid_argument("occupancy grid size " + std::to_string(width) + " x " + std::to_string(height) +
                                  ": more than the limit of " + std::to_string(kMaxCells) + " cells");
    }
    const double far_x = origin_x_m + width * resolution_m, far_y = origin_y_m + height * resolution_m;
    for (double c : {origin_x_m, origin_y_m, far_x, far_y}) {
      if (!(std::abs(c) <= kMaxCoordinate_m)) {
        throw std::invalid_argument("occupancy grid origin (" + std::to_string(origin_x_m) + ", " +
                                    std::to_string(origin_y_m) + ") m with extent " + std::to_string(width * resolution_m) +
                                    " x " + std::to_string(height * resolution_m) + " m: corners must lie within " +
                                    std::to_string(kMaxCoordinate_m) + " m of the world origin");
      }
    }
    if (cells_.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
      throw std::invalid_argument("occupancy grid has " + std::to_string(cells_.size()) + " cells, expected " +
                                  std::to_string(static_cast<std::size_t>(width) * height));
    }
    hash_ = computeHash();
  }

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  double originX() const { return origin_x_; }
  double originY() const { return origin_y_; }
  const std::vector<uint8_t>& cells() const { return cells_; }

  /// Occupied, or outside the grid.
  bool occupied(int ix, int iy) const {
    if (ix < 0 || iy < 0 || ix >= width_ || iy >= height_) return true;
    return cells_[static_cast<std::size_t>(iy) * width_ + ix] != 0;
  }
  /// The cell containing world point (x, y), metres.
  /// Points far outside give a saturated index (NaN: -1), outside like every other index beyond the grid.
  int cellX(double x) const { return cellIndex((x - origin_x_) / resolution_); }
  int cellY(double y) const { return cellIndex((y - origin_y_) / resolution_); }
  bool occupiedAt(double x, double y) const { return occupied(cellX(x), cellY(y)); }

  /// 64-bit FNV-1a-style hash of size, resolution, origin and cells (cache keys: "is this still the map I
  /// prepared for?"). Computed once at construction - the grid cannot change afterwards.
  uint64_t contentHash() const { return hash_; }

 private:
  /// floor(cells) as an int, saturated at +-1e9 (beyond any grid: still outside) and -1 for NaN, so no
  /// float-to-int conversion overflows (undefined behaviour).
  static int cellIndex(double cells) {
    const double f = std::floor(cells);
    if (std::isnan(f)) return -1;
    constexpr double kSaturate = 1e9;
    return static_cast<int>(f < -kSaturate ? -kSaturate : f > kSaturate ? kSaturate : f);
  }

  uint64_t computeHash() const {
    uint64_t h = 1469598103934665603ULL;
    auto mix = [&h](uint64_t v) {
      h ^= v;
      h *= 0x100000001b3ULL;
      h ^= h >> 29;
    };
    mix(static_cast<uint64_t>(width_));
    mix(static_cast<uint64_t>(height_));
    for (double d : {resolution_, origin_x_, origin_y_}) {
      uint64_t b;
      std::memcpy(&b, &d, 8);
      mix(b);
    }
    const std::vector<uint8_t>& c = cells_;
    std::size_t i = 0;
    for (; i + 8 <= c.size(); i += 8) {
      uint64_t w;
      std::memcpy(&w, c.data() + i, 8);
      mix(w);
    }
    for (; i < c.size(); ++i) mix(c[i]);
    return h;
  }

  int width_ = 0, height_ = 0;
  double resolution_ = 1.0, origin_x_ = 0.0, origin_y_ = 0.0;
  std::vector<uint8_t> cells_;
  uint64_t hash_ = 0;
};

}  // namespace g2t::runtime
