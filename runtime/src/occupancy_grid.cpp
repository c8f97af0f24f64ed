#include "g2t/runtime/occupancy_grid.hpp"

#include <cstring>

namespace g2t::runtime {

uint64_t gridHash(const OccupancyGrid& grid) {
  uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](uint64_t v) {
    h ^= v;
    h *= 0x100000001b3ULL;
    h ^= h >> 29;
  };
  mix(static_cast<uint64_t>(grid.width()));
  mix(static_cast<uint64_t>(grid.height()));
  for (double d : {grid.resolution(), grid.originX(), grid.originY()}) {
    uint64_t b;
    std::memcpy(&b, &d, 8);
    mix(b);
  }
  const std::vector<uint8_t>& c = grid.cells();
  std::size_t i = 0;
  for (; i + 8 <= c.size(); i += 8) {
    uint64_t w;
    std::memcpy(&w, c.data() + i, 8);
    mix(w);
  }
  for (; i < c.size(); ++i) mix(c[i]);
  return h;
}

}  // namespace g2t::runtime
