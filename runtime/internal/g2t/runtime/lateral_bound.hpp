#pragma once
/// @file lateral_bound.hpp
/// LateralBound: the directional potential bound for the four axis directions u, exact in the lattice
/// displacement across u as well (cross offsets clamped to [-P, P], which keeps it a lower bound), so
/// that an aligned trailer beside its goal pays for the lane change. Units: m of weighted trailer path;
/// displacements in lattice cells. Argument: runtime/README.md ("Why the heuristic is admissible",
/// item 5). Immutable after construction; const queries are thread-safe.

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
  /// identical for any count. `stored`: the tables as tables() concatenates them for this set and P (the
  /// library's /bounds), read in place instead of searched (it must outlive the bound;
  /// std::invalid_argument if the size does not fit).
  LateralBound(const PrimitiveSet& set, int max_offset_cells, int threads = 0, const std::vector<float>* stored = nullptr);

  /// Lower bound on the cost from `from` (reached by a motion of direction `last`: 0 none, 1 forward,
  /// 2 backward) to `goal`, m; +infinity if the goal's class cannot be reached at all.
  double estimate(const LatticeState& from, int last, const LatticeState& goal) const;

  int maxOffset() const { return p_; }
  /// True when one table serves all four directions (rotation-symmetric primitive set).
  bool symmetric() const { return table_.size() == 1; }
  /// The tables one after the other ([table][start][last][goal][offset + P]).
  std::vector<float> tables() const;
  int tableCount() const { return static_cast<int>(table_.size()); }
  /// Heap memory of the bound's own tables (0 when it reads stored ones), bytes.
  std::size_t bytes() const;

 private:
  int p_ = 0, threads_ = 1, classes_ = 0, alphas_ = 0, headings_ = 0;
  double scale_res_ = 0.0;
  // Per direction k (u = rotation by k * 90 degrees of +x): heading index after rotating the query by
  // -k * 90 degrees, [k][heading].
  std::array<std::vector<int>, 4> unrotate_;
  std::array<model::GridSymmetry, 4> unrotation_;  // [k]: rotation by -k * 90 degrees
  std::vector<int> hflip_;  // heading under the reflection y -> -y; empty if the set is not closed
  std::vector<std::vector<float>> tables_;  // [table][start][last][goal][p + P]; empty when stored
  std::vector<const float*> table_;         // per table: tables_[k] or the stored table's part
  std::vector<float> build(const PrimitiveSet& set, int k) const;
};

}  // namespace g2t::runtime
