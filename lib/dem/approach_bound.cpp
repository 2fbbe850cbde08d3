#include "dem/approach_bound.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace shard::dem {

namespace {

// The finaliser of splitmix64: every bit of the key reaches the low bits the table uses.
std::size_t spread(std::uint64_t key) {
  key = (key ^ (key >> 30)) * 0xbf58476d1ce4e5b9ULL;
  key = (key ^ (key >> 27)) * 0x94d049bb133111ebULL;
  return static_cast<std::size_t>(key ^ (key >> 31));
}

}  // namespace

// A coordinate beyond the 2^21 cells of an axis (kilometres at millimetre cells) goes to the
// outermost cell: particles beyond it are then taken as neighbours, never missed.
std::uint64_t ApproachBound::key_of(const Vec3& x) const {
  constexpr auto count = static_cast<double>(std::int64_t{1} << index_bits);
  std::uint64_t key = 0;
  for (int a = 0; a < 3; ++a) {
    double f = std::floor(x[a] * inverse_edge_) + 0.5 * count;
    f = f > count - 1 ? count - 1 : (f >= 0 ? f : 0.0);
    key = (key << index_bits) | static_cast<std::uint64_t>(f);
  }
  return key;
}

std::int32_t ApproachBound::find(std::uint64_t key) const {
  const std::size_t mask = slot_.size() - 1;
  for (std::size_t s = spread(key) & mask;; s = (s + 1) & mask) {
    if (slot_[s].key == key) return slot_[s].value;
    if (slot_[s].key == empty) return -1;
  }
}

void ApproachBound::reset_table(std::size_t keys) {
  std::size_t size = 64;
  while (size < 2 * keys) size *= 2;
  slot_.assign(size, Slot{empty, -1});
  keys_ = 0;
  cells_ = 0;
}

ApproachBound::Slot& ApproachBound::slot_for(std::uint64_t key) {
  if (2 * (keys_ + 1) > slot_.size()) {  // fuller than half: grow
    std::vector<Slot> old = std::move(slot_);
    slot_.assign(2 * old.size(), Slot{empty, -1});
    for (const Slot& s : old)
      if (s.key != empty) {
        std::size_t mask = slot_.size() - 1, at = spread(s.key) & mask;
        while (slot_[at].key != empty) at = (at + 1) & mask;
        slot_[at] = s;
      }
  }
  const std::size_t mask = slot_.size() - 1;
  std::size_t s = spread(key) & mask;
  while (slot_[s].key != key && slot_[s].key != empty) s = (s + 1) & mask;
  if (slot_[s].key == empty) {
    slot_[s] = {key, -1};
    ++keys_;
  }
  return slot_[s];
}

void ApproachBound::count(std::uint64_t key) {
  Slot& s = slot_for(key);
  s.value = s.value < 0 ? 1 : s.value + 1;
}

void ApproachBound::number(std::uint64_t key) {
  Slot& s = slot_for(key);
  if (s.value < 0) s.value = cells_++;
}

double ApproachBound::stable_dt(const Particles& p, const std::vector<std::uint8_t>* own, double radius_min,
                                double radius_max, double needed) {
  const std::size_t n = p.size();
  constexpr double none = std::numeric_limits<double>::infinity();
  if (n == 0 || !(radius_max > 0)) return none;
  double v2_max = 0;
  for (const Vec3& v : p.velocity) v2_max = std::max(v2_max, v.squaredNorm());
  if (v2_max == 0) return none;
  const double v_max = std::sqrt(v2_max);
  const double edge = cell_in_radii * radius_max;
  inverse_edge_ = 1.0 / edge;
  const double far = (edge - 2.0 * radius_max) / (2.0 * v_max);
  // No pair closes faster than 2 v_max.
  if (std::min(0.25 * radius_min / v_max, far) >= needed) return far;
  // A pair closing faster than w_needed would lower the step below `needed`; one of its two
  // particles is then faster than w_needed / 2.
  const double w_needed = std::isfinite(needed) ? 0.5 * radius_min / needed : 0.0;
  const double fast2 = 0.25 * w_needed * w_needed;
  fast_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if ((!own || (*own)[i]) && p.velocity[i].squaredNorm() > fast2) fast_.push_back(static_cast<std::int32_t>(i));
  if (fast_.empty()) return std::min(needed, far);

  // A fast particle with no other particle in the cells around it approaches nothing: the
  // cells of all other particles go into a Bloom filter and the fast ones are counted per
  // cell, and only the "busy" fast particles, with a neighbour (or a false alarm of the
  // filter, about 3 % of them), have their pairs evaluated.
  key_.resize(n);
  filter_.reset(16 * n);
  is_fast_.assign(n, 0);
  for (std::int32_t i : fast_) is_fast_[static_cast<std::size_t>(i)] = 1;
  for (std::size_t i = 0; i < n; ++i) {
    key_[i] = key_of(p.position[i]);
    if (!is_fast_[i] && (i == 0 || key_[i] != key_[i - 1] || is_fast_[i - 1])) filter_.add(spread(key_[i]));
  }
  reset_table(2 * fast_.size());
  for (std::int32_t i : fast_) count(key_[static_cast<std::size_t>(i)]);
  busy_.clear();
  for (std::int32_t i : fast_) {
    std::int32_t others = -1;  // itself
    for_each_around(key_[static_cast<std::size_t>(i)], [&](std::uint64_t key) {
      if (filter_.may_hold(spread(key))) others = 1;
      if (std::int32_t c = find(key); c > 0) others += c;
    });
    if (others > 0) busy_.push_back(i);
  }
  if (busy_.empty()) return std::min(needed, far);

  // The cells around the busy ones, numbered, and their members.
  reset_table(4 * busy_.size());  // grows as needed: neighbours share cells
  for (std::int32_t i : busy_)
    for_each_around(key_[static_cast<std::size_t>(i)], [&](std::uint64_t key) { number(key); });
  // The filter now holds the numbered cells and turns most particles away before the table.
  filter_.reset(16 * static_cast<std::size_t>(cells_));
  for (const Slot& slot : slot_)
    if (slot.key != empty && slot.value >= 0) filter_.add(spread(slot.key));
  member_cell_.resize(n);
  start_.assign(static_cast<std::size_t>(cells_) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    std::int32_t c = filter_.may_hold(spread(key_[i])) ? find(key_[i]) : -1;
    member_cell_[i] = c;
    if (c >= 0) ++start_[static_cast<std::size_t>(c) + 1];
  }
  for (std::size_t c = 0; c < static_cast<std::size_t>(cells_); ++c) start_[c + 1] += start_[c];
  member_.resize(static_cast<std::size_t>(start_.back()));
  {
    std::vector<std::int32_t> next(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      if (std::int32_t c = member_cell_[i]; c >= 0)
        member_[static_cast<std::size_t>(next[static_cast<std::size_t>(c)]++)] = static_cast<std::int32_t>(i);
  }
  // The fastest approach of a busy particle to any particle of the cells around it: the rate
  // -(v_j - v_i).(x_j - x_i) / |x_j - x_i| at which their distance shrinks. Pairs that cannot
  // beat max(w, w_needed) are skipped by tests with a margin far above rounding, so that the
  // maximum is the same in whatever order (and on whichever rank) the pairs come.
  double w = 0, skip2 = w_needed * w_needed * (1 - 1e-9);
  for (std::int32_t i : busy_) {
    const Vec3 xi = p.position[static_cast<std::size_t>(i)];
    const Vec3 vi = p.velocity[static_cast<std::size_t>(i)];
    for_each_around(key_[static_cast<std::size_t>(i)], [&](std::uint64_t key) {
      auto c = static_cast<std::size_t>(find(key));  // numbered above
      for (auto m = static_cast<std::size_t>(start_[c]); m < static_cast<std::size_t>(start_[c + 1]); ++m) {
        auto j = static_cast<std::size_t>(member_[m]);
        const Vec3 u = p.velocity[j] - vi;
        if (u.squaredNorm() <= skip2) continue;  // |v_j - v_i| bounds the approach
        const Vec3 d = p.position[j] - xi;
        double approach = -u.dot(d);
        if (approach <= 0 || approach * approach <= skip2 * d.squaredNorm()) continue;
        w = std::max(w, approach / d.norm());
        skip2 = std::max(skip2, w * w * (1 - 1e-9));
      }
    });
  }
  if (w <= w_needed) return std::min(needed, far);
  return std::min(0.5 * radius_min / w, far);
}

}  // namespace shard::dem
