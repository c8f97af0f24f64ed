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

/// A steering chain alpha' = omega, omega' = u with u constant per interval, integrated exactly:
/// omega_{k+1} = omega_k + h_k u_k, alpha_{k+1} = alpha_k + h_k omega_k + h_k^2 / 2 u_k.
struct SteeringChain {
  std::vector<double> alpha, omega;  ///< at the nodes 0..N
  std::vector<double> u;             ///< per interval 0..N-1
};

/// The chain closest (least squares: (alpha - alpha_ref)^2 + (omega - omega_ref)^2 at the nodes,
/// w_u (u - u_ref)^2 per interval) to a reference that need not be consistent - the lattice steering
/// resampled on the collocation grid, with start and goal offsets blended in - subject to the exact start
/// (alpha0, omega0), alpha_N = alpha_goal, omega_N = 0 and omega = 0 at the nodes `zero_omega`. A warm start
/// whose steering chain satisfies its collocation defects exactly (Hermite-Simpson integrates this chain
/// without error). One sparse quasi-definite KKT solve (Eigen SimplicialLDLT), O(N).
SteeringChain fitSteeringChain(const std::vector<double>& h, const std::vector<double>& alpha_ref,
                               const std::vector<double>& omega_ref, const std::vector<double>& u_ref, double alpha0,
                               double omega0, double alpha_goal, const std::vector<int>& zero_omega, double w_u);

/// Throws std::invalid_argument for an empty plan or a primitive index out of range.
std::vector<LatticeSegment> latticeSegments(const schema::Library& lib, const std::vector<runtime::PlannedMotion>& motions);

}  // namespace g2t::refine::detail
