#pragma once
/// @file primitive_set.hpp
/// The search's view of a library: for every start (heading, alpha) the applicable motions as compact
/// records (displacement in lattice cells, end heading/alpha, direction, cost), in one flat array so that
/// an expansion walks contiguous memory. Primitives marked reduced_away are left out. The library is
/// validated (validateLibrary) on construction; the PrimitiveSet keeps a reference to it, so the
/// Library must outlive the set. A second index lists the motions by end (heading, alpha), for the
/// searches that run backwards from the goal. Immutable after construction: safe to share across threads.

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

  /// Start index (heading * alphaCount() + alpha) of motion m (an index into motions()).
  int startIndexOf(uint32_t m) const { return start_of_[m]; }
  /// Start index of the state a motion ends in.
  int endIndexOf(const Motion& m) const { return startIndex(m.end_heading, m.end_alpha); }
  /// The motions ending in (heading, alpha): indices into motions(), [intoBegin, intoEnd), ascending.
  const uint32_t* intoBegin(int heading, int alpha) const { return into_.data() + into_offsets_[startIndex(heading, alpha)]; }
  const uint32_t* intoEnd(int heading, int alpha) const { return into_.data() + into_offsets_[startIndex(heading, alpha) + 1]; }

 private:
  void buildEndIndex();
  const schema::Library* lib_;
  int headings_ = 0, alphas_ = 0;
  std::vector<Motion> motions_;
  std::vector<uint32_t> offsets_;  // size starts + 1
  std::vector<int32_t> start_of_;  // per motion: its start index
  std::vector<uint32_t> into_;     // motion indices grouped by end index
  std::vector<uint32_t> into_offsets_;  // size starts + 1
};

}  // namespace g2t::runtime
