#pragma once
/// @file warm_start.hpp
/// The lattice plan as a time-parametrised trajectory per segment of constant driving direction (the
/// library's primitive trajectories placed at their lattice positions, theta3 unwrapped), and its
/// resampling on the collocation grid of the refinement.

#include <array>
#include <vector>

#include "g2t/runtime/path.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::refine::detail {

using StateArray = std::array<double, 7>;

/// One segment of the lattice plan: samples at truck-travel times t (from 0), states and controls.
struct LatticeSegment {
  int direction = 1;
  std::vector<double> t;
  std::vector<StateArray> x;
  std::vector<double> u;
  double duration() const { return t.empty() ? 0.0 : t.back(); }
  /// Linear interpolation at time tau in [0, duration()].
  StateArray stateAt(double tau) const;
  double controlAt(double tau) const;
};

/// Throws std::invalid_argument for an empty plan or a primitive index out of range.
std::vector<LatticeSegment> latticeSegments(const schema::Library& lib, const std::vector<runtime::PlannedMotion>& motions);

}  // namespace g2t::refine::detail
