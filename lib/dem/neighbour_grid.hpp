// A cell list over contiguous arrays: particles are binned into cubic cells of a given edge
// and stored contiguously by cell (counting sort), with a copy of their positions in that
// order so that a neighbour search streams through memory. A compact cloud gets a dense
// grid (the three cells of a row are one contiguous run); when the bounding box would need
// more than 8 cells per particle (a debris cloud that has spread far) cells are hashed into
// a table of about twice the particle count instead, so memory stays O(N) either way. The
// hash scatters the rows (y, z) and keeps x: cell (x, y, z) goes to bucket hash(y, z) + x, so
// a row's three cells are again one run of consecutive buckets and a search reads nine runs,
// not 27 scattered buckets.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/model.hpp"

namespace shard::dem {

class NeighbourGrid {
 public:
  NeighbourGrid() { ++constructed_; }
  // How many grids this process has built (a scene without contact builds none).
  static std::int64_t constructed() { return constructed_.load(); }

  // Bins the positions into cells of edge `cell` (m).
  void build(const std::vector<Vec3>& position, double cell);

  // Calls f(j) once for every particle j in the 27 cells around x.
  template <class F> void for_each_near(const Vec3& x, F&& f) const {
    for_each_near_position(x, [&](std::int32_t j, const Vec3&) { f(j); });
  }
  // Calls f(j, x_j) with the position at build time from the grid's contiguous copy.
  template <class F> void for_each_near_position(const Vec3& x, F&& f) const;

  [[nodiscard]] bool dense() const { return dense_; }
  [[nodiscard]] std::size_t bytes() const {
    return start_.capacity() * sizeof(std::int32_t) + members_.capacity() * sizeof(std::int32_t) +
           member_position_.capacity() * sizeof(Vec3);
  }

 private:
  [[nodiscard]] std::uint64_t row_hash(std::int64_t iy, std::int64_t iz) const {
    auto h = static_cast<std::uint64_t>(iy) * 19349663ULL ^ static_cast<std::uint64_t>(iz) * 83492791ULL;
    return h ^ (h >> 29);
  }
  [[nodiscard]] std::uint64_t bucket(std::int64_t ix, std::int64_t iy, std::int64_t iz) const {
    return (row_hash(iy, iz) + static_cast<std::uint64_t>(ix)) & mask_;
  }
  [[nodiscard]] std::int64_t cell_of(double c, int axis) const {
    return static_cast<std::int64_t>(std::floor((c - origin_[axis]) * inverse_cell_));
  }
  template <class F> void visit(std::int64_t first, std::int64_t last, F& f) const {
    for (std::int64_t m = start_[static_cast<std::size_t>(first)]; m < start_[static_cast<std::size_t>(last) + 1]; ++m)
      f(members_[static_cast<std::size_t>(m)], member_position_[static_cast<std::size_t>(m)]);
  }

  static inline std::atomic<std::int64_t> constructed_{0};
  double inverse_cell_ = 0;
  Vec3 origin_ = Vec3::Zero();
  bool dense_ = true;
  std::array<std::int64_t, 3> cells_{0, 0, 0};  // dense: cells per axis
  std::uint64_t mask_ = 0;                       // hashed: table size - 1
  std::vector<std::int32_t> start_;              // [cells + 1]
  std::vector<std::int32_t> members_;            // particle indices, grouped by cell
  std::vector<Vec3> member_position_;            // their positions, same order
};

template <class F> void NeighbourGrid::for_each_near_position(const Vec3& x, F&& f) const {
  std::int64_t c[3] = {cell_of(x[0], 0), cell_of(x[1], 1), cell_of(x[2], 2)};
  if (dense_) {
    std::int64_t x0 = std::max<std::int64_t>(c[0] - 1, 0), x1 = std::min<std::int64_t>(c[0] + 1, cells_[0] - 1);
    if (x0 > x1) return;
    for (std::int64_t z = std::max<std::int64_t>(c[2] - 1, 0); z <= std::min<std::int64_t>(c[2] + 1, cells_[2] - 1); ++z)
      for (std::int64_t y = std::max<std::int64_t>(c[1] - 1, 0); y <= std::min<std::int64_t>(c[1] + 1, cells_[1] - 1);
           ++y) {
        std::int64_t row = (z * cells_[1] + y) * cells_[0];
        visit(row + x0, row + x1, f);
      }
    return;
  }
  // The nine rows' runs of three buckets; each bucket is visited once even where runs of
  // different rows share buckets (hash collisions) or a run wraps around the table's end.
  std::array<std::uint64_t, 9> first{};
  std::size_t rows = 0;
  bool plain = true;  // no run wraps or meets another
  for (std::int64_t dz = -1; dz <= 1; ++dz)
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      const std::uint64_t b = bucket(c[0] - 1, c[1] + dy, c[2] + dz);
      plain = plain && b + 2 <= mask_;
      for (std::size_t k = 0; k < rows && plain; ++k) plain = (b > first[k] ? b - first[k] : first[k] - b) > 2;
      first[rows++] = b;
    }
  if (plain) {
    for (std::size_t k = 0; k < rows; ++k)
      visit(static_cast<std::int64_t>(first[k]), static_cast<std::int64_t>(first[k] + 2), f);
    return;
  }
  std::array<std::uint64_t, 27> buckets{};
  std::size_t count = 0;
  for (std::size_t k = 0; k < rows; ++k)
    for (std::uint64_t dx = 0; dx < 3; ++dx) {
      const std::uint64_t b = (first[k] + dx) & mask_;
      bool seen = false;
      for (std::size_t m = 0; m < count; ++m) seen = seen || buckets[m] == b;
      if (!seen) buckets[count++] = b;
    }
  for (std::size_t k = 0; k < count; ++k)
    visit(static_cast<std::int64_t>(buckets[k]), static_cast<std::int64_t>(buckets[k]), f);
}

}  // namespace shard::dem
