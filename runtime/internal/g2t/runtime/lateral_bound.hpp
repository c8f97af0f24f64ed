#pragma once
/// @file lateral_bound.hpp
/// LateralBound: the directional potential bound (informed_heuristic.hpp, item 3) for the four axis
/// directions u, made exact in the displacement *across* u as well. Units: metres of weighted trailer
/// path (the unit of primitive costs); displacements in lattice cells.
///
/// For u = +x, v = +y and scale = min(1, backward_factor), give every motion the reduced weight
/// w = cost - scale r dx >= 0 (r the lattice resolution). Along any lattice path from s to g the costs
/// add up to  sum cost = scale r (g - s).u + sum w (+ switch costs), and the path's cross displacements
/// dy add up to (g - s).v. So the path is also a path in the graph of nodes (heading-alpha class, last
/// direction, cross offset p), from (class(s), last(s), 0) to (class(g), *, (g - s).v), and
///   cost >= scale r (g - s).u + D[class(s)][last(s)][class(g)][(g - s).v],
/// D the cheapest w-path in that graph. This is what the plain directional bound lacks: a trailer that
/// is aligned with u but sits beside its goal must turn away and back (a lane change), and the bound
/// charges the cheapest such manoeuvre for exactly that offset - the cost plateaus of long aisles.
///
/// The cross offset is kept in [-P, P]; the node P stands for every offset >= P (and -P for <= -P): a
/// motion into offsets beyond P lands on P, and a motion out of P may land anywhere from P + dy to P
/// (where a path beyond P could come back to). Every lattice path still maps onto a graph path of no
/// more cost, so D stays a lower bound; offsets beyond P are looked up at P.
///
/// The four directions are one table when the primitive set is closed under rotations by 90 degrees
/// with equal costs (every library with a look-up table is; then a query is rotated onto u = +x),
/// otherwise one table per direction. Construction: 2 x classes Dijkstras per table over
/// classes x 2 x (2P + 1) nodes, half of them when the set is also closed under the reflection y -> -y
/// (the other half are mirror images).

#include <array>
#include <cstdint>
#include <vector>

#include "g2t/model/lattice.hpp"
#include "g2t/runtime/lattice_state.hpp"
#include "g2t/runtime/primitive_set.hpp"

namespace g2t::runtime {

class LateralBound {
 public:
  /// `max_offset_cells` = P >= 1 (std::invalid_argument otherwise). Trade-off: memory and construction
  /// time grow linearly with P (classes^2 x 3 x (2P + 1) floats per table); offsets beyond P get the
  /// bound of offset P, which is weaker but still valid.
  /// `threads`: workers for the construction's searches (0: one per hardware thread); the table is
  /// identical for any count.
  LateralBound(const PrimitiveSet& set, int max_offset_cells, int threads = 0);

  /// Lower bound on the cost from `from` (reached by a motion of direction `last`: 0 none, 1 forward,
  /// 2 backward) to `goal`, m; +infinity if the goal's class cannot be reached at all.
  double estimate(const LatticeState& from, int last, const LatticeState& goal) const;

  int maxOffset() const { return p_; }
  /// True when one table serves all four directions (rotation-symmetric primitive set).
  bool symmetric() const { return tables_.size() == 1; }
  std::size_t bytes() const;

 private:
  int p_ = 0, threads_ = 1, classes_ = 0, alphas_ = 0, headings_ = 0;
  double scale_res_ = 0.0;
  // Per direction k (u = rotation by k * 90 degrees of +x): heading index after rotating the query by
  // -k * 90 degrees, [k][heading].
  std::array<std::vector<int>, 4> unrotate_;
  std::array<model::GridSymmetry, 4> unrotation_;  // [k]: rotation by -k * 90 degrees
  std::vector<int> hflip_;  // heading under the reflection y -> -y; empty if the set is not closed
  std::vector<std::vector<float>> tables_;  // [table][start][last][goal][p + P]
  std::vector<float> build(const PrimitiveSet& set, int k) const;
};

}  // namespace g2t::runtime
