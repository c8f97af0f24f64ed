#pragma once
/// @file inspect.hpp
/// Human-readable views of a library: the `inspect` summary and the `plot` picture of the primitives
/// from one start state (like the paper's Fig. 4).

#include <string>

#include "g2t/schema/library.hpp"

namespace g2t::factory {

/// The summary printed by `lattice-factory inspect`: opens with the lines `primitives: N` and
/// `failed: N` (OCPs without an accepted solution), then counts per start state and the provenance.
std::string inspectText(const schema::Library& lib);

/// SVG of the trailer-axle paths of every primitive from start (heading index, alpha index), forward and
/// backward in two colours, on a metre grid. Written to a temporary name and renamed. Throws
/// std::invalid_argument for indices out of range and std::runtime_error if the file cannot be written.
void writePrimitivesSvg(const schema::Library& lib, int heading, int alpha, const std::string& path);

}  // namespace g2t::factory
