#pragma once
/// @file library_loader.hpp
/// Reads a primitive library file (HDF5, via g2t::schema::readLibrary) and runs the runtime's own
/// consistency validation (validateLibrary) on it, so that a planner never sees an inconsistent
/// library. Only available when g2t_runtime was built with g2t_schema (G2T_RUNTIME_HAS_LOADER).

#include <string>

#include "g2t/runtime/library_validation.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

/// Throws what readLibrary throws for an unreadable file, std::invalid_argument for an inconsistent one.
schema::Library loadLibrary(const std::string& path, const ValidationTolerances& tol = {});

}  // namespace g2t::runtime
