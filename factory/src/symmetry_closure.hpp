#pragma once
// The D4-closure check of a primitive set (internal to the factory; one place for the reduction and the
// heuristic table): every transition (start heading, start alpha, end heading, end alpha, dx, dy, direction)
// must have all 8 images under model::gridSymmetries() (alpha mirrored a -> A-1-a by reflections) among the
// transitions, each with the same cheapest cost (relative tolerance kSymmetryCostTol, floor 1 m); the
// planner's and the table's symmetric look-ups rely on it.

#include <cstdint>
#include <string>
#include <tuple>
#include <vector>

#include "g2t/schema/library.hpp"

namespace g2t::factory::detail {

/// start heading, start alpha, end heading, end alpha, dx, dy, direction (+1 / -1)
using TransitionKey = std::tuple<int, int, int, int, int, int, int>;

TransitionKey transitionKeyOf(const schema::Primitive& p);

/// Images of one transition under D4 must cost the same up to this (relative, with a floor of 1 m).
constexpr double kSymmetryCostTol = 1e-6;

/// keys: the distinct transitions, ascending; cost: the cheapest cost of each. Returns image[t * 8 + s], the
/// index of the image of transition t under symmetry s. Throws std::invalid_argument starting with `who`
/// (e.g. "reduction") naming the symmetry and the transition without an image or with an image of another
/// cost.
std::vector<int32_t> d4Images(const std::vector<TransitionKey>& keys, const std::vector<double>& cost,
                              const schema::LatticeInfo& lattice, const std::string& who);

/// The check for the primitives not reduced_away of `lib` (cheapest cost per transition); throws as d4Images.
void requireD4Closed(const schema::Library& lib, const std::string& who);

}  // namespace g2t::factory::detail
