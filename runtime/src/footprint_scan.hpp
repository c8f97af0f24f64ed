#pragma once
// Whether a contiguous range of occupancy cells (one byte each, non-zero = occupied) holds an occupied
// one, 8 bytes at a time (internal; the collision checker's inner loop).

#include <cstdint>
#include <cstring>

namespace g2t::runtime::detail {

template <typename T>
inline T loadBytes(const uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return v;
}

/// Some cell of p[0..n) is non-zero; n >= 1. Reads only p[0..n): the tail word overlaps the previous
/// one instead of running past the range.
inline bool anyOccupied(const uint8_t* p, int n) {
  if (n >= 8) {
    uint64_t acc = 0;
    const uint8_t* last = p + (n - 8);
    for (; p < last; p += 8) acc |= loadBytes<uint64_t>(p);
    return (acc | loadBytes<uint64_t>(last)) != 0;
  }
  if (n >= 4) return (loadBytes<uint32_t>(p) | loadBytes<uint32_t>(p + (n - 4))) != 0;
  if (n >= 2) return (loadBytes<uint16_t>(p) | loadBytes<uint16_t>(p + (n - 2))) != 0;
  return *p != 0;
}

}  // namespace g2t::runtime::detail
