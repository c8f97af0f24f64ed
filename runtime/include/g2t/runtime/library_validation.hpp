#pragma once
/// @file library_validation.hpp
/// The runtime's consistency check of a primitive library, independent of how it was loaded: the one
/// rule set schema::validateForPlanning (schema/validate.hpp), also applied by `lattice-factory inspect`,
/// so the planner and inspect accept and refuse the same files. A planner that trusts a broken primitive
/// silently returns colliding or disconnected paths, so every library is checked once, up front, and the
/// first problem is reported with the primitive's index and the offending value.

#include "g2t/schema/library.hpp"

namespace g2t::runtime {

/// Tolerances of the end-state checks. The factory imposes the boundary states as equality constraints
/// (solver tolerance ~1e-8) and re-integrates to ~1e-3 m, so the stored samples should match the
/// lattice to far better than these; they are loose enough not to reject float round-off and tight
/// enough that a mismatch is far below the lattice resolution (0.5 m) and heading spacing (0.39 rad).
struct ValidationTolerances {
  double position_m = 1e-3;  ///< |stored (x3, y3) - lattice position|
  double angle_rad = 1e-3;   ///< theta3 (mod 2 pi), beta3, beta2, alpha against the lattice values
  double cost_rel = 1e-6;    ///< relative mismatch of cost against length_m x factor
};

/// Throws std::invalid_argument naming the first inconsistency.
void validateLibrary(const schema::Library& lib, const ValidationTolerances& tol = {});

}  // namespace g2t::runtime
