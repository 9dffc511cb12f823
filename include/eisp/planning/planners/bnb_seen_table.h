// The bnb planner's table of finished search states (cell, set of plan cells) with their energy.
// Keys are exact: each entry stores the set as a bitset and a hit compares it, so a
// hash collision can never prune a state that was not finished.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#include "eisp/planning/planners/huge_pages.h"

namespace eisp {

class BnbSeenTable {
 public:
  // A new search over `cells` cells: forgets every entry, keeps the memory. The table starts
  // small (it stays in cache for the many short searches) and doubles while it fills up.
  void reset(int cells) {
    words_ = (static_cast<std::size_t>(cells) + 63) / 64;
    stride_ = 2 + words_;
    max_slots_ = std::size_t{1} << 10;
    while (max_slots_ < (std::size_t{1} << 21) && 2 * max_slots_ * stride_ * 8 <= kMaxBytes) max_slots_ *= 2;
    resize(std::min<std::size_t>(std::size_t{1} << 10, max_slots_));
    generation_ = 1;
  }
  // Forgets every entry but keeps the size (no clearing: entries of older generations are empty).
  void next_generation() {
    if (++generation_ > 0xffff) {
      std::fill(data_.begin(), data_.end(), 0);
      generation_ = 1;
    }
    used_ = 0;
  }
  // Energies the packed slot can hold.
  static constexpr std::int32_t kMaxEnergy = 0xfffe;
  std::size_t words() const { return words_; }
  // Grids of more than 64 x 64 cells go without the table: a slot holds a bitset of the grid
  // (1.2 kB at 100 x 100), so that a look-up costs more than it saves and the table's pages,
  // faulted in as it grows, held searches past their time limit.
  bool enabled() const { return words_ <= kMaxWords; }

  void prefetch(std::uint64_t key) const { __builtin_prefetch(&data_[(key & mask_) * stride_]); }
  // True if the state (cell, set), `key` its hash, was finished with at least `energy`.
  bool finished(std::uint64_t key, std::int32_t cell, const std::uint64_t* set, std::int32_t energy) const {
    const std::uint64_t* slot = &data_[(key & mask_) * stride_];
    return slot[0] == key && live(slot[1]) && cell_of(slot[1]) == cell && energy_of(slot[1]) >= energy &&
           std::memcmp(slot + 2, set, words_ * 8) == 0;
  }
  void insert(std::uint64_t key, std::int32_t cell, const std::uint64_t* set, std::int32_t energy) {
    std::uint64_t* slot = &data_[(key & mask_) * stride_];
    if (!live(slot[1])) {
      if (++used_ * 2 > slots() && slots() < max_slots_) {
        grow();
        slot = &data_[(key & mask_) * stride_];
      }
    } else if (slot[0] == key && cell_of(slot[1]) == cell && energy_of(slot[1]) >= energy &&
               std::memcmp(slot + 2, set, words_ * 8) == 0) {
      return;
    }
    slot[0] = key;
    slot[1] = pack(cell, energy);
    std::memcpy(slot + 2, set, words_ * 8);
  }

 private:
  static constexpr std::size_t kMaxBytes = std::size_t{16} << 20;
  static constexpr std::size_t kMaxWords = 64;
  // A slot: key, (cell, generation, energy + 1), the set's words; a slot of another
  // generation is empty.
  std::uint64_t pack(std::int32_t cell, std::int32_t energy) const {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cell)) << 32) |
           (static_cast<std::uint64_t>(generation_) << 16) | static_cast<std::uint32_t>(energy + 1);
  }
  bool live(std::uint64_t w) const { return ((w >> 16) & 0xffffu) == generation_; }
  static std::int32_t cell_of(std::uint64_t w) { return static_cast<std::int32_t>(w >> 32); }
  static std::int32_t energy_of(std::uint64_t w) { return static_cast<std::int32_t>(w & 0xffffu) - 1; }
  std::size_t slots() const { return mask_ + 1; }
  void resize(std::size_t slots) {
    data_.assign(slots * stride_, 0);  // generation 0: empty
    mask_ = slots - 1;
    used_ = 0;
  }
  // The old table moves to spare_ and the new one takes spare_'s memory: both keep their memory
  // between searches, so that growing does not fault in fresh pages every step (on a large grid a
  // slot holds a bitset of the grid, and the table reaches megabytes within a few thousand nodes).
  void grow() {
    spare_.swap(data_);
    const std::size_t old_slots = slots();
    resize(2 * old_slots);
    for (std::size_t i = 0; i < old_slots; ++i) {
      const std::uint64_t* from = &spare_[i * stride_];
      if (!live(from[1])) continue;
      std::uint64_t* to = &data_[(from[0] & mask_) * stride_];
      if (!live(to[1])) ++used_;
      std::memcpy(to, from, stride_ * 8);
    }
  }

  std::size_t words_ = 1;
  std::size_t stride_ = 3;
  std::size_t max_slots_ = 1;
  std::size_t mask_ = 0;
  std::size_t used_ = 0;
  std::uint64_t generation_ = 1;
  // In huge pages: the look-ups jump across megabytes, and the table is faulted in as it grows.
  std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>> data_;
  std::vector<std::uint64_t, HugePageAllocator<std::uint64_t>> spare_;
};

}  // namespace eisp
