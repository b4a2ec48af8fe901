#pragma once
// A reusable open-addressing hash set of 64-bit keys (voxel keys packed into one word). Clearing
// touches only the slots used since the last clear, so one set serves every frame without
// allocating: the per-ray std::unordered_set inserts were the largest allocation cost of the
// ray casting (bench_mapping). Iteration order is insertion order, so results are deterministic.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tunnelfly::mapping {

class FlatKeySet {
 public:
  // Keys must differ from kEmpty (all bits set); packed voxel keys use at most 48 bits.
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

  explicit FlatKeySet(std::size_t expected = 1024) { rehash(capacity_for(expected)); }

  // Returns true if the key was not in the set.
  bool insert(std::uint64_t key) {
    if ((keys_.size() + 1) * 2 > slots_.size()) rehash(slots_.size() * 2);
    std::size_t i = slot_of(key);
    while (slots_[i] != kEmpty) {
      if (slots_[i] == key) return false;
      i = (i + 1) & mask_;
    }
    slots_[i] = key;
    keys_.push_back(key);
    return true;
  }

  bool contains(std::uint64_t key) const {
    std::size_t i = slot_of(key);
    while (slots_[i] != kEmpty) {
      if (slots_[i] == key) return true;
      i = (i + 1) & mask_;
    }
    return false;
  }

  // Empties the set, keeping its capacity.
  void clear() {
    if (keys_.size() * 8 < slots_.size()) {
      for (std::uint64_t key : keys_) erase_slot_of(key);
    } else {
      std::fill(slots_.begin(), slots_.end(), kEmpty);
    }
    keys_.clear();
  }

  std::size_t size() const { return keys_.size(); }
  bool empty() const { return keys_.empty(); }
  // The keys in insertion order.
  const std::vector<std::uint64_t>& keys() const { return keys_; }

 private:
  static std::size_t capacity_for(std::size_t expected) {
    std::size_t c = 64;
    while (c < expected * 2) c *= 2;
    return c;
  }
  std::size_t slot_of(std::uint64_t key) const {
    // Fibonacci hashing spreads neighbouring voxel keys over the table.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void erase_slot_of(std::uint64_t key) {
    std::size_t i = slot_of(key);
    while (slots_[i] != key) i = (i + 1) & mask_;
    slots_[i] = kEmpty;
  }
  void rehash(std::size_t capacity) {
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    for (std::uint64_t key : keys_) {
      std::size_t i = slot_of(key);
      while (slots_[i] != kEmpty) i = (i + 1) & mask_;
      slots_[i] = key;
    }
  }

  std::vector<std::uint64_t> slots_;
  std::vector<std::uint64_t> keys_;
  std::size_t mask_ = 0;
  int shift_ = 64;
};

}  // namespace tunnelfly::mapping
