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
/// radius in [0, 4096], start indices in range, cost of size K*W*W*H*A, no NaN, no negative cost.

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

}  // namespace g2t::schema
