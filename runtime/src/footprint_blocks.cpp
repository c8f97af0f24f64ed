#include "footprint_blocks.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace g2t::runtime::detail {

namespace {
int floorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }
}  // namespace

void buildBlocks(FootprintShape& shape, int B) {
  if (B < 1 || B > 64) {
    throw std::invalid_argument("footprint blocks: block side " + std::to_string(B) + " not in [1, 64]");
  }
  const std::vector<FootprintRun>& runs = shape.runs;
  if (runs.empty()) throw std::invalid_argument("footprint blocks: the footprint has no cells");
  shape.blocks.clear();
  shape.box = {32767, -32768, 32767, -32768};
  shape.cells = 0;
  for (const FootprintRun& r : runs) {
    shape.box.min_dx = std::min<int32_t>(shape.box.min_dx, r.dx_begin);
    shape.box.max_dx = std::max<int32_t>(shape.box.max_dx, r.dx_end - 1);
    shape.box.min_dy = std::min<int32_t>(shape.box.min_dy, r.dy);
    shape.box.max_dy = std::max<int32_t>(shape.box.max_dy, r.dy);
    shape.cells += static_cast<std::size_t>(r.dx_end - r.dx_begin);
  }
  for (std::size_t i = 0; i < runs.size();) {
    // One block row: the runs of rows [band * B, band * B + B), contiguous because runs are sorted.
    const int band = floorDiv(runs[i].dy, B);
    std::size_t j = i;
    int tx0 = 1 << 30, tx1 = -(1 << 30);
    for (; j < runs.size() && floorDiv(runs[j].dy, B) == band; ++j) {
      tx0 = std::min(tx0, floorDiv(runs[j].dx_begin, B));
      tx1 = std::max(tx1, floorDiv(runs[j].dx_end - 1, B));
    }
    for (int tx = tx0; tx <= tx1; ++tx) {
      const int lo = tx * B, hi = lo + B;
      std::size_t first = j, last = j;
      int cmin_x = 1 << 30, cmax_x = -(1 << 30), cmin_y = 1 << 30, cmax_y = -(1 << 30);
      for (std::size_t k = i; k < j; ++k) {
        const int a = std::max<int>(runs[k].dx_begin, lo), e = std::min<int>(runs[k].dx_end, hi);
        if (a >= e) continue;
        if (first == j) first = k;
        last = k;
        cmin_x = std::min(cmin_x, a);
        cmax_x = std::max(cmax_x, e - 1);
        cmin_y = std::min<int>(cmin_y, runs[k].dy);
        cmax_y = std::max<int>(cmax_y, runs[k].dy);
      }
      if (first == j) continue;  // a gap in the footprint
      if (last - first + 1 > 65535) {
        throw std::invalid_argument("footprint blocks: " + std::to_string(last - first + 1) +
                                    " runs in one block; at most 65535");
      }
      FootprintBlock b;
      b.cx = static_cast<int16_t>((cmin_x + cmax_x) >> 1);
      b.cy = static_cast<int16_t>((cmin_y + cmax_y) >> 1);
      b.run_begin = static_cast<uint32_t>(first);
      b.run_count = static_cast<uint16_t>(last - first + 1);
      b.dx_begin = static_cast<int16_t>(lo);
      for (std::size_t k = first; k <= last; ++k) {
        const int a = std::max<int>(runs[k].dx_begin, lo), e = std::min<int>(runs[k].dx_end, hi);
        if (a >= e) continue;
        const int32_t ey = runs[k].dy - b.cy, ea = a - b.cx, ee = e - 1 - b.cx;  // farthest cell: an end
        b.r2 = std::max(b.r2, ey * ey + std::max(ea * ea, ee * ee));
      }
      shape.blocks.push_back(b);
    }
    i = j;
  }
}

}  // namespace g2t::runtime::detail
