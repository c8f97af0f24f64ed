#pragma once
/// @file stored_tables.hpp
/// What the factory precomputes for the runtime and stores in the library (schema/README.md,
/// /footprints), so that a PlanningContext need not build it at start-up.

#include "g2t/runtime/planner_options.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

/// The swept-footprint table a PlanningContext with `options` uses for `lib` (its checker resolution, a
/// lattice point on a cell corner), always built here (never `lib.footprints`), with its key
/// (footprintTableKey). Throws what PlanningContext's constructor throws for a bad library or option.
schema::FootprintTable storedFootprintTable(const schema::Library& lib, const ContextOptions& options = {});

}  // namespace g2t::runtime
