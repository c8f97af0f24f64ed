#pragma once
// The checksum of a stored runtime table (/footprints@checksum, /bounds@checksum): FNV-style 64-bit mixing.
// Changing it makes every stored table fail its checksum, so it needs a table version bump.

#include <cstdint>
#include <cstring>
#include <vector>

namespace g2t::schema::detail {

struct TableHash {
  uint64_t h = 0xcbf29ce484222325ull;
  void add(uint64_t v) {
    h ^= v;
    h *= 0x100000001b3ull;
    h ^= h >> 29;
  }
  void add(double x) {
    uint64_t b = 0;
    std::memcpy(&b, &x, sizeof b);
    add(b);
  }
  void add(const std::vector<float>& v) {  ///< the size, then each value's bits
    add(static_cast<uint64_t>(v.size()));
    for (float x : v) {
      uint32_t b = 0;
      std::memcpy(&b, &x, sizeof b);
      add(static_cast<uint64_t>(b));
    }
  }
};

}  // namespace g2t::schema::detail
