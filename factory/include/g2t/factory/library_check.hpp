#pragma once
/// @file library_check.hpp
/// `lattice-factory verify`: an independent re-check of a primitive library someone received, sharing no
/// acceptance code with the factory (its own right-hand side of eq. (1), its own RK4, its own control
/// interpolation). Per primitive:
///   - re-simulation: RK4 of eq. (1) with the extended state (alpha' = omega, omega' = u), step at most
///     `step_m`, from the exact start lattice state (x3 = y3 = 0, heading angle, beta3e, beta2e, alpha_e,
///     omega = 0) with the stored steering acceleration u (quadratic through each knot-midpoint-knot triple
///     of the Hermite-Simpson samples). Backward primitives are first reversed in time by Theorem 1
///     (u(t) = u_b(T - t), v = +1, starting from their end lattice state), so the unstable backward motion is
///     never integrated. The end must reach the end lattice state (dx r, dy r, heading, equilibrium,
///     omega = 0) within the library's recorded verification tolerances, and every stored sample must lie
///     on the re-simulated trajectory (`sample_tol`);
///   - the bounds of eq. (4) (|beta3|, |beta2|, |alpha| <= alpha_margin alpha_max, |omega|, |u|) at every
///     RK4 step, with an absolute slack of `bound_slack`;
///   - the trailer path length (re-integrated |(x3', y3')|) against length_m, and cost = length_m
///     (x backward_factor when backward).
/// Library-wide: the kept set is closed under the 8 grid symmetries (D4); no heuristic
/// table entry exceeds the cost of a known path (every kept primitive and every chain of two from each
/// slab's start, switch cost included); every reduction record chains from the reduced primitive's start to
/// its end at a cost of at most m times its cost (m from the recorded config); a stored swept-footprint
/// table (/footprints) equals, value for value, the runtime's rebuild from this library's primitives (the
/// same code the factory stored it with: a check of integrity and of the key, not an independent
/// geometry proof - that is tests/e2e/test_footprint_bound.cpp's).
/// Thread safety: pure functions of their arguments; checkLibrary runs the re-simulations on TBB threads.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "g2t/schema/library.hpp"

namespace g2t::factory {

struct LibraryCheckOptions {
  double step_m = 1e-2;        ///< largest RK4 step, metres of truck travel (steps end on every sample)
  double sample_tol = 1e-2;    ///< stored samples vs the re-simulation: m for x3, y3; rad for the angles
  double bound_slack = 1e-6;   ///< absolute slack on the bounds of eq. (4)
  double length_rel_tol = 1e-3;
  /// End-state tolerances when the library records none (provenance solver_options): 1 mm, 1 mrad.
  double position_tol_m = 1e-3, angle_tol_rad = 1e-3;
  double tol_factor = 1.5;     ///< recorded tolerances are widened by this (a different, finer integrator)
  std::size_t max_listed = 20; ///< failures listed in full; all are counted
};

struct LibraryCheckReport {
  std::string file;
  std::size_t primitives = 0, kept = 0, resimulated = 0, reduced_checked = 0, heuristic_entries_checked = 0;
  std::size_t footprints_checked = 0;  ///< stored swept footprints equal to the runtime's rebuild (0: none stored)
  std::size_t bound_values_checked = 0;  ///< stored bound-table values equal to the runtime's recomputation (0: none stored)
  double worst_end_position_m = 0.0, worst_end_angle_rad = 0.0, worst_sample_dev = 0.0, worst_bound_excess = -1e300;
  std::string worst_bound;
  double worst_length_rel = 0.0, worst_reduction_ratio = 0.0, reduction_m = 0.0;
  double position_tol_m = 0.0, angle_tol_rad = 0.0;
  double seconds = 0.0;
  std::map<std::string, std::size_t> failure_counts;  ///< by check name
  std::vector<std::string> failures;                   ///< the first max_listed, in full

  bool ok() const { return failure_counts.empty(); }
};

/// Checks a loaded library (see the file comment).
LibraryCheckReport checkLibrary(const schema::Library& lib, const LibraryCheckOptions& options = {});

/// Reads `path` in full (schema::readLibrary: every dataset, trajectories included) and checks it. A file
/// that cannot be read or fails the schema's validation is a failure ("read"), not an exception. When
/// `out` is given and the file was read, the library is moved there.
LibraryCheckReport checkLibraryFile(const std::string& path, const LibraryCheckOptions& options = {},
                                    schema::Library* out = nullptr);

/// The human-readable report `lattice-factory verify` prints.
std::string toText(const LibraryCheckReport& report);

}  // namespace g2t::factory
