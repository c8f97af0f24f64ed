#pragma once
/// @file planner.hpp
/// Planning with a primitive library: a PlanningContext holds everything that depends on the library
/// only (motion set, heuristic tables, swept footprints), built once and then immutable; a Planner holds
/// one thread's search buffers and its per-map and per-goal state, and reads a shared context.
/// How a plan is made (snapping, collision check, heuristics, search, path): runtime/README.md.
///
/// Thread safety. A PlanningContext is immutable after construction: any number of Planners, on any
/// threads, may read one context at once, without locks. A Planner is not thread-safe: one per thread (or
/// one at a time). The context (and the Library it reads) must outlive every Planner on it; OccupancyGrids
/// passed to plan() are only read during the call and may be shared between threads.
///
/// Maps of any resolution. The swept footprints are rasterised once per context, for cells of the checker
/// resolution c (ContextOptions::checker_resolution_m, default half the lattice resolution) with a cell
/// corner on every lattice point. A map of exactly that resolution whose origin lies on a multiple of c is
/// checked as it is; any other map (another resolution, any origin offset) is checked on a checker grid
/// derived from it once per map: a checker cell is occupied when an occupied map cell, or the outside of the
/// map, overlaps it with positive area. The check stays conservative - a path the planner accepts touches no
/// occupied map cell and stays on the map - and is at most one checker cell (plus the footprint's own
/// rasterisation bound, runtime/README.md) more cautious than a check on the map's own cells.
///
/// Units: metres, radians, seconds; world frame = the map's frame; the lattice origin is the world origin.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/occupancy_grid.hpp"
#include "g2t/runtime/path.hpp"
#include "g2t/runtime/plan_status.hpp"
#include "g2t/runtime/planner_options.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

class Heuristic;
class InformedBounds;
class PrimitiveSet;
class SweptFootprints;
namespace internal {
struct Access;  // tests and benchmarks reach the internals through it (planner_access.hpp, not installed)
}

struct PlanResult {
  PlanStatus status = PlanStatus::kNoPath;
  double cost = 0.0;                   ///< m, incl. direction-switch costs (only when found)
  std::vector<PlannedMotion> motions;  ///< the primitive sequence, in driving order
  std::vector<PathSample> path;        ///< dense world-frame path (only when found)
  SearchStats stats;
  SnapResult start, goal;              ///< the lattice states planned between and how far snapping moved
  std::string reason;                  ///< for an invalid start / goal given as a ContinuousState: what is wrong
  /// Smallest clearance of the plan, m (only when found): a lower bound on the distance from the rig's
  /// own rectangles (without ContextOptions::footprint.margin_m) at every path sample to the nearest
  /// occupied map cell or the map's edge; at most (1.5 sqrt 2 + 0.5) c ~ 2.6 c below the true figure on a
  /// map checked as it is, one c more on a derived checker grid (c: the checker resolution;
  /// runtime/README.md). 0 when the rig comes that close to an obstacle's cell or the map edge.
  double clearance_m = 0.0;
  double map_prepare_s = 0.0;          ///< time spent on a new map (checker grid, collision checker, field masks), s
  double heuristic_prepare_s = 0.0;    ///< time spent on the obstacle-distance field for a new (map, goal), s
  double suboptimality_bound = 1.0;    ///< cost <= this x the lattice optimum (PlannerOptions::suboptimality_bound)
};

/// The per-library, immutable part of planning. Construction validates the library and builds the motion
/// set, the heuristic's bounds and the swept-footprint table (see ContextOptions), or uses the library's
/// stored bound and footprint tables when they are the ones its options give (runtime/README.md).
class PlanningContext {
 public:
  /// `lib` must outlive the context. Throws std::invalid_argument naming the first inconsistency of the
  /// library or the bad option.
  explicit PlanningContext(const schema::Library& lib, const ContextOptions& options = {});
  /// Keeps `lib` alive itself. Same exceptions; std::invalid_argument for a null `lib`.
  explicit PlanningContext(std::shared_ptr<const schema::Library> lib, const ContextOptions& options = {});
  ~PlanningContext();
  PlanningContext(const PlanningContext&) = delete;
  PlanningContext& operator=(const PlanningContext&) = delete;

  const schema::Library& library() const { return *lib_; }
  const ContextOptions& options() const { return options_; }
  /// The checker resolution c, m (ContextOptions::checker_resolution_m resolved).
  double checkerResolution() const { return checker_resolution_m_; }
  /// Whether the swept-footprint table is the library's stored one (/footprints) rather than built at
  /// construction (a library without it, or one stored for other options).
  bool footprintsStored() const;
  /// Whether the heuristic's bound tables (heading rate, directional and lateral bounds) are the library's
  /// stored ones (/bounds) rather than computed at construction.
  bool boundsStored() const;
  /// Heap memory of the context's own tables (motion set, bounds, footprints), bytes; the Library not included.
  std::size_t memoryBytes() const;

 private:
  friend struct internal::Access;
  std::shared_ptr<const schema::Library> owned_;
  const schema::Library* lib_;
  ContextOptions options_;
  double checker_resolution_m_ = 0.0;
  std::unique_ptr<const PrimitiveSet> set_;
  std::unique_ptr<const Heuristic> base_heuristic_;
  std::unique_ptr<const InformedBounds> bounds_;
  std::unique_ptr<const SweptFootprints> footprints_;
};

class Planner {
 public:
  /// A planner reading `context` (which must outlive it). Throws std::invalid_argument for a bad option.
  explicit Planner(const PlanningContext& context, const SearchOptions& options = {});
  /// A planner with a context of its own (built from `options`' ContextOptions; same exceptions as
  /// PlanningContext's constructor). `lib` must outlive the planner.
  explicit Planner(const schema::Library& lib, const PlannerOptions& options = {});
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Snaps start and goal onto the lattice (snapToLattice) and plans between them; see the other overload.
  /// A steering alpha_e beyond the vehicle's alpha_max or without a circular equilibrium gives
  /// kInvalidStart / kInvalidGoal with the reason (never snapped to a lattice value silently).
  PlanResult plan(const OccupancyGrid& grid, const ContinuousState& start, const ContinuousState& goal);
  /// Plans between lattice states (no snapping; offsets reported as zero). Status: kFound (optimal on the
  /// lattice), kInvalidStart / kInvalidGoal (footprint in collision or off the map), kNoPath (the reachable
  /// lattice is exhausted), kLimitReached (max_expansions, max_states or max_time_s hit - max_time_s
  /// counts the per-map and per-goal preparation too; what preparation finished is kept for the next call
  /// on the same map). Throws std::invalid_argument for a heading or alpha index outside the library, or a
  /// map the checker grid cannot represent (more than 2^31 checker cells); with a Library whose samples
  /// are read on demand (LoadOptions::samples_on_demand), schema::FormatError when the samples of a
  /// primitive of the plan cannot be read or fail their check.
  /// Per-map work (checker grid, collision checker, obstacle-field masks) is cached for the last map
  /// (same object, cell buffer and contents) and per-goal work (obstacle field, goal arrival) for the last
  /// (map, goal), so repeated plans pay only for the search.
  PlanResult plan(const OccupancyGrid& grid, const LatticeState& start, const LatticeState& goal);

  /// Does the per-map work for `grid` now (checker grid, collision checker, obstacle-field masks), e.g. when
  /// a new map arrives, so that the next plan() on it pays only for its goal and the search. No time limit;
  /// throws as plan() does for a map the checker grid cannot represent.
  void prepareMap(const OccupancyGrid& grid);

  const PlanningContext& context() const { return *context_; }
  /// Heap memory of this planner's own state (search buffers, checker, fields), bytes.
  std::size_t memoryBytes() const;

 private:
  friend struct internal::Access;
  struct State;
  std::unique_ptr<PlanningContext> owned_context_;
  const PlanningContext* context_;
  SearchOptions options_;
  std::unique_ptr<State> state_;
};

}  // namespace g2t::runtime
