// The evolving state of a model as one table (docs/architecture.md, "State columns"): every
// per-item column of particles, nodes and elements that a run changes, with its width in
// doubles. A decomposed run packs the columns of its owned items
// for a gather or a migration from this table (engine/decomposition.cpp), and a run that
// becomes unstable goes back to a copy made from it (engine/runner.cpp), serial or not, so what
// is gathered and what is rolled back cannot disagree. A column added to the model's state is
// added here once.
//
// Not columns of the table: what a run never changes (ids, masses, radii, connectivity), the
// bonds' broken flags (one byte per bond, gathered as the indices of the broken ones) and the
// mass-point contact pairs (a list of variable length); StateCopy carries both beside it.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/model.hpp"

namespace shard {

enum class Entity { particle, node, element };

struct StateColumn {
  std::string_view name;  // the model file's dataset (DESIGN.md §4.2), without its group
  Entity entity;
  std::size_t width;  // doubles per item
  // The item's values, and the inverse. An optional column the model does not hold (the
  // stiffness-form hourglass state under the viscous form) reads as zeros and is not written.
  void (*read)(const Model&, std::size_t item, double* out);
  void (*write)(Model&, std::size_t item, const double* in);
};

// Particles: position, velocity, force; nodes: node_position, node_velocity, node_force;
// elements: eroded, plastic_strain, damage, stress, internal_energy, hourglass_force,
// hourglass_energy. Every column is gathered and rolled back, the forces too: they are those
// the state's step ended with, which a migration continues from and a last good state is
// written with (evaluating them again would advance the FEM element state by the increment
// from the failed state).
const std::vector<StateColumn>& state_columns();

// Items of an entity in the model.
std::size_t item_count(const Model& model, Entity entity);
// Doubles per item over the entity's columns.
std::size_t state_width(Entity entity);
// Appends the entity's column values of `item`, in table order; unpack_state reads them back.
void pack_state(const Model& model, Entity entity, std::size_t item, std::vector<double>& out);
void unpack_state(Model& model, Entity entity, std::size_t item, const double* in);

// The rolled-back state of a whole model: the table's columns of every item, the bonds'
// broken flags, the mass-point and node contact pairs and the solid's stable step.
struct StateCopy {
  std::array<std::vector<double>, 3> columns;  // per Entity, item-major
  std::vector<std::uint8_t> broken;
  std::vector<std::array<std::int64_t, 2>> contact_pair;
  std::vector<double> contact_offset, contact_dashpot;
  std::vector<std::array<std::int64_t, 2>> node_contact_pair;
  std::vector<double> node_contact_offset;
  double stable_dt = 0;
};
StateCopy copy_state(const Model& model);
// Writes the copy back; the model must have the items it had when copied.
void restore_state(Model& model, const StateCopy& copy);

}  // namespace shard
