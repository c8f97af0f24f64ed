#include "g2t/runtime/lookup_heuristic.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include "g2t/model/lattice.hpp"

namespace g2t::runtime {

namespace {
[[noreturn]] void fail(const std::string& m) { throw std::invalid_argument("heuristic table: " + m); }
}  // namespace

LookupTableHeuristic::LookupTableHeuristic(const schema::LatticeInfo& lattice, const schema::HeuristicTable& table,
                                           const EuclideanHeuristic& fallback)
    : table_(&table), values_(table.valueBytes()), fallback_(fallback) {
  headings_ = lattice.headingCount();
  alphas_ = lattice.alphaCount();
  radius_ = table.radius_cells;
  if (headings_ == 0 || alphas_ == 0) fail("the lattice has no headings or no alpha_e");
  if (radius_ < 0 || radius_ > 4096) fail("radius_cells = " + std::to_string(radius_) + " must be in [0, 4096]");
  width_ = 2 * radius_ + 1;
  if (table.start_heading.size() != table.start_alpha.size()) {
    fail("start_heading has " + std::to_string(table.start_heading.size()) + " entries, start_alpha " +
         std::to_string(table.start_alpha.size()));
  }
  const std::size_t slabs = table.start_heading.size();
  const std::size_t slab_size = static_cast<std::size_t>(width_) * width_ * headings_ * alphas_;
  if (table.valueCount() != slabs * slab_size) {
    fail("cost has " + std::to_string(table.valueCount()) + " values, expected " + std::to_string(slabs) +
         " slabs x " + std::to_string(slab_size));
  }
  for (int a = 0; a < alphas_; ++a) {
    if (std::abs(lattice.alpha_e[a] + lattice.alpha_e[alphas_ - 1 - a]) > 1e-9) {
      fail("alpha_e[" + std::to_string(a) + "] = " + std::to_string(lattice.alpha_e[a]) +
           " rad has no mirror image -alpha_e in the set; reflections cannot be applied");
    }
  }
  for (std::size_t s = 0; s < slabs; ++s) {
    if (table.start_heading[s] < 0 || table.start_heading[s] >= headings_ || table.start_alpha[s] < 0 ||
        table.start_alpha[s] >= alphas_) {
      fail("slab " + std::to_string(s) + " start (" + std::to_string(table.start_heading[s]) + ", " +
           std::to_string(table.start_alpha[s]) + ") is out of range");
    }
  }
  const model::HeadingSet hs = lattice.headingSet();
  const auto syms = model::gridSymmetries();
  heading_map_.resize(8 * static_cast<std::size_t>(headings_));
  for (int k = 0; k < 8; ++k) {
    m_[k][0] = static_cast<int16_t>(syms[k].m00);
    m_[k][1] = static_cast<int16_t>(syms[k].m01);
    m_[k][2] = static_cast<int16_t>(syms[k].m10);
    m_[k][3] = static_cast<int16_t>(syms[k].m11);
    reflects_[k] = syms[k].reflects();
    for (int h = 0; h < headings_; ++h) {
      int mapped = -1;
      try {
        mapped = model::mapHeading(hs, syms[k], h);
      } catch (const std::logic_error&) {
        fail("the lattice's heading set is not closed under grid symmetry " + std::to_string(k));
      }
      heading_map_[static_cast<std::size_t>(k) * headings_ + h] = static_cast<int16_t>(mapped);
    }
  }
  start_map_.resize(static_cast<std::size_t>(headings_) * alphas_);
  for (int h = 0; h < headings_; ++h) {
    for (int a = 0; a < alphas_; ++a) {
      bool found = false;
      for (int k = 0; k < 8 && !found; ++k) {
        const int hc = heading_map_[static_cast<std::size_t>(k) * headings_ + h];
        const int ac = reflects_[k] ? alphas_ - 1 - a : a;
        for (std::size_t s = 0; s < slabs; ++s) {
          if (table.start_heading[s] == hc && table.start_alpha[s] == ac) {
            start_map_[static_cast<std::size_t>(h) * alphas_ + a] = {static_cast<int32_t>(s), static_cast<int8_t>(k)};
            found = true;
            break;
          }
        }
      }
      if (!found) {
        fail("start (heading " + std::to_string(h) + ", alpha " + std::to_string(a) +
             ") maps to no stored canonical start under any grid symmetry");
      }
    }
  }
}

LookupTableHeuristic::LookupTableHeuristic(const schema::Library& lib)
    : LookupTableHeuristic(lib.lattice,
                           lib.heuristic ? *lib.heuristic
                                         : throw std::invalid_argument("heuristic table: the library has none"),
                           EuclideanHeuristic(lib)) {}

double LookupTableHeuristic::tableValue(const LatticeState& from, const LatticeState& goal) const {
  const int64_t dx = static_cast<int64_t>(goal.x) - from.x, dy = static_cast<int64_t>(goal.y) - from.y;
  // The grid symmetries keep max(|dx|, |dy|): decide "outside the window" before mapping.
  if (dx < -radius_ || dx > radius_ || dy < -radius_ || dy > radius_) return std::numeric_limits<double>::infinity();
  const StartMap& sm = start_map_[static_cast<std::size_t>(from.heading) * alphas_ + from.alpha];
  const int16_t* m = m_[sm.symmetry];
  const int64_t mx = m[0] * dx + m[1] * dy, my = m[2] * dx + m[3] * dy;
  const int h = heading_map_[static_cast<std::size_t>(sm.symmetry) * headings_ + goal.heading];
  const int a = reflects_[sm.symmetry] ? alphas_ - 1 - goal.alpha : goal.alpha;
  const std::size_t idx = table_->index(static_cast<std::size_t>(sm.slab), static_cast<std::size_t>(h) * alphas_ + a,
                                        static_cast<std::size_t>(headings_) * alphas_, static_cast<int32_t>(mx),
                                        static_cast<int32_t>(my));
  // float storage rounds to 2^-24 relative; shrink so that rounding up never breaks admissibility.
  float v;
  std::memcpy(&v, values_ + idx * sizeof(float), sizeof v);  // a mapped table need not be aligned
  return static_cast<double>(v) * (1.0 - 1e-6);
}

double LookupTableHeuristic::estimate(const LatticeState& from, const LatticeState& goal) const {
  const double e = fallback_.estimate(from, goal);
  const double t = tableValue(from, goal);
  return std::isfinite(t) ? std::max(t, e) : e;
}

}  // namespace g2t::runtime
