#pragma once
/// @file occupancy_grid.hpp
/// A 2-D occupancy grid in memory: the world the planner checks the rig's footprint against.
///
/// Frame and units: cell (ix, iy) covers [origin_x + ix * resolution, origin_x + (ix + 1) * resolution) x
/// [origin_y + iy * resolution, ...) in metres, world frame. Row iy = 0 is the lowest y (unlike an image,
/// whose row 0 is the top; the map parsers flip). Everything outside the grid counts as occupied.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace g2t::runtime {

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// `occupied` has width * height entries, row-major from the lowest row; non-zero = occupied.
  OccupancyGrid(int width, int height, double resolution_m, double origin_x_m, double origin_y_m,
                std::vector<uint8_t> occupied)
      : width_(width), height_(height), resolution_(resolution_m), origin_x_(origin_x_m), origin_y_(origin_y_m),
        cells_(std::move(occupied)) {
    if (width <= 0 || height <= 0) {
      throw std::invalid_argument("occupancy grid size " + std::to_string(width) + " x " + std::to_string(height) +
                                  ": both must be positive");
    }
    if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
      throw std::invalid_argument("occupancy grid resolution " + std::to_string(resolution_m) + " m: must be positive");
    }
    if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m)) {
      throw std::invalid_argument("occupancy grid origin is not finite");
    }
    if (cells_.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
      throw std::invalid_argument("occupancy grid has " + std::to_string(cells_.size()) + " cells, expected " +
                                  std::to_string(static_cast<std::size_t>(width) * height));
    }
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
  int cellX(double x) const { return static_cast<int>(std::floor((x - origin_x_) / resolution_)); }
  int cellY(double y) const { return static_cast<int>(std::floor((y - origin_y_) / resolution_)); }
  bool occupiedAt(double x, double y) const { return occupied(cellX(x), cellY(y)); }

 private:
  int width_ = 0, height_ = 0;
  double resolution_ = 1.0, origin_x_ = 0.0, origin_y_ = 0.0;
  std::vector<uint8_t> cells_;
};

/// 64-bit FNV-1a-style hash of a grid's size, resolution, origin and cells (cache keys: "is this still
/// the map I prepared for?").
uint64_t gridHash(const OccupancyGrid& grid);

}  // namespace g2t::runtime
