#pragma once
/// @file stored_tables.hpp
/// What the factory precomputes for the runtime and stores in the library (schema/README.md,
/// /footprints and /bounds), so that a PlanningContext need not build it at start-up. The factory
/// writes both with these functions; `lattice-factory verify` rebuilds them and requires equality.

#include <cstdint>

#include "g2t/runtime/planner_options.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

/// The swept-footprint table a PlanningContext with `options` uses for `lib` (its checker resolution, a
/// lattice point on a cell corner), always built here (never `lib.footprints`), with its key
/// (footprintTableKey). Throws what PlanningContext's constructor throws for a bad library or option.
schema::FootprintTable storedFootprintTable(const schema::Library& lib, const ContextOptions& options = {});

/// Layout version of /bounds (schema::BoundTable); a table of another version is rebuilt.
constexpr int32_t kBoundTableVersion = 1;

/// Hash of every input of the bound tables: the version, options.directions and lateral_offset_cells, the
/// lattice (resolution, heading vectors and angles, alpha values), the cost parameters and every motion's
/// record (primitive row, start, end state, displacement, direction, cost, length_m and T). Not the
/// trajectory samples, which the heading rate is computed from: a file whose samples were changed without
/// changing any record keeps its key (the checksum still catches damage; `lattice-factory verify`
/// recomputes the tables from the samples).
uint64_t boundTableKey(const PrimitiveSet& set, const InformedHeuristicOptions& options);

/// The heading rate and the directional and lateral tables InformedBounds computes for `set` and
/// `options` (construction_threads workers), always computed here (never `lib.bounds`), with their key.
schema::BoundTable computeBoundTable(const PrimitiveSet& set, const InformedHeuristicOptions& options);
/// computeBoundTable for the motion set of `lib` with a PlanningContext's `options`.
schema::BoundTable storedBoundTable(const schema::Library& lib, const ContextOptions& options = {});

/// The library's /bounds when it is the one `set` and `options` give (version and key), else null.
const schema::BoundTable* storedBoundsFor(const PrimitiveSet& set, const InformedHeuristicOptions& options);

}  // namespace g2t::runtime
