// Explicit time integration of a model under its active effects (DESIGN.md §3): velocity
// Verlet (kick-drift-kick) on every mass point, DEM particles and FEM nodes alike, with
// prescribed velocity components and the energy ledger.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/effect.hpp"

namespace shard {

struct EffectTiming {
  std::string name;
  double seconds = 0;  // wall time in add_forces and after_step
};

// The ledger at one instant. balance = kinetic + stored + dissipated - work - initial total.
struct Ledger {
  double time = 0;
  double kinetic = 0;
  std::vector<EnergyTerm> terms;
  std::vector<Counter> counters;
  Vec3 momentum = Vec3::Zero();
  // The exact sums behind kinetic and momentum (kinetic == kinetic_sum.value()); an MPI run
  // adds the ranks' partial sums of them (core/exact_sum.hpp).
  ExactSum kinetic_sum;
  std::array<ExactSum, 3> momentum_sum;
  [[nodiscard]] double total() const;  // kinetic + stored + dissipated - work
  [[nodiscard]] double value(const std::string& name) const;  // a term or counter, 0 if absent
};

// The step to take from the stable one of the active effects (s): dt_safety * stable, or the
// run's fixed dt. A fixed dt above the stable one is an InputError (exit 2) naming both.
[[nodiscard]] double choose_time_step(const RunSettings& run, double stable);

class Simulation {
 public:
  Simulation(Model& model, std::vector<std::unique_ptr<Effect>> effects);

  // Stable time step of the active effects, min over effects (s), without the safety factor;
  // after a step that changed the whole model, the one found before the change (the effects
  // see new particles and bonds only at their next force evaluation).
  [[nodiscard]] double stable_dt() const;
  // What set the last stable_dt(): effect index * parts_per_effect + the effect's bound part;
  // -1 for none or for the step held across a whole-model change. bound_label names a code.
  static constexpr int parts_per_effect = 4;
  [[nodiscard]] int bound_code() const { return bound_code_; }
  [[nodiscard]] std::string bound_label(int code) const;
  // choose_time_step of this model's run settings and stable_dt.
  [[nodiscard]] double choose_dt() const { return choose_time_step(model_.run, stable_dt()); }

  // Zeroes forces, lets every effect add its own (timed), and applies the constraints.
  void compute_forces();
  // One velocity-Verlet step of length dt; forces must be current (compute_forces once first).
  // Returns true if an effect changed the topology (the caller should recompute dt).
  bool step(double dt);

  // Whole-model changes (Effect::changes_whole_model): whether one is due at the current
  // state, and making them (returns true if the model changed). A simulation that defers them
  // (the local model of a decomposed run) leaves them out of step(); the decomposition makes
  // them on the global model.
  [[nodiscard]] bool whole_model_change_due() const;
  bool change_whole_model(double dt);
  void defer_whole_model_changes() { defer_whole_model_ = true; }

  // Sets every prescribed velocity component (done after each kick; runners call it once
  // before the first step so that the initial state already satisfies the constraints).
  void apply_prescribed_velocities();

  [[nodiscard]] Ledger ledger() const;
  // Wall time per effect, with the work an effect does inside another's calls (time_shares)
  // moved to it.
  [[nodiscard]] std::vector<EffectTiming> timings() const;
  [[nodiscard]] const std::vector<std::unique_ptr<Effect>>& effects() const { return effects_; }
  [[nodiscard]] Model& model() { return model_; }
  // Work done on the model by prescribed velocities so far (J).
  [[nodiscard]] double boundary_work() const { return boundary_work_.value(); }
  [[nodiscard]] const ExactSum& boundary_work_sum() const { return boundary_work_; }
  void set_boundary_work(const ExactSum& w) { boundary_work_ = w; }  // restart, repartition
  void set_boundary_work(double w) { boundary_work_ = ExactSum(w); }

  // What the ledger of this simulation books (Effect::set_ledger_scope): under MPI the
  // particles, nodes and elements flagged as owned, with their kinetic energy and momentum;
  // unset: everything. The flags must outlive the simulation.
  void set_ledger_scope(const RankScope& scope);

  // Domain decomposition (engine/decomposition.hpp): called after the drift, before the
  // forces are computed, and again at the end of the step, so that ghost particles carry
  // their owners' positions and velocities whenever an effect reads them.
  void set_halo_exchange(std::function<void()> exchange) { halo_exchange_ = std::move(exchange); }

 private:
  void kick(double half_dt);
  void kick_drift(double half_dt, double dt);  // kick, prescribed velocities, drift; zeroes the forces
  void add_forces();                           // every effect's forces, timed, onto the current ones
  // Adds half_dt times the power of the reactions at the prescribed components to the
  // boundary work, term by term (exact and in no particular order).
  void add_constraint_work(double half_dt);

  Model& model_;
  std::vector<std::unique_ptr<Effect>> effects_;
  std::vector<EffectTiming> timings_;
  ExactSum boundary_work_;  // J
  RankScope scope_;
  std::function<void()> halo_exchange_;
  std::vector<Vec3> saved_position_;  // kick_drift: prescribed particles and nodes before the drift
  bool defer_whole_model_ = false;
  double held_stable_dt_ = 0;          // > 0: the stable step found before this step's whole-model change
  mutable int bound_code_ = -1;        // of the last stable_dt()
};

}  // namespace shard
