#pragma once
// Builds a schema::HeuristicTable for a library by free-space Dijkstra (reference.hpp), storing only
// canonical starts (one per D4 orbit of (heading, alpha)) so that look-ups must go through symmetries.
#include "g2t/runtime/primitive_set.hpp"

namespace g2t::runtime::synth {

// radius: table half-width in lattice cells. The Dijkstra is cut off at cost `cap` (m) instead of at a
// window (a window would make entries too high where the optimum leaves it - inadmissible); entries
// dearer than `cap` hold `cap`, still a lower bound. Every entry is therefore min(true cost, cap).
schema::HeuristicTable buildHeuristicTable(const PrimitiveSet& set, int radius, double cap);

}  // namespace g2t::runtime::synth
