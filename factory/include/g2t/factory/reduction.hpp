#pragma once
/// @file reduction.hpp
/// Motion-primitive reduction of the paper's Section IV-B (after Pivtoraiko & Kelly, ref. [16]): a
/// primitive p is redundant if the other primitives still in the set make its state transition
/// (origin, start heading, start alpha) -> (dx, dy, end heading, end alpha) at a combined cost
/// c_comb <= m * c(p). Redundant primitives are marked schema::Primitive::reduced_away and keep, in
/// Primitive::replaced_by, the primitive indices of the replacement sequence that justifies it.
///
/// Cost model (the planner's, schema::CostParams): the sum of the primitive costs plus
/// direction_switch_cost between consecutive primitives of opposite direction. A replacement must
/// START and END with p's direction, so the switch costs a planner adds around p (before and after it)
/// are the same for the replacement in every context; c_comb then includes only its internal switches.
///
/// Order and guarantee (independent of thread count and of the input primitive order):
///  1. Transitions. Primitives with the same (start heading, start alpha, end heading, end alpha, dx, dy,
///     direction) are duplicates; the cheapest (ties: level, T, length, then index) represents the
///     transition, the others are removed with replaced_by = {representative} (or, if the representative
///     is removed later, its replacement) - valid for every m >= 1.
///  2. Orbits. The transitions must be closed under the grid symmetry group D4 (model::gridSymmetries(); a
///     reflection mirrors alpha indices a -> A-1-a) with equal costs; otherwise std::invalid_argument.
///     Each D4 orbit of transitions is decided as one unit, so the set stays symmetric. Its representative
///     starts at the canonical start of its start orbit (the lowest heading * A + alpha) and has the
///     smallest (end heading, end alpha, dx, dy, direction) among those.
///  3. Greedy pass over the orbits in ascending (representative cost, start heading, start alpha, end
///     heading, end alpha, dx, dy, direction). For orbit O with representative p: an A* search over the
///     free-space lattice states (x, y, heading, alpha, last direction) with every member of O and every
///     removed primitive left out, pruned at m * c(p) (relative slack 1e-9 so that equal-cost
///     combinations count at m = 1). If it reaches p's end with p's direction, every already-removed
///     orbit whose recorded replacement uses a member of O is searched again without O; if any of them
///     fails O is kept, else O is removed and the re-checked orbits take their new replacements. Every
///     orbit is decided once. Replacements of the other members of an orbit are the representative's
///     mapped through the symmetry.
///  Implementation (does not change any result, see reduction.cpp): the A* is ordered by the straight-line
///  heuristic as written above, but drops states that a second admissible bound (displacement and heading
///  change against the cheapest primitives, plus forced direction switches) proves useless, which cannot
///  alter the returned sequence; and the searches of batches of consecutive orbits run speculatively in
///  parallel, each result used only when provably equal to the sequential one (else searched again).
///  Invariant, hence the guarantee: every removed primitive's replaced_by consists of primitives of the
///  FINAL set and costs <= m times its cost (searches are exact lattice optima of the set at the time).
///
/// Units: costs in metres of weighted trailer path (schema::Primitive::cost); displacements in cells.

#include <cstddef>
#include <string>

#include "g2t/schema/library.hpp"

namespace g2t::factory {

/// What reducePrimitives() did. Counts per start are over the 16 x 3 (heading, alpha) starts.
struct ReductionReport {
  double m = 1.0;
  std::size_t primitives_before = 0;  ///< |P|
  std::size_t primitives_after = 0;   ///< |P'| (not reduced_away)
  double reduction_percent = 0.0;     ///< 100 (|P| - |P'|) / |P|
  int min_per_start_before = 0, max_per_start_before = 0;
  int min_per_start_after = 0, max_per_start_after = 0;
  std::size_t duplicates = 0;         ///< removed as exact duplicates of a transition (step 1)
  std::size_t orbits = 0;             ///< D4 orbits of transitions decided
  std::size_t orbits_removed = 0;
  std::size_t kept_by_recheck = 0;    ///< orbits replaceable themselves but kept to protect a removed one
  std::size_t searches = 0;           ///< A* searches run (orbits + re-checks + speculation re-runs)
  std::size_t speculation_reruns = 0; ///< searches repeated because an earlier orbit of the batch went
  std::size_t expanded = 0;           ///< lattice states expanded by all searches (the work)
  double seconds = 0.0;               ///< wall time
};

/// One line per figure, for logs.
std::string toString(const ReductionReport& r);

/// Reduces `lib` in place: clears every reduced_away / replaced_by, then applies the procedure above.
/// m >= 1 (the paper uses 1.2). Throws std::invalid_argument for m < 1 or non-finite, threads < 0, a library whose
/// transitions are not D4-closed with equal costs, or an alpha set that is not symmetric about zero.
/// `threads` >= 1 workers for the speculative batches of searches (0 = all cores, model::resolveThreadCount); the result, and
/// every figure of the report but `seconds`, is the same for every thread count.
ReductionReport reducePrimitives(schema::Library& lib, double m, int threads = 0);

}  // namespace g2t::factory
