#pragma once
/// @file validate.hpp
/// The consistency rules of a Library, shared by writeLibrary() (before anything is written) and
/// readLibrary() (after loading). Throws FormatError whose object path is the dataset or attribute the
/// offending value is stored in, e.g. "/primitives/end_alpha[12]"; the file name is `file` ("" if none).
///
/// Rules: schema_version is kSchemaVersion; the vehicle passes model::validate; resolution_m > 0; at least
/// one heading and one alpha; heading_angles = atan2(heading_vectors) (1e-9 rad); alpha_e strictly
/// ascending; all lattice numbers finite; cost parameters finite and >= 0 (backward_factor > 0); every
/// primitive's heading/alpha index in range, direction +-1, level >= 0, T, length_m, cost and verify
/// errors finite and >= 0, ocp in [-1, ocp count) (-1 = not made from a recorded OCP), symmetry in [0, 8);
/// trajectories: states = 7 x samples, u = samples, all finite, t non-decreasing, sample 0 at x3 = y3 = 0
/// and theta3 = the start heading's angle (1e-6); OCP indices in range, level >= 0, iterations >= 0,
/// objective finite when solved, solve_time_s >= 0 or NaN (unknown); provenance counts >= 0; heuristic
/// radius in [0, 4096], start indices in range, cost of size K*W*W*H*A, no NaN, no negative cost; footprint
/// table (optional): one footprint per kept primitive and (heading, alpha), offsets from 0 non-decreasing to
/// the array sizes, runs non-empty and inside their footprint's box, block runs inside their footprint's.

#include <cstddef>
#include <optional>
#include <string>

#include "g2t/schema/format_error.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::schema {

/// `ocp_count` overrides lib.ocps.size() for the range check of Primitive::ocp (used when the OCP
/// records were not loaded).
void validateLibrary(const Library& lib, const std::string& file = "",
                     std::optional<std::size_t> ocp_count = std::nullopt);

/// Tolerances of validateForPlanning's end-state and cost checks. The factory imposes the boundary states
/// as equality constraints (~1e-8) and re-integrates to ~1e-3 m: far tighter than the lattice (0.5 m,
/// 0.39 rad), loose enough for float round-off.
struct PlanningTolerances {
  double position_m = 1e-3;  ///< stored (x3, y3) vs the lattice position
  double angle_rad = 1e-3;   ///< theta3 (mod 2 pi), beta3, beta2, alpha vs the lattice values
  double cost_rel = 1e-6;    ///< cost vs length_m x factor, relative
};

/// The one rule set a library must pass to be planned with: applied by the planner's loader
/// (runtime::validateLibrary) and by `lattice-factory inspect`, so both accept and refuse the same files.
/// On top of validateLibrary's lattice and vehicle rules: resolution_m <= 100 m, at most 32767 headings and
/// alpha values, alpha_e symmetric about 0 (1e-9 rad; the grid's reflections map alpha_e to -alpha_e), and
/// per primitive: indices in range, direction +-1, |dx|, |dy| <= 32767, trajectory as in validateLibrary
/// with at least 2 samples, sample 0 the start lattice state (beta3e, beta2e, alpha_e) and the last sample
/// the end lattice state (dx r, dy r, end heading, its equilibrium), start != end state, length_m >= the
/// straight displacement, cost > 0 and = length_m (x backward_factor when backward). Needs the trajectories.
/// With Library::samples_on_demand the trajectory rules are left to validatePrimitiveSamples, which the
/// source applies to each primitive when it reads it; the sample counts are checked here.
void validateForPlanning(const Library& lib, const std::string& file = "", const PlanningTolerances& tol = {});
/// validateForPlanning's trajectory rules for primitive `i` of `lib`, whose samples `p` holds (`base`: its
/// first row in /primitives/traj_*).
void validatePrimitiveSamples(const Library& lib, const Primitive& p, std::size_t i, std::size_t base,
                              const std::string& file, const PlanningTolerances& tol);

}  // namespace g2t::schema
