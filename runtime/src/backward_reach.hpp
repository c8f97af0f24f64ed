#pragma once
/// @file backward_reach.hpp
/// (internal) Backward reachability from the goal over the real lattice (issue 15): the states from which
/// the goal can be reached, found by following every motion into a found state backwards and keeping its
/// start when CollisionChecker::motionFree accepts it - the same edge test the A* search applies. If that
/// set is exhausted without containing the start, no plan exists (every plan's states are in it). Cost: per
/// found state one collision check per motion into its (heading, alpha) (~115 for the paper library).
/// Reads `set` and `checker` only: calls may run concurrently while neither changes.

#include <chrono>
#include <cstddef>

#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/primitive_set.hpp"

namespace g2t::runtime::detail {

enum class BackwardReach {
  kSealed,   ///< the set was exhausted without the start: a no_path proof
  kReached,  ///< the start can reach the goal
  kBudget,   ///< stopped after max_states found states or at the deadline: undecided
};

/// The goal's backward-reachable set on `checker`'s map, at most `max_states` states (>= 1). Start and goal
/// must be free (CollisionChecker::stateFree): a goal in collision is reported kSealed, not invalid.
/// start == goal is kReached.
BackwardReach backwardReach(const PrimitiveSet& set, const CollisionChecker& checker, const LatticeState& start,
                            const LatticeState& goal, std::size_t max_states,
                            std::chrono::steady_clock::time_point deadline, std::size_t* found = nullptr);

}  // namespace g2t::runtime::detail
