#pragma once
/// @file informed_heuristic.hpp
/// Cheap admissible bounds that add information the free-space look-up table lacks, combined with it
/// by max() (a max of lower bounds is a lower bound). Units: metres of weighted trailer path, the unit
/// of primitive costs. Both bounds below use scale = min(1, backward_factor): a primitive costs at
/// least scale x its trailer path length, and switch costs are >= 0.
///
/// 1. Heading bound (HeadingRateBound). kappa_max = max over the primitives of |total trailer heading
///    change| / length_m (rad/m; the total change is the sum of the wrapped sample-to-sample changes).
///    Along any lattice path the heading changes sum to theta_goal - theta_from + 2 pi k, so
///    sum_i |dtheta_i| >= |wrap(theta_goal - theta_from)|, while |dtheta_i| <= kappa_max length_i.
///    Hence cost >= scale |wrap(dtheta)| / kappa_max. Helps wherever the table is blind (outside its
///    window): turning the trailer around costs at least pi / kappa_max.
///
/// 2. Obstacle distance (ObstacleDistanceField), the Nav2 idea made exact. The trailer rear axle lies
///    inside the trailer rectangle, so every cell it passes is in the swept footprint, i.e. free: its
///    path is a curve inside U = union of the free closed map cells, and cost >= scale x length of the
///    shortest curve in U. U's boundary vertices are grid vertices, so a shortest curve between two grid
///    vertices is a polyline with grid-vertex corners, each segment inside U. A Dijkstra on grid
///    vertices, 8-connected (axis step 1 cell, diagonal sqrt 2) where an axis edge is allowed when one of
///    its two cells is free and a diagonal when the cell it crosses is free, follows every such segment
///    (a,b) with a digital line of length octile(a,b) <= sqrt(4 - 2 sqrt 2) |(a,b)| = 1.0824 |(a,b)|
///    (each step lies in the free cell the segment crosses in that column). With p and q snapped to the
///    nearest corner of their (free) cells, off by e_p and e_q cells:
///        length >= D(v_p) / 1.0824 - e_p - e_q   (cells),
///    D the vertex distance from q's corner. Unreachable vertices give +infinity (no path exists).
///    Computed once per (map, goal) in O(V log V); the planner caches it.
///
/// 3. Directional potential bound (DirectionalBound), combining distance and heading. For any fixed unit
///    vector u, give every motion (heading-alpha a -> b, displacement d, cost c, direction) the reduced
///    weight w_u = c - scale (d . u) >= 0 (c >= scale length >= scale |d|). Along a lattice path from p
///    to q the costs add up to  sum c = sum w_u + scale (q - p) . u  (switch costs go into w_u as they
///    are). sum w_u is at least the cheapest w_u-path in the small graph of (heading, alpha, last
///    direction) nodes from the start's (heading, alpha) (no last direction) to the goal's, D_u[s][g].
///    Hence  cost >= scale (q - p) . u + D_u[s][g]  for every u; the estimate is the max over K fixed
///    directions. It captures "the trailer faces away from the goal, so it must turn around AND cover the
///    distance": e.g. start facing away from a goal 146 m off gives ~146 m + the cost of a U-turn that
///    makes no progress, where the max of the separate bounds gives only 146 m. D_u is computed once per
///    library (K x starts small Dijkstras; ~ms).

#include <cstdint>
#include <memory>
#include <vector>

#include "g2t/runtime/heuristic.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

/// kappa_max of the library's (non-reduced) primitives, rad per metre of trailer path; 0 when no
/// primitive turns; +infinity if a primitive turns with zero length (the bound is then useless).
double maxHeadingRate(const schema::Library& lib);

/// Admissible lower bound on the trailer path length from one world point to a fixed goal point
/// through the free cells of a grid (see file comment, item 2).
class ObstacleDistanceField {
 public:
  ObstacleDistanceField() = default;
  /// Runs the vertex Dijkstra from the goal point (world frame, m). Returns false (field empty) if
  /// the goal lies outside the grid.
  bool compute(const OccupancyGrid& grid, double goal_x_m, double goal_y_m);
  bool valid() const { return !dist_.empty(); }
  /// Lower bound (m, unweighted trailer path length) from world point (x, y) to the goal; +infinity if
  /// no free path exists, 0 if the point is outside the grid (no information). Only meaningful for
  /// points whose containing cells are free (true for every state the search reaches).
  double lowerBound(double x_m, double y_m) const;

 private:
  int vw_ = 0, vh_ = 0;  // vertices per row / column: width + 1, height + 1
  double res_ = 1.0, ox_ = 0.0, oy_ = 0.0, goal_snap_cells_ = 0.0;
  std::vector<float> dist_;  // cells, per vertex (float: >= 7 significant digits, rounded down below)
};

/// The directional potential bound (file comment, item 3).
class DirectionalBound {
 public:
  /// `directions`: K >= 1 equally spaced unit vectors u_k (angle 2 pi k / K).
  DirectionalBound(const schema::Library& lib, const std::vector<Motion>& motions,
                   const std::vector<uint32_t>& start_offsets, int directions);
  /// Lower bound on the cost from `from` to `goal`, m (+infinity if the goal's (heading, alpha) cannot
  /// be reached from `from`'s at all).
  double estimate(const LatticeState& from, const LatticeState& goal) const;
  int directions() const { return k_; }

 private:
  int k_ = 0, starts_ = 0, alphas_ = 0;
  double scale_res_ = 0.0;         // scale * lattice resolution, m per cell
  std::vector<double> ux_, uy_;    // per direction
  std::vector<double> d_;          // [start][goal][k]
};

/// Tunables of InformedHeuristic. Both bounds are admissible, so the defaults turn them on; turning one
/// off only serves comparisons (it can only increase expansions).
struct InformedHeuristicOptions {
  bool heading_bound = true;
  bool obstacle_distance = true;
  /// Directions of the directional bound; 0 turns it off. Each estimate takes the max over all of them
  /// (one dot product and one look-up each), so more directions give a slightly tighter bound (the best
  /// u is the direction to the goal) for a linearly growing cost per estimate. 16 (22.5 degrees): the
  /// bound at the best of 16 is within cos(11.25 deg) = 98% of the distance term at the exact direction.
  int directions = 16;
};

/// max(base estimate, heading bound, obstacle distance) - the planner's heuristic. `base` is the look-up
/// table or the Euclidean bound and must outlive this object. prepare() computes the obstacle field for
/// one (map, goal); estimate() for any other goal ignores the field. Not thread-safe across prepare().
class InformedHeuristic final : public Heuristic {
 public:
  InformedHeuristic(const schema::Library& lib, const Heuristic& base, const InformedHeuristicOptions& options = {});
  /// With the directional bound (needs the search's motion set).
  InformedHeuristic(const PrimitiveSet& set, const Heuristic& base, const InformedHeuristicOptions& options = {});

  /// (Re)computes the obstacle field for `goal` on `grid` unless it is already the cached one (same grid
  /// contents, geometry and goal position). Returns true if it was recomputed.
  bool prepare(const OccupancyGrid& grid, const LatticeState& goal);

  double estimate(const LatticeState& from, const LatticeState& goal) const override;

  /// Drops the cached obstacle field (the next prepare() recomputes it); for benchmarks.
  void forget() { field_for_goal_ = false; }

  double headingRate() const { return kappa_; }
  const ObstacleDistanceField& field() const { return field_; }

 private:
  const Heuristic* base_;
  InformedHeuristicOptions options_;
  double scale_;             // min(1, backward_factor)
  double resolution_;        // lattice resolution, m
  double heading_factor_;    // scale / kappa_max, m per rad (0 if unusable)
  double kappa_;
  bool axle_inside_trailer_;  // precondition of the obstacle bound
  std::vector<double> heading_angles_;
  int headings_ = 0;
  std::vector<double> heading_bound_;  // [from heading][goal heading], m; empty when off
  ObstacleDistanceField field_;
  std::unique_ptr<DirectionalBound> directional_;
  // The field's bound (m, already x scale) sampled at the lattice points over the grid, so that an
  // estimate is one look-up in a table k^2 times smaller than the vertex field (hot in cache).
  std::vector<float> lattice_bound_;
  int32_t lx0_ = 0, ly0_ = 0, lw_ = 0, lh_ = 0;
  bool field_for_goal_ = false;
  int32_t field_gx_ = 0, field_gy_ = 0;
  uint64_t field_grid_hash_ = 0;
};

/// 64-bit FNV-1a-style hash of a grid's size, resolution, origin and cells (cache keys).
uint64_t gridHash(const OccupancyGrid& grid);

}  // namespace g2t::runtime
