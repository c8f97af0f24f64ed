#pragma once
/// @file lattice_state.hpp
/// A discrete state s = (x3^d, y3^d, theta3^d, alpha_e^d) of the paper's Section III lattice, and the
/// snapping of a continuous rig configuration onto it.
///
/// Frame and units: the lattice origin is the world origin; lattice position (x, y) is the world point
/// (x * resolution_m, y * resolution_m) of the trailer's rear axle. `heading` indexes
/// LatticeInfo::heading_angles (theta3), `alpha` indexes LatticeInfo::alpha_e (equilibrium steering angle).

#include <cstdint>

#include "g2t/schema/library.hpp"

namespace g2t::runtime {

struct LatticeState {
  int32_t x = 0;        ///< grid index, position x3 = x * resolution_m
  int32_t y = 0;        ///< grid index, position y3 = y * resolution_m
  int16_t heading = 0;  ///< index into heading_angles
  int16_t alpha = 0;    ///< index into alpha_e
  bool operator==(const LatticeState& o) const {
    return x == o.x && y == o.y && heading == o.heading && alpha == o.alpha;
  }
  bool operator!=(const LatticeState& o) const { return !(*this == o); }
};

/// Grid indices must satisfy |x|, |y| < kMaxGridIndex so that a state packs into 64 bits.
constexpr int32_t kMaxGridIndex = (1 << 23) - 1;

/// A rig configuration in the world: trailer rear axle (m), trailer heading theta3 (rad) and the
/// equilibrium steering angle alpha_e (rad); beta3, beta2 are implied by alpha_e (eq. 3).
struct ContinuousState {
  double x3 = 0.0, y3 = 0.0, theta3 = 0.0, alpha_e = 0.0;
};

/// How far snapping moved a continuous state.
struct SnapOffsets {
  double position_m = 0.0;   ///< Euclidean distance from the given (x3, y3) to the lattice point
  double heading_rad = 0.0;  ///< lattice theta3 minus given theta3, wrapped to [-pi, pi]
  double alpha_rad = 0.0;    ///< lattice alpha_e minus given alpha_e
};

struct SnapResult {
  LatticeState state;
  SnapOffsets offsets;
};

/// Nearest lattice state: positions rounded to the grid, nearest heading (angular distance), nearest
/// alpha_e. Throws std::invalid_argument for a non-finite input, an empty lattice, or a position whose
/// grid index would exceed kMaxGridIndex.
SnapResult snapToLattice(const schema::LatticeInfo& lattice, const ContinuousState& s);

/// The world configuration of a lattice state (inverse of snapping for on-lattice inputs).
ContinuousState toContinuous(const schema::LatticeInfo& lattice, const LatticeState& s);

}  // namespace g2t::runtime
