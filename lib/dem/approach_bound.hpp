// The kinematic time-step bound of contact, taken over the pairs that can meet (docs/dem.md,
// "Time step"). No pair may close by more than half the smallest radius in one step, so a
// hypervelocity contact is never stepped over; what matters is how fast neighbours approach
// each other, not how fast any particle flies. A debris cloud flies apart at kilometres per
// second while neighbouring pieces drift slowly against each other, and one particle thrown
// clear at the impact need not hold every other particle to its step.
//
// Particles are binned into cubic cells of edge h = 4 R_max on a grid fixed in space (cell
// (0,0,0) starts at the origin). With w the fastest approach -(v_j - v_i).(x_j - x_i)/|x_j - x_i|
// of two particles in the same or adjacent cells (of the 27 around each other), the most their
// distance shrinks per unit time of straight flight,
//   dt <= 0.5 R_min / w           (a pair that can meet closes by at most R_min / 2)
//   dt <= (h - 2 R_max) / (2 v_max)  (particles of cells that are not adjacent, at least h
//                                     apart, cannot reach contact within the step).
// Only the step that the other bounds do not already set is looked for: w matters only where
// it exceeds w* = 0.5 R_min / dt_others, and a pair approaching that fast holds a particle
// faster than w* / 2 (|v_i - v_j| >= the approach), so only the pairs of those are visited,
// and only of those that have another particle in the cells around them. Every quantity is a
// maximum over particles and pairs, independent of their order; a rank that holds every
// particle of the 27 cells around each particle it owns (engine/decomposition.hpp holds 2 h
// around them) finds the serial value from the pairs of its own particles.
#pragma once

#include <cstdint>
#include <vector>

#include "core/model.hpp"

namespace shard::dem {

class ApproachBound {
 public:
  // Cell edge in units of the largest radius.
  static constexpr double cell_in_radii = 4.0;

  // The bound from the pairs of the particles `own` flags (all when null) with every particle
  // of the model; +inf when nothing moves. A bound at or above `needed` (the caller's step
  // from its other bounds) may come back as any value at or above it.
  double stable_dt(const Particles& p, const std::vector<std::uint8_t>* own, double radius_min, double radius_max,
                   double needed);

  [[nodiscard]] std::size_t bytes() const {
    return slot_.capacity() * sizeof(Slot) + (key_.capacity() + filter_.word.capacity()) * sizeof(std::uint64_t) +
           is_fast_.capacity() +
           (fast_.capacity() + busy_.capacity() + member_cell_.capacity() + start_.capacity() + member_.capacity()) *
               sizeof(std::int32_t);
  }

 private:
  // Cells are numbered by three indices of index_bits bits, offset to be non-negative.
  static constexpr int index_bits = 21;
  static constexpr std::uint64_t index_mask = (std::uint64_t{1} << index_bits) - 1;
  static constexpr std::uint64_t empty = ~std::uint64_t{0};
  [[nodiscard]] std::uint64_t key_of(const Vec3& x) const;
  // Calls f(key) for the 27 cells around the cell with `key` (itself included).
  template <class F>
  static void for_each_around(std::uint64_t key, F&& f);

  // A hash table from cell keys to a value (open addressing, linear probing): first the count
  // of fast particles per cell, then the cells around the busy ones numbered 0, 1, ...
  struct Slot {
    std::uint64_t key;   // or `empty`
    std::int32_t value;  // -1: none yet
  };
  void reset_table(std::size_t keys);
  Slot& slot_for(std::uint64_t key);  // added if absent
  void count(std::uint64_t key);
  void number(std::uint64_t key);
  [[nodiscard]] std::int32_t find(std::uint64_t key) const;  // the value, -1 if absent

  double inverse_edge_ = 0;
  std::vector<Slot> slot_;
  std::size_t keys_ = 0;
  std::int32_t cells_ = 0;             // numbered
  std::vector<std::uint64_t> key_;     // per particle, its cell
  std::vector<std::uint8_t> is_fast_;  // per particle
  std::vector<std::int32_t> fast_;     // own particles faster than w* / 2
  std::vector<std::int32_t> busy_;     // those with another particle in the cells around
  // A Bloom filter of cell keys (two bits per key from its hash): "absent" is certain,
  // "present" wrong for about 0.1 % of keys at 16 bits per key.
  struct Filter {
    std::vector<std::uint64_t> word;
    std::size_t mask = 0;
    void reset(std::size_t bits) {
      std::size_t size = 1 << 12;
      while (size < bits) size *= 2;
      word.assign(size / 64, 0);
      mask = size - 1;
    }
    void add(std::uint64_t hash) {
      for (std::uint64_t b : {hash & mask, (hash >> 32) & mask}) word[b / 64] |= std::uint64_t{1} << (b % 64);
    }
    [[nodiscard]] bool may_hold(std::uint64_t hash) const {
      std::uint64_t a = hash & mask, b = (hash >> 32) & mask;
      return (word[a / 64] >> (a % 64) & 1) && (word[b / 64] >> (b % 64) & 1);
    }
  } filter_;                               // the cells of the particles not in fast_, then the numbered ones
  std::vector<std::int32_t> member_cell_;  // per particle, its numbered cell or -1
  std::vector<std::int32_t> start_;        // [cells + 1]: members of cell c at start_[c]..
  std::vector<std::int32_t> member_;       // particles grouped by numbered cell
};

template <class F>
void ApproachBound::for_each_around(std::uint64_t key, F&& f) {
  const std::uint64_t at[3] = {key >> (2 * index_bits), (key >> index_bits) & index_mask, key & index_mask};
  // Unsigned: one below cell 0 wraps to beyond the grid and is skipped.
  for (std::uint64_t x = at[0] - 1; x != at[0] + 2; ++x)
    for (std::uint64_t y = at[1] - 1; y != at[1] + 2; ++y)
      for (std::uint64_t z = at[2] - 1; z != at[2] + 2; ++z)
        if (x <= index_mask && y <= index_mask && z <= index_mask) f((x << (2 * index_bits)) | (y << index_bits) | z);
}

}  // namespace shard::dem
