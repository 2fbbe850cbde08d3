// Effect `conversion`: on-the-fly FEM -> DEM conversion (seed §2, eq. 1; docs/coupling.md).
//
// After a step, every element of an interface's FEM body inside its conversion region whose
// strain has reached the material's conversion_strain is replaced by bonded particles:
//  - criterion: the largest absolute principal Green–Lagrange strain at the centroid
//    (against the reference configuration, /coupling/node_reference), or the element's
//    effective plastic strain, reaches conversion_strain;
//  - seeding: k^3 particles (k = conversion_seeds) at the cell centres of a k x k x k grid in
//    natural coordinates, uniform volumes V0 / k^3 and masses m_e / k^3 (m_e = rho V0 the
//    element's mass, taken off its nodes' lumped shares m_e / 8); virtual particles already
//    embedded in the element become real ones;
//  - velocities interpolated from the nodes, v_p = sum_a N_a(xi_p) v_a, with the uniform
//    correction that makes the particles' momentum equal what the nodes gave up (zero up to
//    round-off for the symmetric grid, sum_p N_a(xi_p) = k^3 / 8);
//  - bonds to every particle within 1.5 sub-spacings (sc nearest and next-nearest neighbours)
//    with rest lengths r0 = r / (1 + eps_vol / 3) (seed eq. 1), eps_vol = V / V0 - 1, and the
//    sc stiffness k_b = rho c_L^2 s0 / 3 of the sub-spacing s0 = V0^(1/3) / k;
//  - ties to the remaining FEM through the interface's variant (c): virtual particles at the
//    sub-grid sites of the live neighbouring elements within bond range, bonded to the new
//    particles.
// Elements of a variant (a) or (b) interface convert into the node lattice of their DEM body
// instead (k = element size / particle spacing, 1 for (a)): (k+1)^3 sites at
// xi_i = -1 + 2i/k with tributary masses (m_e / k^3 / 8 per sub-cube corner), bonds per
// sub-cube (edges k_b / 4, face diagonals k_b / 2, pre-stretched by eq. 1), a site that is
// already a particle (a neighbour's or the DEM body's) taking the extra mass; sites on a node
// of a live element become hybrid points with that node, sites on a face or edge of a live
// element support particles of it.
// Mass and momentum are conserved exactly; the mismatch in kinetic plus stored energy (the
// interpolated velocity field holds less kinetic energy than the lumped nodes, the new bonds
// another strain energy than the element) is booked as `conversion_energy` (dissipated).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "engine/effect.hpp"

namespace shard::coupling {

class ConversionEffect final : public Effect {
 public:
  explicit ConversionEffect(Model& model);

  [[nodiscard]] std::string_view name() const override { return "conversion"; }
  void add_forces(Model&) override {}
  bool after_step(Model& model, double dt) override;
  // A conversion appends particles, bonds and ties anywhere in the model.
  [[nodiscard]] bool changes_whole_model() const override { return true; }
  [[nodiscard]] bool change_due(const Model& model) const override { return !due_elements(model).empty(); }
  // The elements whose strain has reached their conversion strain, ascending.
  [[nodiscard]] std::vector<std::size_t> due_elements(const Model& model) const;
  void report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const override;
  void restore(const std::vector<EnergyTerm>& terms, const std::vector<Counter>& counters) override;

  // The strain measure of the criterion for element e (dimensionless).
  [[nodiscard]] double element_strain(const Model& model, std::size_t e) const;
  // Converts the listed elements now (all of them in one go), as after_step does.
  void convert(Model& model, const std::vector<std::size_t>& elements);

  [[nodiscard]] std::int64_t converted() const { return converted_; }
  [[nodiscard]] double energy() const { return energy_.value(); }

 private:
  std::vector<std::int32_t> interface_;  // per element: the interface allowing its conversion, -1 none
  std::vector<double> threshold_;        // per element: conversion strain (+inf: never)
  std::vector<double> reference_volume_; // per element, m^3
  struct NodeLattice;
  void seed_node_lattice(Model& model, std::size_t e, NodeLattice& lattice, Index& next_id);
  void tie_node_lattice(Model& model, const std::vector<std::size_t>& elements, NodeLattice& lattice);
  // Ends a conversion: the coupling sets have changed, every tied particle goes on the mesh.
  static void tie_particles(Model& model);

  std::vector<std::int32_t> live_;       // per node: live (not eroded, not converted) elements
  ExactSum energy_;                      // conversion_energy, J
  std::int64_t converted_ = 0;
};

// `effects: auto` inference: an interface allows conversion and its FEM material has a
// conversion_strain.
bool needs_conversion(const Model& model);

// Particles per element edge of a converted element of a variant (a) or (b) interface: the
// FEM element size over the DEM body's spacing (1 for (a)), so that the converted node
// lattice continues the DEM body's.
int node_lattice_seeds(const Model& model, const CouplingInterface& ifc);

}  // namespace shard::coupling
