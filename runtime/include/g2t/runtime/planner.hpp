#pragma once
/// @file planner.hpp
/// The whole runtime pipeline in one object: snap start/goal onto the lattice, check them, run A*, and
/// return the plan as library primitives and a dense world-frame path. Owns the PrimitiveSet, the
/// heuristic (InformedHeuristic: max of the library's look-up table - or the Euclidean bound if it has
/// none -, the heading-rate bound and the obstacle distance) and the A* buffers. Caches, so that repeated
/// plans pay only for the search: the swept-footprint table for the last map resolution / origin phase
/// (rebuilt only when that changes), the collision checker for the last map (keyed by the grid's address,
/// cell buffer and a hash of its contents) and the obstacle-distance field for the last (map, goal). The Library must outlive the Planner. Not thread-safe: one Planner per thread.

#include <memory>
#include <vector>

#include "g2t/runtime/astar.hpp"
#include "g2t/runtime/heuristic.hpp"
#include "g2t/runtime/informed_heuristic.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/path.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/runtime/swept_footprint.hpp"

namespace g2t::runtime {

struct PlannerOptions {
  SearchLimits limits;
  SweptFootprintOptions footprint;
  ValidationTolerances validation;
  /// Use Library::heuristic when present. The table is far better informed (headings, non-holonomy)
  /// than the Euclidean bound, typically cutting expansions by one to two orders of magnitude; off
  /// only for comparisons.
  bool use_lookup_table = true;
  /// Lazy edge evaluation in A* (astar.hpp): collision-check an edge only when it is popped. Same
  /// optimal cost; with an informed heuristic it removes most collision checks. Off only for comparisons.
  bool lazy_edges = true;
  /// Extra admissible bounds on top of the table (informed_heuristic.hpp); on by default.
  InformedHeuristicOptions informed;
  /// Densest spacing of the output path's samples, m of trailer travel. 0.1 m: finer than any
  /// controller's look-ahead needs, and a 100 m plan is still only ~1000 samples.
  double path_spacing_m = 0.1;
  /// w >= 1. 1 (default): A* returns the lattice optimum. Above 1: weighted A* (f = g + w h), which returns
  /// a plan costing at most w x the optimum - PlanResult::suboptimality_bound reports w - and usually
  /// expands far fewer states where obstacles force manoeuvres the bounds do not see (bench/README.md,
  /// cluttered yards). no_path answers stay exact (the search still exhausts what it must).
  double suboptimality_bound = 1.0;
};

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  double cost = 0.0;                   ///< m, incl. direction-switch costs (only when found)
  std::vector<PlannedMotion> motions;  ///< the primitive sequence, in driving order
  std::vector<PathSample> path;        ///< dense world-frame path (only when found)
  SearchStats stats;
  SnapResult start, goal;              ///< the lattice states planned between and how far snapping moved
  double footprint_build_s = 0.0;      ///< time spent (re)building the swept-footprint table, s
  double map_prepare_s = 0.0;          ///< time spent on a new map's collision checker and obstacle-field masks, s
  double heuristic_prepare_s = 0.0;    ///< time spent on the obstacle-distance field for a new (map, goal), s
  double suboptimality_bound = 1.0;    ///< cost <= this x the lattice optimum (PlannerOptions::suboptimality_bound)
};

class Planner {
 public:
  /// Validates the library (std::invalid_argument naming the first inconsistency).
  explicit Planner(const schema::Library& lib, const PlannerOptions& options = {});

  /// Snaps start and goal onto the lattice and plans between them.
  PlanResult plan(const OccupancyGrid& grid, const ContinuousState& start, const ContinuousState& goal);
  /// Plans between lattice states (no snapping; offsets reported as zero).
  PlanResult plan(const OccupancyGrid& grid, const LatticeState& start, const LatticeState& goal);

  const PrimitiveSet& primitives() const { return set_; }
  const Heuristic& heuristic() const { return *heuristic_; }
  /// Forgets the per-goal caches (obstacle field, goal-arrival check) so that the next plan pays for them
  /// again; benchmarks.
  void forgetGoalCache() { heuristic_->forget(); }
  /// The per-map precomputation for `grid`: the swept-footprint table (built on first use for its
  /// resolution and phase), the collision checker and the obstacle field's masks for this grid
  /// (checkerFor), so that a following plan() on the same grid pays only for planning. Returns the table.
  const SweptFootprints& footprintsFor(const OccupancyGrid& grid);
  /// The collision checker for `grid` (footprint table, checker and the heuristic's per-map part built
  /// on first use / map change).
  const CollisionChecker& checkerFor(const OccupancyGrid& grid);

 private:
  const schema::Library* lib_;
  PlannerOptions options_;
  PrimitiveSet set_;
  std::unique_ptr<Heuristic> base_heuristic_;
  std::unique_ptr<InformedHeuristic> heuristic_;
  std::unique_ptr<Heuristic> weighted_;  // w x heuristic_ when suboptimality_bound > 1, else null
  std::unique_ptr<SweptFootprints> footprints_;
  std::unique_ptr<CollisionChecker> checker_;
  const OccupancyGrid* checker_grid_ = nullptr;
  const uint8_t* checker_cells_ = nullptr;
  uint64_t checker_hash_ = 0;
  AStarSearch search_;
  const SweptFootprints& tableFor(const OccupancyGrid& grid);
  double last_build_s_ = 0.0, last_map_s_ = 0.0;
};

}  // namespace g2t::runtime
