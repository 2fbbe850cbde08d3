// Effect `contact`: repulsion between particles that are not held by an intact bond (other
// bodies, broken neighbours, different materials), DESIGN.md §5, docs/dem.md.
//
// A pair (i, j) at distance r < R_i + R_j pushes apart with the compression branch of the
// bond law, smoothed at first touch (dem/bond_law.hpp, contact_response), with r0 = R_i + R_j
// and the pair stiffness
// k_ij = 2 k_i k_j / (k_i + k_j) (k_i: the bond stiffness of particle i's body). Candidate
// pairs come from a Verlet list (cut-off R_i + R_j + skin) built on a cell list; only the
// lists of particles that have moved are searched again (docs/dem.md, "Neighbour search").
// Pairs held by an intact bond are left out of the lists; a pair whose bond breaks is added
// to both lists at the next force evaluation. Each particle's list is ordered by partner id
// and forces are gathered, so the sum does not depend on when the list was rebuilt (pairs
// beyond the cut-off add nothing).
#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

#include "dem/approach_bound.hpp"
#include "dem/neighbour_grid.hpp"
#include "dem/topology.hpp"
#include "engine/effect.hpp"

namespace shard::dem {

class ContactEffect final : public Effect {
 public:
  explicit ContactEffect(const Model& model);

  [[nodiscard]] std::string_view name() const override { return "contact"; }
  void add_forces(Model& model) override;
  // min of the mass-spring bound over the contacts of the last force evaluation (as for
  // bonds) and the kinematic bound of dem/approach_bound.hpp: no pair that can meet closes by
  // more than half the smallest radius in one step, so a hypervelocity contact is never
  // stepped over.
  [[nodiscard]] double stable_dt(const Model& model) const override;
  [[nodiscard]] double stable_dt_given(const Model& model, double others) const override;
  // 0: the contacts' stiffness set the bound, 1: the kinematic bound.
  [[nodiscard]] int bound_part() const override { return kinematic_bound_ ? 1 : 0; }
  [[nodiscard]] std::string bound_label(int part) const override {
    return part == 1 ? "contact (kinematic)" : "contact (stiffness)";
  }
  void report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const override;

  [[nodiscard]] std::int64_t rebuilds() const { return rebuilds_; }
  [[nodiscard]] std::int64_t partial_rebuilds() const { return partial_rebuilds_; }
  [[nodiscard]] double skin() const { return skin_; }
  [[nodiscard]] std::size_t bytes() const;

 private:
  // The Verlet list: `capacity_` slots per particle, `count_[i]` used, ordered by partner id.
  void full_rebuild(const Model& model);
  // Re-searches the particles that have moved (see contact.cpp); false if a list overflowed.
  bool partial_rebuild(const Model& model, const std::vector<std::int32_t>& moved);
  // The id-ordered candidates of particle i within R_i + R_j + margin at the current
  // positions, without the partners an intact bond holds.
  void search(const Model& model, std::size_t i, double margin, std::vector<std::int32_t>& partner);
  bool insert(const Model& model, std::size_t owner, std::int32_t partner);
  // Whether an intact bond joins particles i and j.
  [[nodiscard]] bool held(const Model& model, std::size_t i, std::int32_t j) const;
  // Adds the pairs of the bonds broken since the lists were last brought up to date; false if
  // a list overflowed or a bond was restored (a full rebuild is then needed).
  bool admit_broken_pairs(const Model& model);
  // Whether particle a comes before particle b in id order.
  [[nodiscard]] bool before(const Model& model, std::int32_t a, std::int32_t b) const {
    if (ids_increasing_) return a < b;
    return model.particles.id[static_cast<std::size_t>(a)] < model.particles.id[static_cast<std::size_t>(b)];
  }

  BondTopology bonds_;                // to tell intact-bonded pairs apart
  std::vector<double> stiffness_;     // k_i per particle, N/m
  std::vector<double> share_;         // repulsion share beta per particle (its body's, dem/shock.hpp)
  std::vector<double> inverse_mass_;  // 1/kg
  double skin_ = 0;                   // m, R_max or cloud_skin R_max (full_rebuild)
  static constexpr double cloud_skin = 1.6;
  std::int64_t evaluations_since_rebuild_ = 0;
  double radius_max_ = 0, radius_min_ = 0;
  NeighbourGrid grid_;  // every particle at its position of the last full rebuild
  std::size_t capacity_ = 0;
  std::vector<std::int32_t> count_;
  std::vector<std::int32_t> list_partner_;  // [N * capacity_]
  std::vector<std::uint8_t> broken_seen_;   // Model::bonds::broken as the lists know it
  bool ids_increasing_ = false;             // particle ids increase with the index (id order = index order)
  std::vector<Vec3> built_at_;              // positions at the last full rebuild
  std::vector<Vec3> searched_at_;           // positions at the last search of a moving particle
  std::vector<std::uint8_t> moving_;        // displaced by more than skin/4 since the full rebuild
  std::vector<std::int32_t> moving_list_;   // those particles
  std::size_t moving_evaluated_ = 0;        // those of them this process evaluates (Effect::evaluates)
  // How many of the n particles this process evaluates (n in a serial run).
  [[nodiscard]] std::size_t evaluated_count(std::size_t n) const;
  // The moving particles at their current positions, rebuilt for each partial update (made at
  // the first one); member k is particle moving_list_[k].
  std::unique_ptr<NeighbourGrid> moving_grid_;
  std::vector<Vec3> moving_position_;
  // A resting particle has moved at most skin/4 from its position in grid_; the first test of
  // a search takes 0.3 skin so that rounding cannot drop a pair at the edge.
  static constexpr double resting_slack = 0.3;
  std::int64_t rebuilds_ = 0;               // full rebuilds
  std::int64_t partial_rebuilds_ = 0;
  double omega_squared_max_ = 0;
  mutable ApproachBound approach_;  // scratch of stable_dt
  mutable bool kinematic_bound_ = false;  // the last stable_dt_given was the kinematic bound
};

}  // namespace shard::dem
