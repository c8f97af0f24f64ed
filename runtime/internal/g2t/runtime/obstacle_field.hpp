#pragma once
/// @file obstacle_field.hpp
/// ObstacleDistanceField: an admissible lower bound, per lattice point, on the cost (m, the unit of
/// primitive costs) of reaching one goal through the free part of an occupancy grid (scale x the
/// octile geodesic distance of the trailer axle over passable lattice cells, optionally coarsened);
/// +infinity where no free path exists. Proof, coarsening trade-off and what was tried:
/// runtime/README.md ("The obstacle-distance field"). O(V) per goal for V lattice points; the per-map
/// masks are cached while the map is unchanged. Not thread-safe (one per planner).

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "g2t/runtime/occupancy_grid.hpp"

namespace g2t::runtime {

class ObstacleDistanceField {
 public:
  /// Computes the field for the goal at lattice point (goal_x, goal_y) of a lattice with resolution
  /// `lattice_resolution_m` (its origin is the world origin) on `grid`. scale = min(1, backward_factor)
  /// in (0, 1]. Returns false (field empty: lowerBound gives 0) if the goal is off the grid. Throws
  /// std::invalid_argument for a non-positive resolution or a scale outside (0, 1].
  /// `coarsening` c in [1, 64] (runtime/README.md; std::invalid_argument otherwise).
  bool compute(const OccupancyGrid& grid, double lattice_resolution_m, double scale, int32_t goal_x, int32_t goal_y,
               int coarsening = 1);

  /// The per-map part of compute() (edge masks, components), so that a later compute() on the same map
  /// pays only for the goal: cached while the map is unchanged. Same arguments and exceptions as compute().
  void prepareMap(const OccupancyGrid& grid, double lattice_resolution_m, int coarsening = 1);

  bool valid() const { return !bound_.empty(); }

  /// Lower bound (m) on the cost from lattice point (x, y) to the goal; +inf if no free path exists; 0
  /// for points off the field (no information) or when the field is empty.
  double lowerBound(int32_t x, int32_t y) const {
    if (c_ == 1) {
      const int32_t ix = x - x0_, iy = y - y0_;
      if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return 0.0;
      return bound_[static_cast<std::size_t>(iy) * nx_ + ix];
    }
    if (goal_label_ != 0) {  // another component than the goal's at lattice resolution: no plan
      const int32_t lx = x - lx0_, ly = y - ly0_;
      if (lx >= 0 && ly >= 0 && lx < lnx_ && ly < lny_ &&
          label_[static_cast<std::size_t>(ly) * lnx_ + lx] != goal_label_) {
        return std::numeric_limits<double>::infinity();
      }
    }
    const int32_t i = floorDiv(x), j = floorDiv(y);
    const int fx = x - i * c_, fy = y - j * c_;
    const int32_t ix = i - x0_, iy = j - y0_;
    if (ix < 0 || iy < 0 || ix + 1 >= nx_ || iy + 1 >= ny_) return 0.0;
    const float* b = bound_.data() + static_cast<std::size_t>(iy) * nx_ + ix;
    const float* d = corner_.data() + (static_cast<std::size_t>(fy) * c_ + fx) * 4;
    // Corners joined to (x, y) inside a passable cell: all four inside a cell, two on an edge, one on a vertex.
    float m = b[0] - d[0];
    if (fx) m = std::max(m, b[1] - d[1]);
    if (fy) m = std::max(m, b[nx_] - d[2]);
    if (fx && fy) m = std::max(m, b[nx_ + 1] - d[3]);
    return m > 0.0f ? m : 0.0;
  }
  int coarsening() const { return c_; }
  /// Heap memory (masks, labels, field, scratch), bytes.
  std::size_t memoryBytes() const {
    return corner_.capacity() * sizeof(float) + pass_.capacity() + dist_.capacity() * sizeof(double) +
           bound_.capacity() * sizeof(float) + label_.capacity() * sizeof(uint32_t);
  }

  /// Sweeps the last compute() needed (0 when it fell back to Dijkstra); for benchmarks.
  int sweeps() const { return sweeps_; }

 private:
  /// Rebuilds the vertex grid and edge masks unless `grid` is the one they were built for.
  void prepareMasks(const OccupancyGrid& grid, double vertex_spacing_m);
  /// Rebuilds label_ (components at lattice resolution) unless `grid` is the one it was built for.
  void prepareLabels(const OccupancyGrid& grid, double lattice_resolution_m);
  /// The vertex grid covering `grid` at `spacing` m and its per-vertex edge masks.
  static void buildMasks(const OccupancyGrid& grid, double spacing, int32_t& x0, int32_t& y0, int32_t& nx,
                         int32_t& ny, std::vector<uint8_t>& pass);

  int32_t floorDiv(int32_t v) const { return v >= 0 ? v / c_ : -((-v + c_ - 1) / c_); }

  int c_ = 1;                                  // coarsening: vertices at every c-th lattice point
  int32_t x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;  // vertices [x0, x0 + nx) x [y0, y0 + ny), in units of c points
  std::vector<float> corner_;                  // [fy][fx][corner]: scale |q v|, m, rounded up
  std::vector<uint8_t> pass_;                  // per vertex: bit k = edge to neighbour k allowed
  std::vector<double> dist_;                   // scratch, octile lattice steps
  std::vector<float> bound_;                   // per vertex, m, rounded down
  uint64_t mask_key_ = 0;                      // hash of the grid + resolution the masks are for
  bool have_masks_ = false;
  // Components at lattice resolution (coarsening > 1 only): label per lattice point, 0 = isolated.
  int32_t lx0_ = 0, ly0_ = 0, lnx_ = 0, lny_ = 0;
  std::vector<uint32_t> label_;
  uint32_t goal_label_ = 0;  // 0: no component test
  uint64_t label_key_ = 0;
  bool have_labels_ = false;
  int sweeps_ = 0;
};

}  // namespace g2t::runtime
