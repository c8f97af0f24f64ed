#pragma once
/// @file heuristic.hpp
/// Cost-to-go estimates for A*, behind one small interface so that searches and tests can swap them.
/// Units: metres of weighted trailer path, the unit of primitive costs (schema::CostParams).
///
/// Admissibility is what makes A* return the lattice optimum: an estimate must never exceed the true
/// cost from `from` to `goal`.

#include "g2t/runtime/lattice_state.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

class Heuristic {
 public:
  virtual ~Heuristic() = default;
  /// Lower bound on the cost of any lattice path from `from` to `goal` (>= 0).
  virtual double estimate(const LatticeState& from, const LatticeState& goal) const = 0;
  /// Lower bound on the cost from `from`, reached by a motion of direction `last` (0: none, the start;
  /// 1: forward; 2: backward), to `goal`: a path whose first motion goes the other way pays the direction
  /// switch, which a bound may charge. The default ignores `last` (estimate(from, goal) is lower still).
  virtual double estimateAfter(const LatticeState& from, int last, const LatticeState& goal) const {
    (void)last;
    return estimate(from, goal);
  }
};

/// Straight-line distance of the trailer axle, times min(1, backward_factor). A primitive's cost is its
/// trailer path length (>= the straight-line displacement, checked by validateLibrary) times 1 forward
/// or backward_factor backward, plus non-negative switch costs, so this never over-estimates; it is also
/// consistent (triangle inequality). Cheap but blind to headings and obstacles.
class EuclideanHeuristic final : public Heuristic {
 public:
  /// Throws std::invalid_argument for a non-positive resolution or factor.
  EuclideanHeuristic(double resolution_m, double backward_factor);
  explicit EuclideanHeuristic(const schema::Library& lib);
  double estimate(const LatticeState& from, const LatticeState& goal) const override;

 private:
  double scale_;  // resolution_m * min(1, backward_factor)
};

/// Always zero: turns A* into Dijkstra (reference searches, tests).
class ZeroHeuristic final : public Heuristic {
 public:
  double estimate(const LatticeState&, const LatticeState&) const override { return 0.0; }
};

}  // namespace g2t::runtime
