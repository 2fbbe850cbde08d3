// The table of state columns (core/state_columns.hpp): what a gather packs and a rollback
// restores is every column of the model's evolving state, item by item.
#include <gtest/gtest.h>

#include "core/state_columns.hpp"

using namespace shard;

namespace {

// Two particles, two nodes and one element, every evolving value distinct.
Model small_model(bool stiffness_hourglass) {
  Model m;
  m.particles.resize(2);
  m.mesh.resize_nodes(2);
  m.mesh.resize_elements(1);
  if (stiffness_hourglass) {
    m.mesh.hourglass_force.assign(1, {});
    m.mesh.hourglass_energy.assign(1, 0.0);
  }
  double v = 1;
  for (std::size_t i = 0; i < 2; ++i) {
    m.particles.position[i] = Vec3(v, v + 1, v + 2);
    m.particles.velocity[i] = Vec3(v + 3, v + 4, v + 5);
    m.particles.force[i] = Vec3(v + 6, v + 7, v + 8);
    m.mesh.node_position[i] = Vec3(v + 9, v + 10, v + 11);
    m.mesh.node_velocity[i] = Vec3(v + 12, v + 13, v + 14);
    m.mesh.node_force[i] = Vec3(v + 15, v + 16, v + 17);
    v += 20;
  }
  m.mesh.eroded[0] = 1;
  m.mesh.plastic_strain[0] = 0.25;
  m.mesh.damage[0] = 0.5;
  m.mesh.stress[0] = {1, 2, 3, 4, 5, 6};
  m.mesh.internal_energy[0] = 7;
  if (stiffness_hourglass) {
    for (std::size_t k = 0; k < 12; ++k) m.mesh.hourglass_force[0][k] = 10.0 + static_cast<double>(k);
    m.mesh.hourglass_energy[0] = 8;
  }
  return m;
}

}  // namespace

TEST(StateColumns, WidthsAreThoseOfTheModelsColumns) {
  // position, velocity, force; stress 6 and hourglass force 12 with five scalars.
  EXPECT_EQ(state_width(Entity::particle), 9u);
  EXPECT_EQ(state_width(Entity::node), 9u);
  EXPECT_EQ(state_width(Entity::element), 23u);
}

TEST(StateColumns, PackThenUnpackCarriesEveryColumnToAnotherModel) {
  const Model from = small_model(true);
  Model to = small_model(true);
  to.mesh.stress[0] = {};
  to.mesh.hourglass_force[0] = {};
  to.particles.position[1] = Vec3::Zero();
  std::vector<double> packed;
  pack_state(from, Entity::particle, 1, packed);
  pack_state(from, Entity::element, 0, packed);
  unpack_state(to, Entity::particle, 1, packed.data());
  unpack_state(to, Entity::element, 0, packed.data() + state_width(Entity::particle));
  EXPECT_EQ(to.particles.position[1], from.particles.position[1]);
  EXPECT_EQ(to.particles.force[1], from.particles.force[1]);
  EXPECT_EQ(to.mesh.stress[0], from.mesh.stress[0]);
  EXPECT_EQ(to.mesh.hourglass_force[0], from.mesh.hourglass_force[0]);
  EXPECT_EQ(to.mesh.hourglass_energy[0], 8.0);
}

TEST(StateColumns, AnAbsentOptionalColumnPacksAsZerosAndIsNotWritten) {
  const Model viscous = small_model(false);
  std::vector<double> packed;
  pack_state(viscous, Entity::element, 0, packed);
  ASSERT_EQ(packed.size(), 23u);
  EXPECT_EQ(packed[10], 0.0);  // the first hourglass force component, after eroded..internal_energy
  Model to = small_model(false);
  unpack_state(to, Entity::element, 0, packed.data());
  EXPECT_TRUE(to.mesh.hourglass_force.empty());
}

TEST(StateColumns, ACopyRestoresEveryEvolvingValue) {
  Model m = small_model(true);
  m.bonds.resize(1);
  m.mesh.contact_pair = {{1, 5}};
  m.mesh.contact_offset = {1e-6};
  m.mesh.contact_dashpot = {2.0};
  m.mesh.stable_dt = 1e-9;
  const Model before = m;
  const StateCopy copy = copy_state(m);
  Model changed = small_model(true);
  std::swap(changed.particles.position[0], changed.particles.position[1]);
  changed.particles.velocity[0] *= 2;
  changed.particles.force[1] *= 2;
  changed.mesh.node_position[1] *= 2;
  changed.mesh.node_force[0] *= 2;
  changed.mesh.eroded[0] = 0;
  changed.mesh.plastic_strain[0] = 0.5;
  changed.mesh.stress[0][3] = -1;
  changed.mesh.hourglass_force[0][11] = -1;
  changed.bonds.resize(1);
  changed.bonds.broken[0] = 1;
  changed.mesh.contact_pair.clear();
  m = changed;
  restore_state(m, copy);
  EXPECT_EQ(m.particles.position, before.particles.position);
  EXPECT_EQ(m.particles.velocity, before.particles.velocity);
  EXPECT_EQ(m.particles.force, before.particles.force);
  EXPECT_EQ(m.mesh.node_position, before.mesh.node_position);
  EXPECT_EQ(m.mesh.node_force, before.mesh.node_force);
  EXPECT_EQ(m.mesh.eroded, before.mesh.eroded);
  EXPECT_EQ(m.mesh.plastic_strain, before.mesh.plastic_strain);
  EXPECT_EQ(m.mesh.stress, before.mesh.stress);
  EXPECT_EQ(m.mesh.hourglass_force, before.mesh.hourglass_force);
  EXPECT_EQ(m.bonds.broken, before.bonds.broken);
  EXPECT_EQ(m.mesh.contact_pair, before.mesh.contact_pair);
  EXPECT_EQ(m.mesh.stable_dt, before.mesh.stable_dt);
}
