// Effect `bonds`: the bonded-particle network (DESIGN.md §5, docs/dem.md). Each intact bond
// acts with the pair law of dem/bond_law.hpp; forces are gathered per particle over its
// partners in particle-id order.
//
// The adjacency keeps, per particle, only its intact bonds (in partner-id order), each as the
// partner's index and a bond type: the rest length, stiffness, mass weights, failure length and
// repulsion share the force loop needs, stored once per distinct combination (a lattice body
// has a handful), so the loop streams 8 bytes per bond and reads no broken flag. When particle ids increase
// with the index (every model the tools build, and each rank's local model), a particle keeps
// only its partners of higher index and each bond is evaluated once: its force goes to both
// ends, the partner's share subtracted as the exact negation. A particle then receives the
// terms of its lower partners (while their rows are swept, in index order) before those of its
// own row: the same terms in the same partner-id order as a gather from both ends, so the
// sums are bit-identical to it (docs/parallel.md). Bonds that another
// effect breaks are found by comparing Model::bonds::broken with the flags the adjacency was
// last brought up to date with. When `bond_failure` is active too, the registry builds this
// effect with it (it precedes `bonds` in the table), and this effect then decides failure
// inside its own pass: a bond whose squared length has reached the critical one is skipped at
// both ends and booked by `bond_failure`, which is what deciding failures before the force
// pass would give.
#pragma once

#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/effect.hpp"

namespace shard::dem {

class BondFailureEffect;

class BondsEffect final : public Effect {
 public:
  // With `failure`, failures are decided in the force pass at the critical lengths of
  // `failure`, which books them; `failure` must outlive this effect and no longer makes its
  // own pass.
  explicit BondsEffect(const Model& model, BondFailureEffect* failure = nullptr);

  [[nodiscard]] std::string_view name() const override { return "bonds"; }
  void add_forces(Model& model) override;
  // dt = 2 / omega_max with omega_max^2 bounded (Gershgorin) by
  //   max_i sum_j k_t,ij (1/m_i + 1/sqrt(m_i m_j)),
  // k_t the tangent stiffness at the state of the last force evaluation (compression
  // stiffens it). For a uniform chain this is the exact 2 sqrt(k/m).
  [[nodiscard]] double stable_dt(const Model& model) const override;
  void report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const override;
  // Under MPI the adjacency keeps only the bonds of evaluated particles (a bond between two
  // ghosts acts on nothing this rank integrates): rebuilt at the next force evaluation.
  void set_ledger_scope(const RankScope& scope) override;

  [[nodiscard]] std::size_t bytes() const;

 private:
  // What the force loop needs about a bond besides its partner.
  struct BondType {
    double rest_length;       // m
    double stiffness;         // N/m
    double weight;            // 1/m_i + 1/sqrt(m_i m_j), 1/kg (i: the particle whose row holds the entry)
    double partner_weight;    // 1/m_j + 1/sqrt(m_i m_j), 1/kg
    double critical_squared;  // squared failure length, m^2 (+inf: never, or failure not decided here)
    double share;             // repulsion share beta of the pair law
  };
  // One adjacency entry: a bond seen from one end.
  struct Link {
    std::int32_t partner;  // particle index
    std::int32_t type;     // row of type_
  };

  void build(const Model& model);
  // beta of the bond between particles i and j: their bodies' value, the mean across two bodies.
  [[nodiscard]] double pair_share(const Model& model, std::size_t i, std::size_t j) const;
  // Removes `bond` from particle i's intact entries (keeping the partner order).
  void drop(std::size_t i, std::int32_t bond);
  // Brings the adjacency up to date with Model::bonds::broken; false if a bond was restored.
  bool follow_flags(const Model& model);

  std::vector<std::int32_t> offset_;  // [N+1]: entries of particle i start at offset_[i]
  std::vector<std::int32_t> end_;     // [N]: its intact entries end at end_[i]
  std::vector<Link> link_;
  std::vector<std::int32_t> bond_;    // row of Model::bonds of each entry
  std::size_t bond_count_ = 0;        // Model::bonds rows at the last build
  std::vector<BondType> type_;
  std::vector<double> share_by_body_;  // beta of each body (dem/shock.hpp)
  std::vector<std::uint8_t> broken_seen_;  // Model::bonds::broken as the adjacency knows it
  BondFailureEffect* failure_ = nullptr;
  std::vector<std::pair<std::int32_t, double>> failed_;  // bonds failing in this pass, squared length
  bool half_ = false;            // rows hold the partners of higher index only (see above)
  std::vector<double> omega2_;   // half_: per particle, the stiffness sum of the last evaluation, 1/s^2
  double omega_squared_max_ = 0;  // at the last force evaluation, 1/s^2
};

}  // namespace shard::dem
