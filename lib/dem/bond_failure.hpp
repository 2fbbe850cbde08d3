// Effect `bond_failure`: irreversible failure of a bond at its material's critical stretch
// (r - r0)/r0 >= failure_stretch (DESIGN.md §5). The energy the bond stored at that instant,
// k (r - r0)^2 / 2, is booked as `dissipated`.
//
// Failure is decided at the start of each force evaluation, before `bonds` adds its forces
// (the table puts this row first), so the forces of a step always belong to the topology of
// the same state: recomputing the forces of a saved state breaks nothing more and gives the
// same numbers, which makes restarts bit-identical.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "engine/effect.hpp"

namespace shard::dem {

class BondFailureEffect final : public Effect {
 public:
  explicit BondFailureEffect(const Model& model);

  [[nodiscard]] std::string_view name() const override { return "bond_failure"; }
  void add_forces(Model& model) override;
  void report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const override;
  void restore(const std::vector<EnergyTerm>& terms, const std::vector<Counter>& counters) override;

  // The failure stretch a bond between particles of materials a and b gets: the smaller of
  // the two; none if neither material has one.
  static std::optional<double> failure_stretch(const Model& model, std::size_t bond);

  // ((1 + s_c) r0)^2 of a bond (m^2), +inf if it never fails.
  [[nodiscard]] double critical_length_squared(std::size_t bond) const { return critical_length_squared_[bond]; }
  // `bonds` (a BondsEffect built with this effect) decides the failures in its force pass and
  // books each one here; this effect's own pass then stops.
  void delegate() { delegated_ = true; }
  // Breaks `bond`, found at the squared length r2 (m^2), and books its stored energy.
  void book(Model& model, std::size_t bond, double r2);

 private:
  std::vector<double> critical_length_squared_;  // per bond, ((1 + s_c) r0)^2, m^2; +inf never
  ExactSum dissipated_;                          // J, of the bonds this process books
  bool delegated_ = false;
};

}  // namespace shard::dem
