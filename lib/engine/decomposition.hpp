// Spatial domain decomposition of a DEM run or of an FEM mesh over MPI ranks
// (docs/parallel.md). For a mesh, nodes take the place of particles and elements that of bonds:
// a rank owns the nodes of its slab and holds every element of an owned node with all its
// nodes, ghosts updated by the same halo exchange; the topology is fixed, so a mesh alone never
// migrates. Debris mass points are held by every rank and owned by the slab that holds them;
// the local mesh then also reaches their contact halo, and the state is gathered and cut again
// when a node of a live element has moved half the margin along the axis. A coupled model
// (particles and nodes, tied) is cut with particles and nodes together; a rank also computes
// completely the nodes its owned tied particles follow and the particles tied to those nodes,
// and every conversion is made on the gathered global model by every rank alike
// (docs/parallel.md, "Coupled models"). What follows describes particles.
//
// The model is cut into slabs with equal particle counts along the axis whose cuts have the
// fewest particles within the halo (for a uniform block, its longest axis). Each rank advances
// a local model: the particles it owns plus ghost copies of every particle that can act on them
// before the next repartition — all bond partners of owned particles, every particle within 8
// R_max + margin of the slab along the axis (the contact reach, 2 R_max, and the cells around
// an owned particle that the kinematic contact time-step bound looks at,
// dem/approach_bound.hpp), and the particles of smallest and largest radius (so that the bound
// and its cells are the global ones on every rank). Ghosts receive their owners' positions and
// velocities after the drift and at the end of every step. When two particles of different
// ranks may have closed one margin along the axis since the last partition (each rank's largest
// displacements toward higher and lower coordinates decide it), the owned states are gathered
// on every rank and the slabs, ghosts and local effects are built again (migration). Nothing
// here is specific to an effect: the local model is an ordinary Model and its effects are built
// by the same factory as a serial run's, told which particles the rank integrates
// (RankScope::evaluated: the others are ghosts, whose forces are never used).
//
// Rank independence: the local model keeps the global particle order, each owned particle has
// all its bond and contact partners with bit-identical states, and the DEM effects sum each
// particle's forces over partners sorted by id; so forces, velocities and positions of owned
// particles are the serial ones bit for bit. Bonds that cross a slab boundary exist on both
// ranks and are broken by both from the same positions. The time step is the global minimum of
// the local stable steps, which equals the serial one (see docs/parallel.md). The ledger is the
// sum over ranks of exact partial sums (core/exact_sum.hpp) over what each rank owns, so it too
// is the serial one bit for bit, without gathering the state.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "core/mpi_context.hpp"
#include "engine/simulation.hpp"

namespace shard {

using EffectFactory = std::function<std::vector<std::unique_ptr<Effect>>(Model&)>;

struct DecompositionOptions {
  // Distance a pair of particles may close before a repartition, m; 0: eight times the
  // largest radius.
  double margin = 0;
  // The global model's forces are those of its state (a restart): the owned particles keep
  // them instead of a fresh evaluation.
  bool forces_current = false;
  // The serial simulation of the global model: its effects that change the whole model
  // (Effect::changes_whole_model: conversion) make those changes on the gathered state, and
  // its effect `fem_contact` says that the local meshes need a spatial halo of elements.
  // Required when the local effects include such an effect.
  Simulation* global_simulation = nullptr;
};

class Decomposition {
 public:
  // `global` holds the full, current state on every rank. Afterwards only gather() updates it.
  Decomposition(const MpiContext& mpi, Model& global, EffectFactory factory, DecompositionOptions options = {});

  // Global minimum over ranks of the local stable time steps (s).
  [[nodiscard]] double stable_dt() const;
  // What set the last stable_dt(), as Simulation::bound_code (the same on every rank).
  [[nodiscard]] int bound_code() const { return bound_code_; }
  // Stable step times dt_safety, or the model's fixed dt; as Simulation::choose_dt.
  [[nodiscard]] double choose_dt() const;
  // Forces of the current state (the first call before stepping).
  void compute_forces();
  // Prescribed velocity components of the owned particles (once before the first step).
  void apply_prescribed_velocities();
  // Migrates if two items of different ranks may have closed one margin, then one
  // velocity-Verlet step.
  void step(double dt);
  // Writes the owned particles' positions, velocities and forces and the broken flags into
  // the global model on root (the other ranks' global copies are left stale), with model
  // time and step.
  void gather();

  // What a rank contributes to the global state: its owned particles, nodes and booked
  // elements (global index; the columns of core/state_columns.hpp), the global
  // indices of its broken bonds, the contact pairs of its owned mass points
  // (Mesh::contact_pair) and of its owned nodes (Mesh::node_contact_pair), and the stable step
  // of its solid.
  struct Snapshot {
    std::vector<std::int64_t> index;
    std::vector<double> state;
    std::vector<std::int64_t> broken;
    std::vector<std::int64_t> node_index;
    std::vector<double> node_state;
    std::vector<std::int64_t> element_index;
    std::vector<double> element_state;
    std::vector<std::int64_t> pair;     // mass-point pairs of owned points: point, element * 6 + face
    std::vector<double> pair_offset;
    std::vector<double> pair_dashpot;   // N, the pairs' dashpot forces
    std::vector<std::int64_t> node_pair;  // node pairs of owned nodes: node, element * 6 + face
    std::vector<double> node_pair_offset;
    double stable_dt = 0;
  };
  // This rank's part of the current state, to be gathered later (the last good state of a run
  // that becomes unstable); gather(snapshot) writes it into the global model on root.
  [[nodiscard]] Snapshot snapshot() const { return pack_owned(); }
  void gather(const Snapshot& snapshot);

  // The ledger of the whole model, on every rank (a collective). Each rank's simulation books
  // its owned particles, the bonds of their first particle and the contact pairs of their
  // lower-index particle (Effect::set_ledger_scope); the exact partial sums and the counters
  // are added over ranks as integers, so every column equals the serial run's, bit for bit.
  [[nodiscard]] Ledger ledger() const;
  // Continues the accumulated energies of a restart (dissipation, boundary work). Called on
  // one rank only: the others' partial sums start at zero, and the sum over ranks is exact.
  void restore(const std::vector<EnergyTerm>& terms, const std::vector<Counter>& counters,
               const ExactSum& boundary_work);

  // Collectives for the instability checks, in global particle order like the serial ones:
  // the lowest global index of a particle with a non-finite position or velocity (-1: none);
  // the lowest global index of the particles of largest m |v|^2; a particle's position and
  // velocity, from its owner.
  [[nodiscard]] std::int64_t first_non_finite() const;
  [[nodiscard]] std::int64_t first_non_finite_node() const;  // the same for the mesh nodes
  [[nodiscard]] std::int64_t fastest() const;
  [[nodiscard]] std::pair<Vec3, Vec3> particle_state(std::int64_t global) const;
  // The same for the mesh nodes.
  [[nodiscard]] std::int64_t fastest_node() const;
  [[nodiscard]] std::pair<Vec3, Vec3> node_state(std::int64_t global) const;

  // Wall time per effect, summed over the local simulations of this rank.
  [[nodiscard]] std::vector<EffectTiming> timings() const;

  [[nodiscard]] const Model& local() const { return *local_; }
  // The same object for the lifetime of the decomposition.
  [[nodiscard]] Model& local_model() { return *local_; }
  [[nodiscard]] std::size_t owned() const { return owned_.size(); }
  [[nodiscard]] std::size_t ghosts() const { return local_->particles.size() - owned_.size(); }
  [[nodiscard]] std::int64_t partitions() const { return partitions_; }
  // Whole-model changes made on the gathered state (each followed by a partition).
  [[nodiscard]] std::int64_t whole_model_changes() const { return whole_model_changes_; }
  // Wall time of this rank in migrations (gather and new partition) and halo exchanges (s).
  [[nodiscard]] double partition_seconds() const { return partition_seconds_; }
  [[nodiscard]] double halo_seconds() const { return halo_seconds_; }
  // Parts of the partition time: the all-gathers of the migrations, and building the local
  // effects with their first force evaluation (every partition, the first one included).
  [[nodiscard]] double migration_gather_seconds() const { return migration_gather_seconds_; }
  [[nodiscard]] double partition_effects_seconds() const { return partition_effects_seconds_; }
  [[nodiscard]] int axis() const { return axis_; }
  // Rank that owns each global particle at the last partition.
  [[nodiscard]] const std::vector<int>& owner() const { return owner_; }

 private:
  [[nodiscard]] int slab_axis(const std::vector<Vec3>& particles, const std::vector<Vec3>& nodes) const;
  [[nodiscard]] std::size_t near_cuts(const std::vector<Vec3>& particles, const std::vector<Vec3>& nodes, int axis,
                                      double halo) const;
  [[nodiscard]] Snapshot pack_owned() const;
  [[nodiscard]] std::vector<EffectTiming> local_timings() const;  // of the local simulations
  void unpack_into_global(const Snapshot& all);  // the concatenation over ranks
  [[nodiscard]] Snapshot collect(const Snapshot& mine, bool all) const;
  // The mesh and the ties of the local model; returns global node -> local node.
  std::vector<Index> partition_mesh(Model& model, const std::vector<std::uint8_t>& complete_node,
                                    const std::vector<Index>& particle_to_local);
  void change_whole_model(double dt);
  void mark_owned(const std::vector<Index>& to_global, const std::vector<int>& owner, std::vector<std::size_t>& owned,
                  std::vector<std::uint8_t>& flag) const;
  void assign_points(const std::vector<Vec3>& position);  // owner_ of the mass points from cut_
  void plan_points();      // owned_, flags and halo lists of the mass points from owner_

  void partition();        // from the global state on every rank
  void migrate();          // all-gather the owned states into the global model, partition again
  void exchange_halo();
  [[nodiscard]] bool needs_migration() const;
  // The watched items' largest displacements along the axis since the partition, toward
  // higher and toward lower coordinates (m, >= 0).
  [[nodiscard]] std::array<double, 2> largest_displacements() const;
  // Whether some pair of items may have closed past the margin, from every rank's
  // displacements (up, down), in rank order.
  [[nodiscard]] bool past_margin(const std::vector<double>& up_down) const;

  const MpiContext& mpi_;
  Model& global_;
  EffectFactory factory_;
  DecompositionOptions options_;
  int axis_ = 0;
  double margin_ = 0, halo_ = 0;
  bool debris_ = false;                       // a mesh whose particles are mass points (slabs of nodes)
  bool coupled_ = false;                      // a mesh and DEM particles (slabs of both, ties)
  bool fem_contact_ = false;                  // FEM bodies meet each other's faces: a spatial halo of elements
  bool changes_whole_model_ = false;          // an effect changes the whole model (conversion)
  double held_stable_dt_ = 0;                 // > 0: the stable step found before this step's whole-model change
  std::int64_t whole_model_changes_ = 0;
  std::vector<std::size_t> watched_;          // local particles whose displacement triggers a migration
  std::vector<std::size_t> watched_nodes_;    // and local nodes (a coupled model with fem_contact)
  std::vector<double> cut_;                   // per rank: where its slab begins on the axis
  double slab_lo_ = 0, slab_hi_ = 0;          // range of this rank's owned items on the axis
  double window_ = 0;                         // mass points within it of the slab are evaluated here
  std::vector<std::uint8_t> evaluated_flag_;  // per local particle: evaluated here (window; complete)
  std::vector<int> owner_;                    // per global particle
  std::vector<Index> local_to_global_;        // per local particle, ascending
  std::vector<Index> bond_to_global_;         // per local bond
  std::vector<std::size_t> owned_;            // local indices of owned particles
  std::vector<std::uint8_t> owned_flag_;      // per local particle: 1 if owned (the ledger scope)
  std::vector<int> node_owner_;               // per global node
  std::vector<Index> node_to_global_;         // per local node, ascending
  std::vector<Index> element_to_global_;      // per local element, ascending
  std::vector<std::size_t> owned_nodes_;      // local indices of owned nodes
  std::vector<std::uint8_t> owned_node_flag_, owned_element_flag_;  // ledger scope of the mesh
  std::vector<std::vector<std::size_t>> send_, receive_;  // halo plan per rank (local indices)
  std::vector<std::vector<std::size_t>> send_nodes_, receive_nodes_;
  std::vector<std::vector<double>> send_buffer_, receive_buffer_;  // halo states per rank
  mutable bool migrate_next_ = false;          // decided by stable_dt() at step migration_known_at_
  mutable int bound_code_ = -1;                // of the last stable_dt()
  mutable std::int64_t migration_known_at_ = -1;
  std::vector<double> partition_position_;    // watched items' axis coordinates at the last partition
  std::unique_ptr<Model> local_;
  std::unique_ptr<Simulation> sim_;
  std::vector<EffectTiming> past_timings_;
  std::int64_t partitions_ = 0;
  double partition_seconds_ = 0, halo_seconds_ = 0;
  double migration_gather_seconds_ = 0, partition_effects_seconds_ = 0;
};

}  // namespace shard
