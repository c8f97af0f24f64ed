#pragma once
/// @file primitive_set.hpp
/// The search's view of a library: for every start (heading, alpha) the applicable motions as compact
/// records (displacement in lattice cells, end heading/alpha, direction, cost), in one flat array so that
/// an expansion walks contiguous memory. Primitives marked reduced_away are left out. The library is
/// validated (validateLibrary) on construction; the PrimitiveSet keeps a reference to it, so the
/// Library must outlive the set.

#include <cstdint>
#include <vector>

#include "g2t/runtime/library_validation.hpp"
#include "g2t/schema/library.hpp"

namespace g2t::runtime {

/// One applicable motion. dx, dy in lattice cells; cost in metres of (weighted) trailer path.
struct Motion {
  int32_t primitive = 0;   ///< index into Library::primitives
  int16_t dx = 0, dy = 0;
  int16_t end_heading = 0, end_alpha = 0;
  int8_t direction = 1;    ///< +1 forward, -1 backward
  double cost = 0.0;
};

class PrimitiveSet {
 public:
  /// Validates `lib` (throws std::invalid_argument naming the first inconsistency).
  explicit PrimitiveSet(const schema::Library& lib, const ValidationTolerances& tol = {});

  const schema::Library& library() const { return *lib_; }
  const schema::LatticeInfo& lattice() const { return lib_->lattice; }
  int headingCount() const { return headings_; }
  int alphaCount() const { return alphas_; }
  /// Index of a start (heading, alpha) pair: heading * alphaCount() + alpha.
  int startIndex(int heading, int alpha) const { return heading * alphas_ + alpha; }

  /// All motions, grouped by start; motionsBegin/End delimit one start's group.
  const std::vector<Motion>& motions() const { return motions_; }
  uint32_t motionsBegin(int heading, int alpha) const { return offsets_[startIndex(heading, alpha)]; }
  uint32_t motionsEnd(int heading, int alpha) const { return offsets_[startIndex(heading, alpha) + 1]; }
  std::size_t size() const { return motions_.size(); }

 private:
  const schema::Library* lib_;
  int headings_ = 0, alphas_ = 0;
  std::vector<Motion> motions_;
  std::vector<uint32_t> offsets_;  // size starts + 1
};

}  // namespace g2t::runtime
