#pragma once
// Union of cell intervals per grid row, emitted as sorted, merged FootprintRuns (internal; used by
// the swept-footprint build to rasterise and to map footprints).

#include <algorithm>
#include <cstdint>
#include <vector>

#include "g2t/runtime/swept_footprint.hpp"

namespace g2t::runtime::detail {

class RowSpans {
 public:
  /// Forgets all spans and accepts rows row_begin <= row < row_end (keeps allocated memory).
  void reset(int row_begin, int row_end);
  /// Adds cells c0..c1 (inclusive, c0 <= c1) of `row`; row must be in the range given to reset().
  void add(int row, int c0, int c1) {
    std::vector<Span>& v = rows_[static_cast<std::size_t>(row - row_begin_)];
    // Fast path: the row's only span already overlaps or touches the new one (consecutive steps of a
    // motion mostly land on the same cells).
    if (v.size() == 1 && c0 <= v[0].hi + 1 && c1 + 1 >= v[0].lo) {
      v[0].lo = std::min(v[0].lo, c0);
      v[0].hi = std::max(v[0].hi, c1);
      return;
    }
    insert(v, c0, c1);
  }
  /// Appends the union as runs in (dy, dx_begin) order; adjacent or overlapping spans are merged.
  /// Throws std::invalid_argument if a cell index does not fit FootprintRun (|index| > 32000).
  void emit(std::vector<FootprintRun>& out) const;

 private:
  struct Span {
    int lo, hi;  // inclusive
  };
  static void insert(std::vector<Span>& v, int c0, int c1);
  int row_begin_ = 0, row_end_ = 0;
  std::vector<std::vector<Span>> rows_;  // per row: disjoint, non-adjacent, ascending
};

}  // namespace g2t::runtime::detail
