#pragma once
/// @file state_map.hpp
/// Open-addressing hash map from a packed 64-bit search-state key to a 32-bit node index: one flat array
/// of (key, value) slots, linear probing, capacity a power of two, grown at load factor 1/2. No per-entry
/// allocation (unlike std::unordered_map's node per element), which keeps A*'s hot lookup in one cache
/// line most of the time. Key ~0 is reserved as the empty marker.

#include <cstdint>
#include <vector>

namespace g2t::runtime {

class StateMap {
 public:
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  static constexpr uint32_t kNone = ~uint32_t{0};

  explicit StateMap(std::size_t expected = 1024) { reset(expected); }

  /// Removes all entries and sizes the table for `expected` entries without regrowing.
  void reset(std::size_t expected) {
    std::size_t cap = 16;
    while (cap < 2 * expected) cap <<= 1;
    slots_.assign(cap, Slot{kEmpty, kNone});
    mask_ = cap - 1;
    size_ = 0;
  }

  /// Value for key, or kNone.
  uint32_t find(uint64_t key) const {
    for (std::size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (s.key == key) return s.value;
      if (s.key == kEmpty) return kNone;
    }
  }

  /// Inserts key -> value (key must not be present).
  void insert(uint64_t key, uint32_t value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    place(key, value);
    ++size_;
  }

  std::size_t size() const { return size_; }
  std::size_t capacity() const { return slots_.size(); }

 private:
  struct Slot {
    uint64_t key;
    uint32_t value;
  };
  static std::size_t hash(uint64_t k) {  // splitmix64 finaliser: good spread for structured keys
    k ^= k >> 30;
    k *= 0xbf58476d1ce4e5b9ULL;
    k ^= k >> 27;
    k *= 0x94d049bb133111ebULL;
    k ^= k >> 31;
    return static_cast<std::size_t>(k);
  }
  void place(uint64_t key, uint32_t value) {
    std::size_t i = hash(key) & mask_;
    while (slots_[i].key != kEmpty) i = (i + 1) & mask_;
    slots_[i] = {key, value};
  }
  void grow() {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(old.size() * 2, Slot{kEmpty, kNone});
    mask_ = slots_.size() - 1;
    for (const Slot& s : old) {
      if (s.key != kEmpty) place(s.key, s.value);
    }
  }

  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace g2t::runtime
