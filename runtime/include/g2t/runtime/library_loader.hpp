#pragma once
/// @file library_loader.hpp
/// Reads a primitive library file (HDF5, via g2t::schema::readLibrary) and runs the runtime's own
/// consistency validation (validateLibrary) on it, so that a planner never sees an inconsistent
/// library. Only available when g2t_runtime was built with g2t_schema (G2T_RUNTIME_HAS_LOADER).

#include <string>

#include "g2t/runtime/library_validation.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

struct LoadOptions {
  /// Read each primitive's trajectory samples from the file when first needed (the plan's path, the
  /// clearance, refinement's warm start; schema::withSamples) instead of all of them now: the paper
  /// library's samples are 32.7 MB of the process's memory and most of its load time. The file is kept
  /// open (read-only) for the Library's lifetime; a sample read that fails later (damaged rows, a sample
  /// check of validateLibrary) throws schema::FormatError from the call that needed it. Without the stored
  /// tables (/footprints, /bounds) or with other options, a PlanningContext reads every primitive's
  /// samples at construction (and keeps them).
  bool samples_on_demand = false;
  /// Map the heuristic table read-only from the file instead of copying it (schema::ReadOptions::
  /// heuristic_in_place): only the pages a search reads become resident (the paper library's table is
  /// 19.7 MB). The file must not be truncated or rewritten in place while the Library lives (a later
  /// look-up would fault); replacing it by rename, as lattice-factory writes, is safe.
  bool heuristic_in_place = false;
};

/// Throws what readLibrary throws for an unreadable file, std::invalid_argument for an inconsistent one.
schema::Library loadLibrary(const std::string& path, const ValidationTolerances& tol = {}, const LoadOptions& options = {});

}  // namespace g2t::runtime
