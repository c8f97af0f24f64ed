#pragma once
/// @file planner_options.hpp
/// The options of a PlanningContext (per library: footprints, heuristic bounds, collision-check cells,
/// safety margin) and of a Planner (per planner: search limits, path spacing); planner.hpp. Every option
/// is checked where it is used: std::invalid_argument naming it.

#include <cstddef>

#include "g2t/runtime/library_validation.hpp"

namespace g2t::runtime {

/// Search budgets. Defaults are generous against the paper's scenarios (a few hundred expansions with
/// a heuristic table) so that they only stop runaway searches: a real-time caller should set
/// max_time_s to its cycle budget.
struct SearchLimits {
  /// Expanded states. 2e6 is ~100x a hard Euclidean-heuristic search on a 100 m map; more rarely pays.
  std::size_t max_expansions = 2'000'000;
  /// Wall time, s (checked every 64 expansions). 5 s: far above any plan the caller can still use.
  /// +inf (or anything >= 1e6 s) = no time limit: results then depend only on the inputs, not on load.
  double max_time_s = 5.0;
  /// Stored search states, the memory bound: ~48 B per node + ~32 B of hash slots + heap entries (lazy
  /// mode: one entry (32 B) per pushed candidate - with partial expansion a few per expansion, at worst
  /// the node's motions), so 8e6 states is ~0.7 GB plus the heap at worst; max_expansions bounds the
  /// lazy heap (~motions x 32 B each). Lower it on small machines.
  std::size_t max_states = 8'000'000;
  /// Memory for the children's f values that partial expansion keeps per partly expanded node, MiB
  /// (4 B per motion of the node). When full, later nodes recompute their children's heuristic at every
  /// rescan instead (same result, slower). 64 MiB holds ~140 k nodes of a 120-motion library - twenty
  /// times the hardest paper scenario.
  double expansion_cache_mb = 64.0;
};

/// How the swept-footprint table is built (runtime/README.md, "Collision check").
struct SweptFootprintOptions {
  /// delta above, as a fraction of the map cell size. Smaller: less over-approximation (delta / 2 per
  /// side) but more steps, i.e. slower precomputation (the table itself barely grows, cells are
  /// merged into runs). 0.25 grows the rectangles by 1/8 cell - small against the up-to-one-cell
  /// quantisation of conservative rasterisation. Cost grows with swept area / delta.
  /// Measured (bench_runtime BM_PaperFootprintBuild; the paper library: 5160 motions, full-size rig,
  /// 0.25 m map at origin phase 0; 2-core shared machine): 19.6 M cells in 0.75 M runs and 0.17 M
  /// blocks, 7.3 MB; 0.7-1.0 s on one thread with symmetric reuse, 6.4-7.3 s on one thread when every
  /// motion is rasterised (reuse off, or a map origin off the cell corners); spread over the worker
  /// threads. Once per map resolution / origin phase, not per plan.
  double max_point_step_cells = 0.25;
  /// Side of the blocks, cells (1..64). A block costs one clearance look-up when the map is clear
  /// within its radius (~0.7 B cells) and a scan of its clipped runs otherwise: larger blocks need fewer
  /// look-ups in open space but fall back to scanning more often near obstacles, and a scan is cheap
  /// (8 cells per load). Does not change which cells are checked. 16 (4 m on a 0.25 m map): a
  /// full-size swept footprint (~3800 cells) is ~33 blocks. Measured mean motionFree over random free
  /// start states on the three paper maps (bench_runtime BM_PaperMotionFree's query mix; ranges over
  /// maps and runs): B = 4: 570-680 ns, 8: 205-320 ns, 12: 175-255 ns, 16: 105-175 ns, 24: 90-210 ns,
  /// 32: 95-230 ns; 16 is best on the cluttered parking lot. Memory: 8: 0.46 M blocks (12.0 MB table),
  /// 16: 0.17 M (7.3 MB).
  int block_cells = 16;
  /// Worker threads for the build (motions are independent; the table is identical for any count).
  /// 0: std::thread::hardware_concurrency(). Set 1 when the caller runs builds in parallel itself.
  int threads = 0;
  /// Map the cells of a motion that is the exact grid-symmetry image of another one instead of
  /// rasterising it (header, "Symmetric reuse"); only applies at origin phase 0. false: rasterise all
  /// (same cells for a factory library, ~8x the build time).
  bool reuse_symmetries = true;
  /// Safety margin, m in [0, 10]: every body rectangle (trailer, dolly, truck) is grown by it on every
  /// side in the collision check - standing and moving - so an accepted plan keeps at least this distance
  /// (up to the check's own conservative rounding, which only adds to it) from every occupied cell and the
  /// map's edge. 0: the rig's own rectangles.
  double margin_m = 0.0;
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
  /// Coarsening c of the obstacle field (obstacle_field.hpp): vertices every c-th lattice point. The
  /// per-goal cost falls by c^2, the bound loses at most c r sqrt 2 and walls thinner than c r no longer
  /// block it (nor seal a region off). Measured on the paper maps (r = 0.5 m), per-goal field time
  /// c = 1: 1.1-1.9 ms, 2: 0.24-0.39 ms, 4: 0.06-0.12 ms, with the same expansions (the lateral and
  /// directional bounds carry those scenarios). 2 (1 m cells): a quarter of the time, and walls of 1 m
  /// and more still block.
  int obstacle_coarsening = 2;
  /// Cross offsets P (cells) of the lateral bound (lateral_bound.hpp); 0 turns it off. Trade-off: memory
  /// (classes^2 x 3 x (2P + 1) floats) and construction time grow linearly with P; offsets beyond P get
  /// the bound of offset P. Measured on the paper library (r = 0.5 m; expansions open area / reverse
  /// parking / parking lot): P = 12: 143 / 235 / 5564, 32: 111 / 168 / 836, 48: 81 / 111 / 310,
  /// 64: 53 / 77 / 122, 96: 49 / 74 / 121. 64 cells (32 m) is where it levels off: 3.4 MB, ~0.2 s of
  /// Planner construction.
  int lateral_offset_cells = 64;
  /// Worker threads for constructing the directional and lateral bounds (0: one per hardware thread);
  /// the bounds are the same for any count. 1 keeps the constructor on the calling thread.
  int construction_threads = 0;
  /// Goal arrival restriction (item 4; needs the directional bound and a checker in prepare()): ~100
  /// collision checks per goal, worth it whenever obstacles decide how the goal must be entered.
  bool goal_arrival = true;
  /// Obstacle field and its components on the map eroded by the largest disk about the trailer axle
  /// inside the trailer (radius 1.3 m for the paper rig; runtime/src/axle_clearance.hpp): the axle cannot
  /// come nearer to an obstacle, so gaps narrower than the trailer block the bound and prove goals behind
  /// them unreachable. Applied when the map is checked as it is (checker-aligned); ~3 ms per 800 x 800-cell map.
  bool axle_clearance = true;
  /// Heading-aware obstacle bound (runtime/README.md, "Heading-aware obstacle bound"; needs axle_clearance):
  /// a backward search over (x, y, heading, alpha, last direction) with the library's motions; 0 turns it
  /// off. Built only on maps whose free x-y-heading nodes (lattice points in free eroded cells x headings)
  /// are at most heading_obstacle_nodes - so that it can search them whole: exact values or a no_path
  /// proof - and only once the search has expanded heading_obstacle_after states without finishing (it
  /// then restarts with the bound). Trade-off: a corridor's build costs ~0.1-0.4 s of CPU, 4 B per search
  /// node of the free cells' bounding box; 400 k take a 16-20 m x 200 m corridor, not an open 200 m yard
  /// (there it does not finish within seconds; bench/README.md).
  std::size_t heading_obstacle_nodes = 400'000;
  std::size_t heading_obstacle_after = 4'000;
  /// Where the heading-aware bound is built, before building it: the goal's backward-reachable set on the
  /// real lattice (runtime/src/backward_reach.hpp), at most this many states, one collision check per
  /// motion into each; if it runs out without the start, no_path. 0 turns it off. Trade-off: a goal in a
  /// pocket the rig cannot leave is decided at once (corridor_12174127269486172579: 6 states, where the
  /// forward search needed 64.6 k expansions), every other search past the trigger pays the budget (it
  /// counts states found; each costs ~115 collision checks when taken up, a few ms in all; runtime/README.md).
  std::size_t backward_reach_states = 1'000;
  /// The same check before any search, on every map, with this budget (0: off): a goal in a small pocket
  /// (rect20_4082648676019948853: 8 states, undecided by the search at 200 k expansions) is decided with
  /// no expansion. The budget counts states found (each costs ~115 collision checks when taken up, and in
  /// open space yields ~100 new ones): a few hundred checks per plan (bench/README.md, session 8).
  std::size_t backward_reach_first = 64;
};

/// What a PlanningContext is built with (all per library).
struct ContextOptions {
  ValidationTolerances validation;
  SweptFootprintOptions footprint;
  /// Use Library::heuristic when present. The table is far better informed (headings, non-holonomy)
  /// than the Euclidean bound, typically cutting expansions by one to two orders of magnitude; off
  /// only for comparisons.
  bool use_lookup_table = true;
  /// Extra admissible bounds on top of the table (runtime/README.md, "Heuristic"); on by default.
  InformedHeuristicOptions informed;
  /// Cell size c of the collision check, m; must divide the lattice resolution (r / c a positive integer,
  /// std::invalid_argument otherwise). 0: r / 2 (0.25 m for the paper's 0.5 m lattice). Trade-off: maps
  /// finer than c are checked up to one c more cautiously; halving c roughly doubles the footprint
  /// table's memory and construction time and the cost of a collision check.
  double checker_resolution_m = 0.0;
};

/// What a Planner searches with (per planner).
struct SearchOptions {
  /// max_time_s bounds the whole plan() call: per-map and per-goal preparation and the search.
  SearchLimits limits;
  /// Lazy edge evaluation in A*: collision-check an edge only when it is popped. Same optimal cost; with
  /// an informed heuristic it removes most collision checks. Off only for comparisons.
  bool lazy_edges = true;
  /// Densest spacing of the output path's samples, m of trailer travel. 0.1 m: finer than any
  /// controller's look-ahead needs, and a 100 m plan is still only ~1000 samples.
  double path_spacing_m = 0.1;
  /// w >= 1 (std::invalid_argument otherwise). 1 (default): A* returns the lattice optimum. Above 1:
  /// weighted A* (f = g + w h), which returns a plan costing at most w x the optimum -
  /// PlanResult::suboptimality_bound reports w - and usually expands far fewer states where obstacles force
  /// manoeuvres the bounds do not see (bench/README.md, cluttered yards). no_path answers stay exact.
  double suboptimality_bound = 1.0;
};

/// Both, for a Planner that builds its own context.
struct PlannerOptions : ContextOptions, SearchOptions {};

}  // namespace g2t::runtime
