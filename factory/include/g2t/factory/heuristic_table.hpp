#pragma once
/// @file heuristic_table.hpp
/// Builds the free-space heuristic look-up table (HLUT, the paper's ref. [15]) stored in
/// schema::Library::heuristic and read by g2t::runtime::LookupTableHeuristic.
///
/// For every canonical start class - the D4 orbit (model::gridSymmetries(), alpha mirrored a -> A-1-a by
/// reflections) of a start (heading, alpha), represented by its lowest heading * A + alpha, one slab in
/// that ascending order - the table holds the exact obstacle-free cost-to-go from (0, 0, heading, alpha)
/// to every lattice state (dx, dy, end heading, end alpha) with |dx|, |dy| <= R cells, over the
/// primitives not reduced_away, with the planner's costs (primitive costs + direction_switch_cost between
/// opposite directions; the start has no previous direction; minimum over the arriving direction).
///
/// The Dijkstra behind each slab is NOT confined to the window: an optimal path may leave it and come
/// back. It is cut off at cost C instead, and every entry is min(true cost, C) - still a lower bound, so
/// admissible. States are only pruned when a lower bound on the cost back into the window would exceed
/// C, which keeps entries exact: the straight line (cost >= min(1, backward_factor) * distance) and, per
/// side of the window, the exact cost of the 1-D relaxation that keeps only the displacement across that
/// side (it charges a state facing away for turning or switching direction).
///
/// Cost: most of the search lies beyond the costliest entry when C is generous (paper library: entries
/// < 144 m, C = 200 m). Each slab therefore first runs with a trial cap just above the costliest entry seen
/// in the slabs done so far and is rerun with a raised one only if some entry reaches the trial cap; an
/// entry found below the trial cap is exact, so the stored values are those of the full-C search. See
/// factory/README.md (Heuristic table) for the argument and the measured times.
///
/// Units: radius in metres (converted to floor(radius_m / resolution_m) cells), costs in metres of
/// weighted trailer path. Output is deterministic: identical for every thread count.

#include "g2t/schema/library.hpp"

namespace g2t::factory {

/// C = kHeuristicCapFactor * sqrt(2) * R * resolution_m, i.e. this many times the straight-line distance
/// to the window's corners. Trade-off: entries whose true cost exceeds C are clipped to C (less
/// informative, never wrong); the search area, hence the build time, grows with C^2. Measured: for the
/// small synthetic test rig (3 m turn radius) R = 10 m, C = 28 m clips 0.6 % of the entries; for the paper
/// rig (/tmp/paper3.h5, 5056 primitives, long primitives) the same C clips 99.99 % and C = 120 m is
/// needed to clip only 9 % (6 s on 2 loaded cores before the 1-D pruning, see bench_reduction for now).
/// Pass an explicit cap_m for such libraries.
constexpr double kHeuristicCapFactor = 2.0;

/// Builds the table with C = kHeuristicCapFactor * sqrt(2) * R * r. `threads` >= 1 workers over the start
/// classes (0 = all cores, model::resolveThreadCount). Throws std::invalid_argument for a negative or non-finite radius, an
/// alpha set not symmetric about zero, or a primitive set (not reduced_away) that is not D4-closed with
/// equal costs (the runtime's symmetric look-up would then be wrong).
schema::HeuristicTable buildHeuristicTable(const schema::Library& lib, double radius_m, int threads);

/// Same with an explicit cost cut-off `cap_m` (> 0, metres).
schema::HeuristicTable buildHeuristicTable(const schema::Library& lib, double radius_m, int threads, double cap_m);

/// Size of the table's cost array in bytes (what dominates the file and memory).
std::size_t heuristicTableBytes(const schema::HeuristicTable& t);

}  // namespace g2t::factory
