#pragma once
// Keys of voxels whose occupancy sits at the lower clamping bound. A miss on such a voxel is a
// no-op in OctoMap, which still walks the tree to find that out; in open space (hover outside a
// tunnel) those walks for ~40k voxels a frame were most of the mapping cost. A hash probe is one
// memory access. Exactness: the map is only changed through OccupancyMap::insert_scan, which
// erases a key here before any hit raises its voxel. Bounded: past max_keys the cache forgets
// everything (it is only a shortcut; correctness never depends on its content).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace tunnelfly::mapping {

class ClampedKeyCache {
 public:
  explicit ClampedKeyCache(std::size_t max_keys = 1u << 21) : max_keys_(max_keys) { reset(1024); }

  bool contains(std::uint64_t key) const {
    for (std::size_t i = slot_of(key);; i = (i + 1) & mask_) {
      if (slots_[i] == key) return true;
      if (slots_[i] == kEmpty) return false;
    }
  }

  void insert(std::uint64_t key) {
    if ((used_ + 1) * 2 > slots_.size()) grow();
    std::size_t tomb = kNoSlot;
    std::size_t i = slot_of(key);
    for (;; i = (i + 1) & mask_) {
      if (slots_[i] == key) return;
      if (slots_[i] == kTomb && tomb == kNoSlot) tomb = i;
      if (slots_[i] == kEmpty) break;
    }
    if (tomb != kNoSlot) {
      slots_[tomb] = key;
    } else {
      slots_[i] = key;
      ++used_;
    }
    ++size_;
  }

  void erase(std::uint64_t key) {
    for (std::size_t i = slot_of(key);; i = (i + 1) & mask_) {
      if (slots_[i] == kEmpty) return;
      if (slots_[i] == key) {
        slots_[i] = kTomb;  // used_ keeps counting it until the next rebuild
        --size_;
        return;
      }
    }
  }

  std::size_t size() const { return size_; }

 private:
  static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};
  static constexpr std::uint64_t kTomb = ~std::uint64_t{0} - 1;
  static constexpr std::size_t kNoSlot = ~std::size_t{0};

  std::size_t slot_of(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void reset(std::size_t capacity) {
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    used_ = size_ = 0;
  }
  // Rebuild without tombstones, doubling when live keys fill a quarter; forget all past max_keys_.
  void grow() {
    if (size_ >= max_keys_) {
      reset(1024);
      return;
    }
    std::vector<std::uint64_t> old;
    old.swap(slots_);
    reset(size_ * 4 > old.size() ? old.size() * 2 : old.size());
    for (std::uint64_t k : old) {
      if (k != kEmpty && k != kTomb) insert(k);
    }
  }

  std::size_t max_keys_;
  std::vector<std::uint64_t> slots_;
  std::size_t mask_ = 0;
  int shift_ = 64;
  std::size_t used_ = 0;  // live keys plus tombstones
  std::size_t size_ = 0;  // live keys
};

}  // namespace tunnelfly::mapping
