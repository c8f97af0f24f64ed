#pragma once
/// @file planner_access.hpp
/// The internals of a PlanningContext and a Planner, for tests and benchmarks (not installed): the motion
/// set, footprint table and heuristic bounds a context shares, and a planner's heuristic and collision
/// checker. Same thread-safety rules as planner.hpp: the context's parts are immutable; a planner's are
/// its thread's.

#include "g2t/runtime/astar.hpp"
#include "g2t/runtime/collision_checker.hpp"
#include "g2t/runtime/heuristic.hpp"
#include "g2t/runtime/informed_heuristic.hpp"
#include "g2t/runtime/planner.hpp"
#include "g2t/runtime/primitive_set.hpp"
#include "g2t/runtime/swept_footprint.hpp"

namespace g2t::runtime::internal {

struct Access {
  static const PrimitiveSet& primitives(const PlanningContext& c) { return *c.set_; }
  static const SweptFootprints& footprints(const PlanningContext& c) { return *c.footprints_; }
  static const InformedBounds& bounds(const PlanningContext& c) { return *c.bounds_; }
  static const PrimitiveSet& primitives(const Planner& p) { return *p.context_->set_; }
  /// The planner's heuristic (valid for the last (map, goal) it prepared).
  static const Heuristic& heuristic(const Planner& p);
  /// Forgets the per-goal caches (obstacle field, goal-arrival check): the next plan pays for them again.
  static void forgetGoalCache(Planner& p);
  /// Forgets the per-map caches too: the next plan prepares its map again.
  static void forgetMapCache(Planner& p);
  /// The collision checker for `grid` (the planner's per-map work done now, without a deadline). Valid
  /// until the planner's next plan or checkerFor on another map.
  static const CollisionChecker& checkerFor(Planner& p, const OccupancyGrid& grid);
};

}  // namespace g2t::runtime::internal
