#pragma once
// Independent reference implementations for the runtime tests: a plain Dijkstra over the lattice with
// the direction-of-last-primitive state, and an exact fine-sampled footprint check. Written separately
// from the runtime's A* and rasteriser on purpose (std containers, separating-axis tests).
#include <array>
#include <functional>
#include <tuple>
#include <map>
#include <vector>

#include "g2t/model/body_poses.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/path.hpp"
#include "g2t/runtime/primitive_set.hpp"

namespace g2t::runtime::synth {

using EdgeOk = std::function<bool(const LatticeState& from, uint32_t motion)>;
using Key = std::tuple<int, int, int, int>;  // x, y, heading, alpha

// One-to-all Dijkstra from `start`: cheapest cost to every reachable lattice state, minimised over the
// arriving direction. Its successors come straight from the library's kept primitives (start heading and
// steering, dx, dy, end, direction, cost), not from PrimitiveSet's motion table; `set` only translates a
// primitive into the motion index that edge_ok receives. `start_direction` is the direction of the motion that reached the start (0 none,
// +1 forward, -1 backward; a first motion the other way pays the switch cost). Edges failing edge_ok are
// skipped; states whose |x| or |y| exceeds `bound` are not entered, nor states costing more than
// max_cost (so the result is exact for every state whose cost is <= max_cost, and those beyond it are
// absent).
std::map<Key, double> dijkstraAll(const PrimitiveSet& set, const LatticeState& start, const EdgeOk& edge_ok,
                                  int bound, double max_cost = 1e300, int start_direction = 0);

// Does the rig, moved along `path` (linear interpolation between samples, sub-sampled so that no body
// point moves more than step_m), ever overlap an occupied cell's interior or leave the grid?
bool pathCollides(const OccupancyGrid& grid, const model::VehicleParams& v, const std::vector<PathSample>& path,
                  double step_m = 0.01);

// Cells whose interior the rig's exact rectangles overlap at pose p (cell indices of `grid`), and
// whether any corner lies outside the grid.
std::vector<std::pair<int, int>> exactCells(const OccupancyGrid& grid, const model::VehicleParams& v,
                                            const model::Pose<double>& p);

// The rectangle (4 corners) overlaps the open square [x0, x0 + s] x [y0, y0 + s] (separating axes).
bool rectOverlapsSquare(const std::array<model::Point<double>, 4>& rect, double x0, double y0, double s);

// Per-primitive cell footprints written independently of the runtime's rasteriser: the rig's exact
// rectangles along each kept primitive's stored samples joined linearly (the path the planner outputs),
// sampled so that no body point moves more than step_m between checked poses, each rectangle grown by
// grow_m on every side. closed = true counts a rectangle touching a cell's boundary (a stricter check than
// the runtime's when grow_m >= its delta / 2 + step_m / 2); closed = false counts only interior overlap
// with grow_m = 0 (a laxer check: exact at the checked poses). Cells are offsets from the start lattice
// point, so a grid must have its origin on a multiple of its resolution and lattice resolution / cell
// size must be an integer (std::invalid_argument otherwise).
class ReferenceFootprints {
 public:
  ReferenceFootprints(const schema::Library& lib, double cell_m, double grow_m, double step_m, bool closed);
  // The primitive moved from s touches no occupied cell and stays inside `grid`.
  bool free(const OccupancyGrid& grid, const LatticeState& s, int32_t primitive) const;

 private:
  double cell_m_;
  int per_lattice_;  // cells per lattice step
  std::vector<std::vector<std::pair<int, int>>> cells_;  // per primitive (empty for reduced ones)
};

}  // namespace g2t::runtime::synth
