#pragma once
/// @file obstacle_field.hpp
/// ObstacleDistanceField: an admissible lower bound, per lattice point, on the cost (m, the unit of
/// primitive costs) of reaching one goal through the free part of an occupancy grid - the Nav2 "obstacle
/// heuristic" made exact.
///
/// Why it is a lower bound. The trailer rear axle lies inside the trailer rectangle, so along any
/// collision-free plan it only passes free map cells: its path is a curve in U = union of the free
/// closed map cells, and a plan costs at least scale x that curve's length (scale = min(1,
/// backward_factor); switch costs are >= 0). The field works on the *lattice* grid: vertices are the
/// lattice points, coarse cells the r x r squares between them, and a coarse cell is passable when some
/// map cell overlapping it is free; the union U' of passable coarse cells contains U, so shortest
/// curves in U' are no longer than in U. A shortest curve in U' between two vertices is a polyline with
/// corners at vertices, each segment inside U'; an 8-connected Dijkstra over the vertices (axis step 1,
/// diagonal sqrt 2; an axis edge allowed when one of its two coarse cells is passable, a diagonal when
/// the cell it crosses is) follows every such segment (a, b) with a digital line of length
/// octile(a, b) <= sqrt(4 - 2 sqrt 2) |ab| = 1.0824 |ab|. Start and goal are lattice points, so no
/// snapping terms arise.
///
/// Unreachable points get +infinity (a proof that no plan exists from there). Thin obstacles - a wall
/// narrower than a lattice cell with free map cells on both sides inside one coarse cell - do not
/// block the coarse grid; the bound is then weaker there, never wrong.
///
/// Tried and dropped: seeding the field with the look-up table's values where a plan first enters the
/// table's window ("you still have to get into the goal from there"). With primitives longer than the
/// window's radius (the paper's reach 34.5 m, the window 30 m) the goal itself is such an entry state,
/// so the seeded field never exceeds this one.
///
/// Cost: O(V) per goal for V lattice points on the map (chamfer sweeps, Dijkstra if a maze needs more
/// than a few); the passability masks depend on the map only and are reused while it is unchanged.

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
  bool compute(const OccupancyGrid& grid, double lattice_resolution_m, double scale, int32_t goal_x, int32_t goal_y);

  bool valid() const { return !bound_.empty(); }

  /// Lower bound (m) on the cost from lattice point (x, y) to the goal; +inf if no free path exists; 0
  /// for points off the field (no information) or when the field is empty.
  double lowerBound(int32_t x, int32_t y) const {
    const int32_t ix = x - x0_, iy = y - y0_;
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return 0.0;
    return bound_[static_cast<std::size_t>(iy) * nx_ + ix];
  }

  /// Sweeps the last compute() needed (0 when it fell back to Dijkstra); for benchmarks.
  int sweeps() const { return sweeps_; }

 private:
  /// Rebuilds the vertex grid and edge masks unless `grid` is the one they were built for.
  void prepareMasks(const OccupancyGrid& grid, double lattice_resolution_m);

  int32_t x0_ = 0, y0_ = 0, nx_ = 0, ny_ = 0;  // lattice points [x0, x0 + nx) x [y0, y0 + ny)
  std::vector<uint8_t> pass_;                  // per vertex: bit k = edge to neighbour k allowed
  std::vector<double> dist_;                   // scratch, octile lattice steps
  std::vector<float> bound_;                   // per vertex, m, rounded down
  uint64_t mask_key_ = 0;                      // hash of the grid + resolution the masks are for
  bool have_masks_ = false;
  int sweeps_ = 0;
};

}  // namespace g2t::runtime
