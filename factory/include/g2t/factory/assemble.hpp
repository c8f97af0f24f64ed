#pragma once
/// @file assemble.hpp
/// From solved canonical OCPs to stored primitives: map a solution onto another start class by a grid
/// symmetry, and make the backward primitive of a forward one by Theorem 1 (time reversal:
/// p_bar(t) = p(T - t), alpha_bar(t) = alpha(T - t), omega_bar(t) = -omega(T - t), u_bar(t) = u(T - t),
/// v = -1). Both are exact transformations of the data; no solving.
///
/// Stored trajectories start at the origin (position invariance) with theta3(0) equal to the start
/// heading's angle (library.hpp).

#include "g2t/factory/ocp/ocp.hpp"
#include "g2t/factory/targets.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::factory {

/// The trailer rear-axle path length of a Hermite-Simpson trajectory (Simpson's rule on its samples), m.
double trailerPathLength(const model::Geometry& g, const std::vector<double>& t, const std::vector<double>& states);

/// The forward primitive `t` (any start class) from the solution of its canonical OCP mapped by `symmetry`
/// (index into model::gridSymmetries()). Cost = length (forward).
schema::Primitive forwardPrimitive(const Transition& t, const ocp::OcpResult& solution, int symmetry,
                                   const schema::LatticeInfo& lattice, const model::Geometry& geometry);

/// The backward primitive that retraces `forward` (Theorem 1). Cost = length * backward_factor.
schema::Primitive backwardPrimitive(const schema::Primitive& forward, const schema::LatticeInfo& lattice,
                                    double backward_factor);

}  // namespace g2t::factory
