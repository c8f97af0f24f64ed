#include "footprint_rows.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace g2t::runtime::detail {

void RowSpans::reset(int row_begin, int row_end) {
  if (row_end < row_begin) {
    throw std::invalid_argument("row spans: row range [" + std::to_string(row_begin) + ", " + std::to_string(row_end) +
                                ") is reversed");
  }
  const std::size_t n = static_cast<std::size_t>(row_end - row_begin);
  if (rows_.size() < n) rows_.resize(n);
  for (std::size_t i = 0; i < n; ++i) rows_[i].clear();
  row_begin_ = row_begin;
  row_end_ = row_end;
}

void RowSpans::insert(std::vector<Span>& v, int c0, int c1) {
  std::size_t i = 0;
  while (i < v.size() && v[i].hi + 1 < c0) ++i;  // first span that can touch [c0, c1]
  if (i == v.size() || v[i].lo > c1 + 1) {
    v.insert(v.begin() + static_cast<std::ptrdiff_t>(i), Span{c0, c1});
    return;
  }
  v[i].lo = std::min(v[i].lo, c0);
  v[i].hi = std::max(v[i].hi, c1);
  std::size_t j = i + 1;
  while (j < v.size() && v[j].lo <= v[i].hi + 1) v[i].hi = std::max(v[i].hi, v[j++].hi);
  v.erase(v.begin() + static_cast<std::ptrdiff_t>(i + 1), v.begin() + static_cast<std::ptrdiff_t>(j));
}

void RowSpans::emit(std::vector<FootprintRun>& out) const {
  constexpr int kLimit = 32000;
  for (int row = row_begin_; row < row_end_; ++row) {
    for (const Span& s : rows_[static_cast<std::size_t>(row - row_begin_)]) {
      if (row < -kLimit || row > kLimit || s.lo < -kLimit || s.hi >= kLimit) {
        throw std::invalid_argument("swept footprint: cell (" + std::to_string(s.lo) + ".." + std::to_string(s.hi) +
                                    ", " + std::to_string(row) +
                                    ") is more than 32000 map cells from the start; the map resolution is too fine");
      }
      out.push_back({static_cast<int16_t>(row), static_cast<int16_t>(s.lo), static_cast<int16_t>(s.hi + 1)});
    }
  }
}

}  // namespace g2t::runtime::detail
