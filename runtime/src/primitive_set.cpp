#include "g2t/runtime/primitive_set.hpp"

#include <algorithm>

namespace g2t::runtime {

PrimitiveSet::PrimitiveSet(const schema::Library& lib, const ValidationTolerances& tol) : lib_(&lib) {
  validateLibrary(lib, tol);
  headings_ = lib.lattice.headingCount();
  alphas_ = lib.lattice.alphaCount();
  const int starts = headings_ * alphas_;
  std::vector<std::vector<Motion>> by_start(static_cast<std::size_t>(starts));
  for (std::size_t i = 0; i < lib.primitives.size(); ++i) {
    const schema::Primitive& p = lib.primitives[i];
    if (p.reduced_away) continue;
    Motion m;
    m.primitive = static_cast<int32_t>(i);
    m.dx = static_cast<int16_t>(p.dx);
    m.dy = static_cast<int16_t>(p.dy);
    m.end_heading = static_cast<int16_t>(p.end_heading);
    m.end_alpha = static_cast<int16_t>(p.end_alpha);
    m.direction = static_cast<int8_t>(p.direction);
    m.cost = p.cost;
    by_start[startIndex(p.start_heading, p.start_alpha)].push_back(m);
  }
  offsets_.assign(static_cast<std::size_t>(starts) + 1, 0);
  for (int s = 0; s < starts; ++s) {
    offsets_[s + 1] = offsets_[s] + static_cast<uint32_t>(by_start[s].size());
    motions_.insert(motions_.end(), by_start[s].begin(), by_start[s].end());
    start_of_.insert(start_of_.end(), by_start[s].size(), s);
  }
  buildEndIndex();
}

void PrimitiveSet::buildEndIndex() {
  const int starts = headings_ * alphas_;
  into_offsets_.assign(static_cast<std::size_t>(starts) + 1, 0);
  for (const Motion& m : motions_) ++into_offsets_[endIndexOf(m) + 1];
  for (int s = 0; s < starts; ++s) into_offsets_[s + 1] += into_offsets_[s];
  into_.resize(motions_.size());
  std::vector<uint32_t> next(into_offsets_.begin(), into_offsets_.end() - 1);
  for (uint32_t m = 0; m < motions_.size(); ++m) into_[next[endIndexOf(motions_[m])]++] = m;
}

}  // namespace g2t::runtime
