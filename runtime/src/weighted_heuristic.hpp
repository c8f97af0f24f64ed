#pragma once
/// @file weighted_heuristic.hpp
/// (internal) WeightedHeuristic: w x an admissible heuristic, w >= 1 - the bounded-suboptimal mode of the
/// planner (PlannerOptions::suboptimality_bound, issue 15). Weighted A* with re-opening (AStarSearch
/// re-opens improved states) returns a cost <= w x the lattice optimum: when the goal is popped, the
/// first state of an optimal path still open has g = g* and f = g* + w h <= w (g* + h) <= w C*. (Lazy
/// candidates and partial-expansion tokens keep that argument: each entry's key is g + w h of the edge
/// or a lower bound on it.) +infinity stays +infinity, so proofs of unreachability are kept. State: the
/// weight only (immutable); thread-safety is that of the wrapped heuristic.

#include "g2t/runtime/heuristic.hpp"

namespace g2t::runtime::detail {

class WeightedHeuristic final : public Heuristic {
 public:
  /// `inner` must outlive this object; w >= 1 (checked by the planner).
  WeightedHeuristic(const Heuristic& inner, double w) : inner_(&inner), w_(w) {}
  double estimate(const LatticeState& from, const LatticeState& goal) const override {
    return w_ * inner_->estimate(from, goal);
  }
  double estimateAfter(const LatticeState& from, int last, const LatticeState& goal) const override {
    return w_ * inner_->estimateAfter(from, last, goal);
  }
  double weight() const { return w_; }

 private:
  const Heuristic* inner_;
  double w_;
};

}  // namespace g2t::runtime::detail
