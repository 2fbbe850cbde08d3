// The effect interface (DESIGN.md §3): one piece of physics behind a small interface.
// An effect says whether a model needs it, adds its forces, bounds the time step, may change
// the model after a step (break bonds, erode, convert), and reports its energies.
// Effects that are not active are never constructed, so they allocate and cost nothing.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/exact_sum.hpp"
#include "core/model.hpp"

namespace shard {

// One energy of the ledger (/history). The balance of a run is
//   kinetic + sum(stored) + sum(dissipated) - sum(work) = constant.
struct EnergyTerm {
  enum class Kind { stored, dissipated, work };
  EnergyTerm() = default;
  EnergyTerm(std::string name_, double value_, Kind kind_, std::optional<ExactSum> exact_ = std::nullopt)
      : name(std::move(name_)), value(value_), kind(kind_), exact(std::move(exact_)) {}
  std::string name;  // history column: "bond_energy", "contact_energy", "internal_energy", ...
  double value = 0;  // J
  Kind kind = Kind::stored;
  // The exact sum behind `value` (value == exact->value()), where the effect keeps one: an
  // MPI run adds the ranks' partial sums of it, and a checkpoint stores it so that a restart
  // continues the same sum (docs/parallel.md, "Exact ledger sums").
  std::optional<ExactSum> exact;
};

// Scalar counters that go to /history beside the energies ("broken_bonds", "eroded_elements").
struct Counter {
  std::string name;
  double value = 0;
  // The exact sum behind a counter that is not an integer ("eroded_mass"), for MPI as above.
  std::optional<ExactSum> exact = std::nullopt;
};

// What one process of a decomposed run books in the ledger: per particle, node and element a
// flag (1: booked); and which particles it evaluates the interactions of, the others' forces
// being never used there (the mass points near its slab; the owned particles of a DEM or
// coupled model and those tied to the nodes it completes, not the ghosts). An effect may leave
// out the work that only gives forces or time-step bounds of particles not evaluated. A null
// pointer: everything of that kind (a serial run).
struct RankScope {
  const std::vector<std::uint8_t>* particles = nullptr;
  const std::vector<std::uint8_t>* nodes = nullptr;
  const std::vector<std::uint8_t>* elements = nullptr;
  const std::vector<std::uint8_t>* evaluated = nullptr;
};

class Effect {
 public:
  virtual ~Effect() = default;

  // The registry name ("bonds", "contact", ...).
  [[nodiscard]] virtual std::string_view name() const = 0;

  // Adds this effect's forces to model.particles.force and model.mesh.node_force at the
  // current positions and velocities. Forces were zeroed before the first effect ran.
  virtual void add_forces(Model& model) = 0;

  // Largest time step this effect keeps stable at the current state (s); +inf if it sets none.
  [[nodiscard]] virtual double stable_dt(const Model&) const { return std::numeric_limits<double>::infinity(); }
  // The same, given the step `others` that the other effects allow: a bound at or above it may
  // come back as any value at or above it, so that an effect can skip work that cannot lower
  // the step (contact's kinematic bound over its cells). Simulation::stable_dt calls this one.
  [[nodiscard]] virtual double stable_dt_given(const Model& model, double /*others*/) const { return stable_dt(model); }
  // Which of this effect's bounds the last stable_dt_given returned (0 for an effect with
  // one), and its name in the run's report of what set the step (docs/running.md).
  [[nodiscard]] virtual int bound_part() const { return 0; }
  [[nodiscard]] virtual std::string bound_label(int /*part*/) const { return std::string(name()); }

  // Called after each complete step at time model.time: irreversible changes (failure,
  // erosion, conversion). Returns true if it changed the topology (then the stable time step
  // is recomputed).
  virtual bool after_step(Model&, double /*dt*/) { return false; }

  // An effect whose after_step changes the model as a whole (conversion appends particles,
  // bonds and ties wherever elements fail) says so here, and whether such a change is due at
  // the current state. A simulation applies it after every other effect's after_step, and the
  // next step takes the stable step found before the change; a decomposed run asks every rank
  // whether a change is due on its local model and makes it on the gathered global model
  // (engine/decomposition.hpp).
  [[nodiscard]] virtual bool changes_whole_model() const { return false; }
  [[nodiscard]] virtual bool change_due(const Model&) const { return false; }

  // Wall time (s) this effect's calls spent on the work of other effects that run inside
  // them (the FEM element loop of fem_elastic evaluates plasticity, eos, artificial viscosity
  // and hourglass control): the timings move it to those effects.
  [[nodiscard]] virtual std::vector<std::pair<std::string, double>> time_shares() const { return {}; }

  // Energies and counters for the ledger, evaluated at the current state.
  virtual void report(const Model&, std::vector<EnergyTerm>&, std::vector<Counter>&) const {}

  // Restart: sets the effect's accumulated quantities (dissipated energy, work) back to the
  // values it reported at the checkpoint. Effects whose report is a function of the model
  // state alone need not override it.
  virtual void restore(const std::vector<EnergyTerm>& /*terms*/, const std::vector<Counter>& /*counters*/) {}

  // What this process books in the ledger. Under MPI (engine/decomposition.hpp) a rank books
  // the particles, nodes and elements flagged here, the bonds whose first particle is flagged
  // and the contact pairs whose lower-index particle is flagged, so that the ranks' partial
  // sums count every particle, node, element, bond and pair once. Unset (a serial run):
  // everything.
  virtual void set_ledger_scope(const RankScope& scope) { scope_ = scope; }

 protected:
  [[nodiscard]] bool books(std::size_t particle) const { return flagged(scope_.particles, particle); }
  [[nodiscard]] bool books_node(std::size_t node) const { return flagged(scope_.nodes, node); }
  [[nodiscard]] bool books_element(std::size_t element) const { return flagged(scope_.elements, element); }
  [[nodiscard]] bool evaluates(std::size_t particle) const { return flagged(scope_.evaluated, particle); }
  [[nodiscard]] const RankScope& ledger_scope() const { return scope_; }

 private:
  static bool flagged(const std::vector<std::uint8_t>* flags, std::size_t k) { return flags == nullptr || (*flags)[k] != 0; }
  RankScope scope_;
};

}  // namespace shard
