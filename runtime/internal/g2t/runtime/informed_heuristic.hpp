#pragma once
/// @file informed_heuristic.hpp
/// The planner's heuristic: max(look-up table or Euclidean base, heading bound, directional bound,
/// lateral bound, goal-arrival restriction, obstacle-distance field on the axle-clearance map, and - built
/// by the staged search on small maps only - the heading-aware obstacle bound), every
/// term an admissible lower bound on the remaining cost (m of weighted trailer path, the unit of
/// primitive costs); the arguments are in runtime/README.md ("Why the heuristic is admissible", items
/// 1-7 referenced below). State: per library and immutable after construction (InformedBounds: heading
/// table, D_u, lateral bound, the axle's clearance radius) - shareable between threads; per map
/// (prepareMap: eroded map, field masks and components) and per goal (prepare: field, arrival) in
/// InformedHeuristic - one per thread; prepare()/prepareMap() must not run concurrently with estimate().

#include <chrono>
#include <cstdint>
#include <memory>
#include <vector>

#include "g2t/runtime/heuristic.hpp"
#include "g2t/runtime/lateral_bound.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/obstacle_field.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/planner_options.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

class CollisionChecker;
class LookupTableHeuristic;
namespace detail {
class AxleClearanceMap;      // runtime/src/axle_clearance.hpp
class HeadingObstacleBound;  // runtime/src/heading_obstacle_bound.hpp
}

/// kappa_max of the library's (non-reduced) primitives, rad per metre of trailer path; 0 when no
/// primitive turns; +infinity if a primitive turns with zero length (the bound is then useless).
double maxHeadingRate(const schema::Library& lib);

/// The directional potential bound (runtime/README.md, item 3).
class DirectionalBound {
 public:
  /// Over the motions of `set`. `directions`: K >= 1 equally spaced unit vectors u_k (angle 2 pi k / K).
  /// `threads`: workers over the directions (0: one per hardware thread); the bound is the same for any
  /// count. `stored`: the table D_u as table() returns it for this set and count (the library's /bounds),
  /// read in place instead of computed (it must outlive the bound; std::invalid_argument if its size
  /// does not fit).
  DirectionalBound(const PrimitiveSet& set, int directions, int threads = 1, const std::vector<float>* stored = nullptr);
  /// Lower bound on the cost from `from` to `goal`, m (+infinity if the goal's (heading, alpha) cannot
  /// be reached from `from`'s at all). `arrival`: 0 any last motion, 1 only forward, 2 only backward
  /// (the minimum D_u over paths whose last motion has that direction). `last`: the direction of the
  /// motion that reached `from` (0 none, 1 forward, 2 backward); a path starting the other way pays the
  /// switch cost, which D_u then includes.
  double estimate(const LatticeState& from, const LatticeState& goal, int arrival = 0, int last = 0) const;
  int directions() const { return k_; }
  /// D_u, [start][last][goal][arrival][k].
  std::vector<float> table() const {
    return std::vector<float>(table_, table_ + static_cast<std::size_t>(k_) * starts_ * 3 * starts_ * 3);
  }
  /// Heap memory of the bound's own table (0 when it reads a stored one), bytes.
  std::size_t memoryBytes() const { return d_.capacity() * sizeof(float); }

 private:
  int k_ = 0, starts_ = 0, alphas_ = 0;
  double scale_res_ = 0.0;         // scale * lattice resolution, m per cell
  std::vector<double> ux_, uy_;    // per direction
  std::vector<double> sux_, suy_;  // scale_res_ * (ux_, uy_)
  // [start][last 0 none / 1 forward / 2 backward][goal][arrival 0 any / 1 forward / 2 backward][k],
  // rounded down to float (half the memory of double; an estimate reads K contiguous values).
  std::vector<float> d_;
  const float* table_ = nullptr;  // d_ or the stored table
};

/// The per-library part of InformedHeuristic: the base estimate (look-up table or Euclidean), the heading,
/// directional and lateral bounds, built once. Immutable after construction: any number of
/// InformedHeuristics (one per planning thread) may read one InformedBounds at once. `base` (and `set`)
/// must outlive it.
class InformedBounds {
 public:
  InformedBounds(const schema::Library& lib, const Heuristic& base, const InformedHeuristicOptions& options = {});
  /// With the directional and lateral bounds and the goal-arrival check (they need the motion set).
  /// `stored`: the library's precomputed tables for this set and options (stored_bounds.hpp decides),
  /// taken instead of computed; null: computed here.
  InformedBounds(const PrimitiveSet& set, const Heuristic& base, const InformedHeuristicOptions& options = {},
                 const schema::BoundTable* stored = nullptr);

  /// max(base, heading, directional, lateral) from `from` (reached by a motion of direction `last`) to
  /// `goal` under arrival restriction `arrival` (0 any, 1 forward, 2 backward; 3 none free is the
  /// caller's); the map-free part of InformedHeuristic::estimateAfter.
  double estimate(const LatticeState& from, int last, const LatticeState& goal, int arrival) const;
  /// Goal arrival (item 4): 0 any, 1 only forward, 2 only backward, 3 none of the motions into `goal` is
  /// free on `checker`'s map. 0 without a motion set.
  int goalArrival(const CollisionChecker& checker, const LatticeState& goal) const;

  const InformedHeuristicOptions& options() const { return options_; }
  double headingRate() const { return kappa_; }
  double scale() const { return scale_; }
  double resolution() const { return resolution_; }
  /// The obstacle bound's precondition: the trailer axle lies inside the trailer rectangle.
  bool axleInsideTrailer() const { return axle_inside_trailer_; }
  /// The trailer rectangle (body frame), for the axle-clearance erosion (item 6).
  const model::BodyRect& trailer() const { return trailer_; }
  /// Heap memory of the bounds (heading, directional and lateral tables), bytes.
  std::size_t memoryBytes() const;
  /// The motion set (null with the Library-only constructor).
  const PrimitiveSet* primitiveSet() const { return set_; }
  const DirectionalBound* directional() const { return directional_.get(); }
  const LateralBound* lateral() const { return lateral_.get(); }
  /// Whether the tables came from the library (the constructor's `stored`).
  bool stored() const { return stored_; }

 private:
  InformedBounds(const schema::Library& lib, const Heuristic& base, const InformedHeuristicOptions& options, double kappa);
  const Heuristic* base_;
  const LookupTableHeuristic* table_ = nullptr;  // base_ when it is the look-up table
  double exact_below_ = 0.0;  // table values below this are exact free-space optima (cap, shrunk)
  InformedHeuristicOptions options_;
  double scale_;             // min(1, backward_factor)
  double resolution_;        // lattice resolution, m
  double heading_factor_;    // scale / kappa_max, m per rad (0 if unusable)
  double kappa_;
  bool axle_inside_trailer_;  // precondition of the obstacle bound
  model::BodyRect trailer_;
  std::vector<double> heading_angles_;
  int headings_ = 0;
  std::vector<double> heading_bound_;  // [from heading][goal heading], m; empty when off
  std::unique_ptr<DirectionalBound> directional_;
  std::unique_ptr<LateralBound> lateral_;
  const PrimitiveSet* set_ = nullptr;  // for the arrival check; null with the Library-only constructor
  bool stored_ = false;
};

/// max(base estimate, heading bound, directional bound, lateral bound, obstacle distance) - the planner's
/// heuristic.
/// `base` is the look-up table or the Euclidean bound and must outlive this object. Where the table holds
/// a value below its cost cap - the exact free-space optimum - the free-space bounds (Euclid, heading,
/// directional) cannot add to it and are skipped: inside the window an estimate is one table read plus
/// the field. prepare() computes the obstacle field for one (map, goal); estimate() for any other goal
/// ignores the field. Thread safety: the per-library bounds (InformedBounds) may be shared; the
/// per-(map, goal) state here may not - one InformedHeuristic per thread.
class InformedHeuristic final : public Heuristic {
 public:
  /// Builds and owns its bounds (InformedBounds with the same arguments).
  InformedHeuristic(const schema::Library& lib, const Heuristic& base, const InformedHeuristicOptions& options = {});
  InformedHeuristic(const PrimitiveSet& set, const Heuristic& base, const InformedHeuristicOptions& options = {});
  /// Reads shared bounds (which must outlive this object); options are bounds.options().
  explicit InformedHeuristic(const InformedBounds& bounds);
  ~InformedHeuristic() override;

  /// (Re)computes the obstacle field for `goal` on `grid` unless it is already the cached one (same grid
  /// contents, geometry and goal position), and - with `checker` (for `grid`) - the goal's arrival
  /// restriction (runtime/README.md, item 4). Returns true if the field was recomputed.
  bool prepare(const OccupancyGrid& grid, const LatticeState& goal, const CollisionChecker* checker = nullptr);

  /// The per-map part of prepare() (the obstacle field's masks and components) for `grid`, cached while
  /// it is unchanged; the planner calls it with its other per-map work. With `checker` (for `grid`) and
  /// options.axle_clearance, on the map eroded about the trailer axle.
  void prepareMap(const OccupancyGrid& grid, const CollisionChecker* checker = nullptr);

  double estimate(const LatticeState& from, const LatticeState& goal) const override;
  /// With the direction of the motion that reached `from` (the directional bound charges the switch).
  double estimateAfter(const LatticeState& from, int last, const LatticeState& goal) const override;

  /// Drops the per-goal caches - obstacle field and goal-arrival check - so that the next prepare()
  /// recomputes both; for benchmarks.
  void forget() {
    field_for_goal_ = false;
    arrival_for_goal_ = false;
    heading_for_goal_ = false;
  }

  /// Item 7 of the file comment: builds the heading-aware obstacle bound for (start, goal) on the map of
  /// the last prepare() (which must have had `checker`, for the eroded map), within the node budget of
  /// options().heading_obstacle_nodes. Returns false (bound unused) when it is off or cannot be built
  /// (no motion set, no eroded map, the map too large). Dropped by the next prepare() or forget().
  bool prepareHeadingBound(const CollisionChecker& checker, const LatticeState& start, const LatticeState& goal,
                           std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max());
  /// Whether prepareHeadingBound() would build the bound on `checker`'s map: it is on, and the relaxed
  /// lattice's free nodes (lattice points in free eroded cells x headings) fit its node budget. Per map
  /// (cached): one pass over the lattice points.
  bool headingBoundFits(const CollisionChecker& checker);
  /// The bound of the last prepareHeadingBound(), or null.
  const detail::HeadingObstacleBound* headingBound() const;

  double headingRate() const { return bounds_->headingRate(); }
  const ObstacleDistanceField& field() const { return field_; }
  const InformedBounds& bounds() const { return *bounds_; }
  /// Heap memory of the per-(map, goal) state (obstacle field, heading-aware bound), bytes; the bounds are
  /// not included.
  std::size_t memoryBytes() const;

 private:
  std::unique_ptr<InformedBounds> owned_;  // set by the owning constructors
  const InformedBounds* bounds_;
  ObstacleDistanceField field_;
  // Per library: the axle's clearance radius; per map: the eroded map (axle_clearance.hpp).
  std::unique_ptr<detail::AxleClearanceMap> clearance_;
  std::unique_ptr<detail::AxleClearanceMap> corner_clearance_;  // for the heading-aware bound's corner disks
  /// The map the obstacle field works on: the eroded one when available, else `grid`.
  const OccupancyGrid& fieldGrid(const OccupancyGrid& grid, const CollisionChecker* checker);
  void initClearance();
  int arrival_ = 0;
  bool arrival_for_goal_ = false;
  LatticeState arrival_goal_{};
  const CollisionChecker* arrival_checker_ = nullptr;
  uint64_t arrival_grid_hash_ = 0;
  std::unique_ptr<detail::HeadingObstacleBound> heading_;  // built at first use (item 7)
  bool heading_for_goal_ = false;
  LatticeState heading_goal_{};
  std::size_t free_nodes_ = 0;  // HeadingObstacleBound::freeNodes of the eroded map with this hash
  uint64_t free_nodes_key_ = 0;
  bool have_free_nodes_ = false;
  bool field_for_goal_ = false;
  LatticeState field_goal_{};
  uint64_t field_grid_hash_ = 0;
};

}  // namespace g2t::runtime
