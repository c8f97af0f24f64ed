#pragma once
// The key of a table the factory stores for the runtime (/footprints, /bounds): FNV-style 64-bit mixing of
// integers and the bit patterns of doubles, from a per-table seed. Changing it changes every stored key
// (old tables are then rebuilt at start-up), so it needs a table version bump.

#include <cstdint>
#include <cstring>

namespace g2t::runtime::detail {

struct KeyHash {
  explicit KeyHash(uint64_t seed) : h(seed) {}
  uint64_t h;
  void add(uint64_t v) {
    h ^= v;
    h *= 0x100000001b3ull;
    h ^= h >> 31;
  }
  void add(double d) {
    uint64_t v = 0;
    std::memcpy(&v, &d, sizeof v);
    add(v);
  }
  void addInt(int64_t v) { add(static_cast<uint64_t>(v)); }
};

}  // namespace g2t::runtime::detail
