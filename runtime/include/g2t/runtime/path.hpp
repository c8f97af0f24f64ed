#pragma once
/// @file path.hpp
/// Turns a sequence of lattice primitives into a densely sampled path in the world frame: each stored
/// primitive trajectory is translated to its start lattice position (x * r, y * r) and appended;
/// samples farther apart than max_spacing_m (trailer axle) are filled in by linear interpolation of
/// (x3, y3, theta3, beta3, beta2) - the same interpolation the collision checker covers - and alpha from
/// the library's steering profile between samples (schema/README.md), so it can serve as feed-forward.
///
/// Units: m, rad. theta3 is kept continuous (unwrapped) along the path. s_m is the accumulated trailer
/// rear-axle arc length (sum of sample-to-sample distances), non-decreasing in both directions.

#include <cstdint>
#include <vector>

#include "g2t/runtime/lattice_state.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

/// One library primitive of a plan, placed at a lattice state.
struct PlannedMotion {
  int32_t primitive = 0;  ///< index into Library::primitives
  schema::Direction direction = schema::Direction::kForward;
  LatticeState from, to;
  double cost = 0.0;      ///< the primitive's cost, m (switch costs not included)
};

struct PathSample {
  double x3 = 0.0, y3 = 0.0;  ///< trailer rear axle, world frame, m
  double theta3 = 0.0;        ///< trailer heading, rad
  double beta3 = 0.0;         ///< trailer-dolly angle, rad
  double beta2 = 0.0;         ///< dolly-truck angle, rad
  double alpha = 0.0;         ///< steering angle, rad
  int8_t direction = 1;       ///< +1 forward, -1 backward (of the primitive the sample belongs to)
  double s_m = 0.0;           ///< accumulated trailer arc length, m
};

/// Throws std::invalid_argument for a non-positive spacing or a primitive index out of range.
std::vector<PathSample> samplePath(const schema::Library& lib, const std::vector<PlannedMotion>& motions,
                                   double max_spacing_m = 0.1);

}  // namespace g2t::runtime
