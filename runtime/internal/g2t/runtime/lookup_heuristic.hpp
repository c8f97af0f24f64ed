#pragma once
/// @file lookup_heuristic.hpp
/// The free-space heuristic look-up table (HLUT, paper Section III / ref. [15]) of
/// schema::HeuristicTable: the exact obstacle-free cost-to-go from a canonical start (heading, alpha) at
/// the origin to every lattice state within |dx|, |dy| <= radius_cells.
///
/// Look-up of (from, goal): the grid symmetry S of D4 (model::gridSymmetries()) that maps from's
/// (heading, alpha) onto a stored canonical start is found once per start on construction; the query is
/// then mapped through S - displacement S (goal - from), goal heading mapHeading(S, .), and each alpha
/// index mirrored (i -> A - 1 - i, i.e. alpha_e -> -alpha_e) when S is a reflection. Free-space costs
/// are invariant under S because the primitive set is. The estimate returned is
/// max(table value, Euclidean estimate); outside the radius, or where the table holds infinity
/// (unreachable within its window), it is the Euclidean estimate alone. Both are lower bounds, so the
/// max is admissible - provided the table holds true free-space optima (the factory's job). It is not
/// necessarily consistent (the table ignores the direction of the last primitive), which is why the A*
/// search re-opens states whose cost improves. Keeps a pointer to the table: it must outlive this object.

#include <cstdint>
#include <vector>

#include "g2t/runtime/heuristic.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

class LookupTableHeuristic final : public Heuristic {
 public:
  /// Throws std::invalid_argument if the table's sizes do not match the lattice, alpha_e is not
  /// symmetric about zero (needed to mirror alpha), or some (heading, alpha) maps to no stored start.
  LookupTableHeuristic(const schema::LatticeInfo& lattice, const schema::HeuristicTable& table,
                       const EuclideanHeuristic& fallback);
  /// For lib.heuristic (throws if the library has none).
  explicit LookupTableHeuristic(const schema::Library& lib);

  double estimate(const LatticeState& from, const LatticeState& goal) const override;
  /// The table value alone (infinity outside the radius or where the table has none).
  double tableValue(const LatticeState& from, const LatticeState& goal) const;

  /// The table's cost cut-off C, m (0 = unknown): a value below C is the exact free-space optimum.
  double costCap() const { return table_->cost_cap_m; }

 private:
  struct StartMap {
    int32_t slab = 0;
    int8_t symmetry = 0;
  };
  const schema::HeuristicTable* table_;
  const unsigned char* values_;  ///< table_->valueBytes(): held or mapped from the file (read by memcpy)
  EuclideanHeuristic fallback_;
  int32_t radius_ = 0, width_ = 0, headings_ = 0, alphas_ = 0;
  std::vector<StartMap> start_map_;              // per heading * A + alpha
  std::vector<int16_t> heading_map_;             // [symmetry * H + heading]
  int16_t m_[8][4] = {};                         // symmetry matrices m00, m01, m10, m11
  bool reflects_[8] = {};
};

}  // namespace g2t::runtime
