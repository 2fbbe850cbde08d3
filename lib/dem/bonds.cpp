#include "dem/bonds.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <unordered_map>

#include "dem/bond_failure.hpp"
#include "dem/bond_law.hpp"
#include "dem/shock.hpp"
#include "dem/topology.hpp"

namespace shard::dem {

namespace {

// Bond types are told apart by the bits of their values, so sharing one changes no number.
struct TypeKey {
  std::array<std::uint64_t, 6> bits;
  bool operator==(const TypeKey&) const = default;
};
struct TypeHash {
  std::size_t operator()(const TypeKey& k) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (std::uint64_t b : k.bits) h = (h ^ b) * 0x100000001b3ULL + (h >> 29);
    return static_cast<std::size_t>(h);
  }
};

}  // namespace

BondsEffect::BondsEffect(const Model& model, BondFailureEffect* failure) {
  // Repulsion share of each body (its material's Hugoniot); a bond across two bodies takes the mean.
  for (std::size_t b = 0; b < model.bodies.size(); ++b)
    share_by_body_.push_back(repulsion_share(model, static_cast<std::int32_t>(b)));
  if (failure) {
    failure_ = failure;
    failure->delegate();
  }
  build(model);
  // The stiffness bound before the first force evaluation: every intact bond at rest, summed
  // per particle in partner-id order as the force pass does.
  std::size_t n = end_.size();
  std::vector<double> w(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (auto e = static_cast<std::size_t>(offset_[i]); e < static_cast<std::size_t>(end_[i]); ++e) {
      const BondType& t = type_[static_cast<std::size_t>(link_[e].type)];
      w[i] += t.stiffness * t.weight;
      if (half_) w[static_cast<std::size_t>(link_[e].partner)] += t.stiffness * t.partner_weight;
    }
    omega_squared_max_ = std::max(omega_squared_max_, w[i]);
  }
}

void BondsEffect::build(const Model& model) {
  BondTopology t = BondTopology::build(model);
  const auto& mass = model.particles.mass;
  const auto& b = model.bonds;
  std::size_t n = t.particle_count();
  const auto& id = model.particles.id;
  half_ = true;
  for (std::size_t i = 1; i < n && half_; ++i) half_ = id[i - 1] < id[i];
  omega2_.assign(half_ ? n : 0, 0.0);
  bond_count_ = b.size();
  // The rows keep the intact bonds (of higher-index partners only, for half_), contiguously.
  offset_.assign(n + 1, 0);
  end_.resize(n);
  link_.clear();
  bond_.clear();
  type_.clear();
  std::unordered_map<TypeKey, std::int32_t, TypeHash> types;
  TypeKey last{};
  std::int32_t last_type = -1;
  for (std::size_t i = 0; i < n; ++i) {
    offset_[i] = static_cast<std::int32_t>(link_.size());
    for (auto e = static_cast<std::size_t>(t.offset[i]); e < static_cast<std::size_t>(t.offset[i + 1]); ++e) {
      auto m = static_cast<std::size_t>(t.bond[e]);
      auto j = static_cast<std::size_t>(t.partner[e]);
      if (b.broken[m] || (half_ && j < i) || !(evaluates(i) || evaluates(j))) continue;
      BondType bt{b.rest_length[m], b.stiffness[m], 1.0 / mass[i] + 1.0 / std::sqrt(mass[i] * mass[j]),
                  1.0 / mass[j] + 1.0 / std::sqrt(mass[j] * mass[i]),
                  failure_ ? failure_->critical_length_squared(m) : std::numeric_limits<double>::infinity(),
                  pair_share(model, i, j)};
      TypeKey key{{std::bit_cast<std::uint64_t>(bt.rest_length), std::bit_cast<std::uint64_t>(bt.stiffness),
                   std::bit_cast<std::uint64_t>(bt.weight), std::bit_cast<std::uint64_t>(bt.partner_weight),
                   std::bit_cast<std::uint64_t>(bt.critical_squared), std::bit_cast<std::uint64_t>(bt.share)}};
      if (last_type < 0 || !(key == last)) {
        auto [it, added] = types.try_emplace(key, static_cast<std::int32_t>(type_.size()));
        if (added) type_.push_back(bt);
        last = key;
        last_type = it->second;
      }
      link_.push_back({t.partner[e], last_type});
      bond_.push_back(t.bond[e]);
    }
    end_[i] = static_cast<std::int32_t>(link_.size());
  }
  offset_[n] = static_cast<std::int32_t>(link_.size());
  link_.shrink_to_fit();
  bond_.shrink_to_fit();
  broken_seen_ = b.broken;
}

std::size_t BondsEffect::bytes() const {
  return (offset_.capacity() + end_.capacity() + bond_.capacity()) * sizeof(std::int32_t) +
         link_.capacity() * sizeof(Link) + type_.capacity() * sizeof(BondType) + broken_seen_.capacity() +
         omega2_.capacity() * sizeof(double);
}

void BondsEffect::drop(std::size_t i, std::int32_t bond) {
  auto e = static_cast<std::size_t>(offset_[i]);
  auto e_end = static_cast<std::size_t>(end_[i]);
  while (e < e_end && bond_[e] != bond) ++e;
  if (e == e_end) return;
  auto from = static_cast<std::ptrdiff_t>(e + 1), to = static_cast<std::ptrdiff_t>(e_end);
  std::copy(link_.begin() + from, link_.begin() + to, link_.begin() + from - 1);
  std::copy(bond_.begin() + from, bond_.begin() + to, bond_.begin() + from - 1);
  --end_[i];
}

bool BondsEffect::follow_flags(const Model& model) {
  const auto& b = model.bonds;
  constexpr std::size_t block = 4096;
  for (std::size_t first = 0; first < b.size(); first += block) {
    std::size_t len = std::min(block, b.size() - first);
    if (std::memcmp(b.broken.data() + first, broken_seen_.data() + first, len) == 0) continue;
    for (std::size_t m = first; m < first + len; ++m) {
      if (b.broken[m] == broken_seen_[m]) continue;
      if (!b.broken[m]) return false;
      broken_seen_[m] = 1;
      drop(static_cast<std::size_t>(b.i[m]), static_cast<std::int32_t>(m));
      drop(static_cast<std::size_t>(b.j[m]), static_cast<std::int32_t>(m));
    }
  }
  return true;
}

void BondsEffect::add_forces(Model& model) {
  // Particles and bonds added during the run (FEM->DEM conversion), or bonds restored to an
  // earlier state: rebuild the adjacency.
  if (end_.size() != model.particles.size() || bond_count_ != model.bonds.size() || !follow_flags(model))
    build(model);
  const Vec3* x = model.particles.position.data();
  Vec3* f = model.particles.force.data();
  const std::int32_t* offset = offset_.data();
  const std::int32_t* end = end_.data();
  const Link* link = link_.data();
  const BondType* type = type_.data();
  const bool decide = failure_ != nullptr;
  auto n = static_cast<std::int64_t>(end_.size());
  double omega2_max = 0;
  failed_.clear();
  if (half_) {
    // Each bond once, from its lower end; f[i] and omega2[i] already hold the terms of i's
    // lower partners when its row is swept.
    double* omega2_of = omega2_.data();
    std::fill(omega2_.begin(), omega2_.end(), 0.0);
    for (std::int64_t i = 0; i < n; ++i) {
      const Vec3 xi = x[i];
      Vec3 fi = f[i];
      double omega2 = omega2_of[i];
      bool failing = false;
      for (std::int32_t e = offset[i]; e < end[i]; ++e) {
        const BondType& t = type[link[e].type];
        const std::int32_t j = link[e].partner;
        const Vec3 d = x[j] - xi;
        double r2 = d.squaredNorm();
        // Failure at (r - r0)/r0 >= s_c.
        if (decide && !(r2 < t.critical_squared)) [[unlikely]] {
          failing = true;
          continue;
        }
        double r = std::sqrt(r2);
        PairResponse p = bond_response(t.stiffness, t.rest_length, r, t.share);
        const Vec3 term = (p.tension / r) * d;
        fi += term;
        f[j] -= term;
        omega2 += p.stiffness * t.weight;
        omega2_of[j] += p.stiffness * t.partner_weight;
      }
      f[i] = fi;
      omega2_max = std::max(omega2_max, omega2);
      if (failing) [[unlikely]]
        for (std::int32_t e = offset[i]; e < end[i]; ++e) {
          double r2 = (x[link[e].partner] - xi).squaredNorm();
          if (!(r2 < type[link[e].type].critical_squared)) failed_.emplace_back(bond_[static_cast<std::size_t>(e)], r2);
        }
    }
  } else {
    for (std::int64_t i = 0; i < n; ++i) {
      const Vec3 xi = x[i];
      Vec3 fi = Vec3::Zero();
      double omega2 = 0;
      bool failing = false;
      for (std::int32_t e = offset[i]; e < end[i]; ++e) {
        const BondType& t = type[link[e].type];
        const Vec3 d = x[link[e].partner] - xi;
        double r2 = d.squaredNorm();
        // Failure at (r - r0)/r0 >= s_c, decided on the same squared length at both ends.
        if (decide && !(r2 < t.critical_squared)) [[unlikely]] {
          failing = true;
          continue;
        }
        double r = std::sqrt(r2);
        PairResponse p = bond_response(t.stiffness, t.rest_length, r, t.share);
        fi += (p.tension / r) * d;
        omega2 += p.stiffness * t.weight;
      }
      f[i] += fi;
      omega2_max = std::max(omega2_max, omega2);
      // Kept out of the loop above, which then calls nothing and keeps its sums in registers.
      if (failing) [[unlikely]]
        for (std::int32_t e = offset[i]; e < end[i]; ++e) {
          const std::int32_t j = link[e].partner;
          double r2 = (x[j] - xi).squaredNorm();
          if (i < j && !(r2 < type[link[e].type].critical_squared))
            failed_.emplace_back(bond_[static_cast<std::size_t>(e)], r2);
        }
    }
  }
  omega_squared_max_ = omega2_max;
  if (failed_.empty()) return;
  // In bond-row order, as bond_failure's own pass would book them.
  std::sort(failed_.begin(), failed_.end());
  const auto& bonds = model.bonds;
  for (const auto& [m, r2] : failed_) {
    auto row = static_cast<std::size_t>(m);
    failure_->book(model, row, r2);
    broken_seen_[row] = 1;
    drop(static_cast<std::size_t>(bonds.i[row]), m);
    drop(static_cast<std::size_t>(bonds.j[row]), m);
  }
}

void BondsEffect::set_ledger_scope(const RankScope& scope) {
  const bool changed = scope.evaluated != ledger_scope().evaluated;
  Effect::set_ledger_scope(scope);
  if (changed) end_.clear();  // add_forces builds again
}

double BondsEffect::pair_share(const Model& model, std::size_t i, std::size_t j) const {
  const auto& body = model.particles.body;
  double bi = share_by_body_[static_cast<std::size_t>(body[i])], bj = share_by_body_[static_cast<std::size_t>(body[j])];
  return bi == bj ? bi : 0.5 * (bi + bj);
}

double BondsEffect::stable_dt(const Model&) const {
  if (omega_squared_max_ <= 0) return std::numeric_limits<double>::infinity();
  return 2.0 / std::sqrt(omega_squared_max_);
}

void BondsEffect::report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const {
  const auto& b = model.bonds;
  const auto& x = model.particles.position;
  ExactSum energy;
  std::int64_t intact = 0;
  for (std::size_t m = 0; m < b.size(); ++m) {
    if (b.broken[m] || !books(static_cast<std::size_t>(b.i[m]))) continue;
    ++intact;
    double r = (x[static_cast<std::size_t>(b.j[m])] - x[static_cast<std::size_t>(b.i[m])]).norm();
    double beta = pair_share(model, static_cast<std::size_t>(b.i[m]), static_cast<std::size_t>(b.j[m]));
    energy.add(bond_energy(b.stiffness[m], b.rest_length[m], r, beta));
  }
  terms.push_back({"bond_energy", energy.value(), EnergyTerm::Kind::stored, energy});
  counters.push_back({"intact_bonds", static_cast<double>(intact)});
}

}  // namespace shard::dem
