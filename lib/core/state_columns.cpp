#include "core/state_columns.hpp"

#include <algorithm>

namespace shard {

namespace {

void read_vec(const Vec3& v, double* out) { std::copy(v.data(), v.data() + 3, out); }
void write_vec(Vec3& v, const double* in) { v = Vec3(in[0], in[1], in[2]); }

// A per-item array of N doubles that the model may not hold (empty).
template <std::size_t N>
void read_optional(const std::vector<std::array<double, N>>& column, std::size_t item, double* out) {
  if (item < column.size())
    std::copy(column[item].begin(), column[item].end(), out);
  else
    std::fill(out, out + N, 0.0);
}
void read_optional(const std::vector<double>& column, std::size_t item, double* out) {
  *out = item < column.size() ? column[item] : 0.0;
}

}  // namespace

const std::vector<StateColumn>& state_columns() {
  static const std::vector<StateColumn> table = {
      {"position", Entity::particle, 3,
       [](const Model& m, std::size_t i, double* o) { read_vec(m.particles.position[i], o); },
       [](Model& m, std::size_t i, const double* v) { write_vec(m.particles.position[i], v); }},
      {"velocity", Entity::particle, 3,
       [](const Model& m, std::size_t i, double* o) { read_vec(m.particles.velocity[i], o); },
       [](Model& m, std::size_t i, const double* v) { write_vec(m.particles.velocity[i], v); }},
      {"force", Entity::particle, 3,
       [](const Model& m, std::size_t i, double* o) { read_vec(m.particles.force[i], o); },
       [](Model& m, std::size_t i, const double* v) { write_vec(m.particles.force[i], v); }},
      {"node_position", Entity::node, 3,
       [](const Model& m, std::size_t a, double* o) { read_vec(m.mesh.node_position[a], o); },
       [](Model& m, std::size_t a, const double* v) { write_vec(m.mesh.node_position[a], v); }},
      {"node_velocity", Entity::node, 3,
       [](const Model& m, std::size_t a, double* o) { read_vec(m.mesh.node_velocity[a], o); },
       [](Model& m, std::size_t a, const double* v) { write_vec(m.mesh.node_velocity[a], v); }},
      {"node_force", Entity::node, 3,
       [](const Model& m, std::size_t a, double* o) { read_vec(m.mesh.node_force[a], o); },
       [](Model& m, std::size_t a, const double* v) { write_vec(m.mesh.node_force[a], v); }},
      {"eroded", Entity::element, 1, [](const Model& m, std::size_t e, double* o) { *o = m.mesh.eroded[e]; },
       [](Model& m, std::size_t e, const double* v) { m.mesh.eroded[e] = static_cast<std::uint8_t>(*v); }},
      {"plastic_strain", Entity::element, 1,
       [](const Model& m, std::size_t e, double* o) { *o = m.mesh.plastic_strain[e]; },
       [](Model& m, std::size_t e, const double* v) { m.mesh.plastic_strain[e] = *v; }},
      {"damage", Entity::element, 1, [](const Model& m, std::size_t e, double* o) { *o = m.mesh.damage[e]; },
       [](Model& m, std::size_t e, const double* v) { m.mesh.damage[e] = *v; }},
      {"stress", Entity::element, 6,
       [](const Model& m, std::size_t e, double* o) { std::copy(m.mesh.stress[e].begin(), m.mesh.stress[e].end(), o); },
       [](Model& m, std::size_t e, const double* v) { std::copy(v, v + 6, m.mesh.stress[e].begin()); }},
      {"internal_energy", Entity::element, 1,
       [](const Model& m, std::size_t e, double* o) { *o = m.mesh.internal_energy[e]; },
       [](Model& m, std::size_t e, const double* v) { m.mesh.internal_energy[e] = *v; }},
      {"hourglass_force", Entity::element, 12,
       [](const Model& m, std::size_t e, double* o) { read_optional(m.mesh.hourglass_force, e, o); },
       [](Model& m, std::size_t e, const double* v) {
         if (e < m.mesh.hourglass_force.size()) std::copy(v, v + 12, m.mesh.hourglass_force[e].begin());
       }},
      {"hourglass_energy", Entity::element, 1,
       [](const Model& m, std::size_t e, double* o) { read_optional(m.mesh.hourglass_energy, e, o); },
       [](Model& m, std::size_t e, const double* v) {
         if (e < m.mesh.hourglass_energy.size()) m.mesh.hourglass_energy[e] = *v;
       }},
  };
  return table;
}

std::size_t item_count(const Model& model, Entity entity) {
  switch (entity) {
    case Entity::particle:
      return model.particles.size();
    case Entity::node:
      return model.mesh.node_count();
    case Entity::element:
      return model.mesh.element_count();
  }
  return 0;
}

std::size_t state_width(Entity entity) {
  std::size_t width = 0;
  for (const auto& c : state_columns())
    if (c.entity == entity) width += c.width;
  return width;
}

void pack_state(const Model& model, Entity entity, std::size_t item, std::vector<double>& out) {
  for (const auto& c : state_columns()) {
    if (c.entity != entity) continue;
    out.resize(out.size() + c.width);
    c.read(model, item, out.data() + out.size() - c.width);
  }
}

void unpack_state(Model& model, Entity entity, std::size_t item, const double* in) {
  for (const auto& c : state_columns()) {
    if (c.entity != entity) continue;
    c.write(model, item, in);
    in += c.width;
  }
}

namespace {
constexpr std::array<Entity, 3> entities = {Entity::particle, Entity::node, Entity::element};
}

StateCopy copy_state(const Model& model) {
  StateCopy copy;
  for (Entity entity : entities) {
    auto& out = copy.columns[static_cast<std::size_t>(entity)];
    const std::size_t n = item_count(model, entity);
    out.reserve(n * state_width(entity));
    for (std::size_t k = 0; k < n; ++k) pack_state(model, entity, k, out);
  }
  copy.broken = model.bonds.broken;
  copy.contact_pair = model.mesh.contact_pair;
  copy.contact_offset = model.mesh.contact_offset;
  copy.contact_dashpot = model.mesh.contact_dashpot;
  copy.node_contact_pair = model.mesh.node_contact_pair;
  copy.node_contact_offset = model.mesh.node_contact_offset;
  copy.stable_dt = model.mesh.stable_dt;
  return copy;
}

void restore_state(Model& model, const StateCopy& copy) {
  for (Entity entity : entities) {
    const auto& in = copy.columns[static_cast<std::size_t>(entity)];
    const std::size_t width = state_width(entity);
    for (std::size_t k = 0; k < item_count(model, entity); ++k) unpack_state(model, entity, k, in.data() + k * width);
  }
  model.bonds.broken = copy.broken;
  model.mesh.contact_pair = copy.contact_pair;
  model.mesh.contact_offset = copy.contact_offset;
  model.mesh.contact_dashpot = copy.contact_dashpot;
  model.mesh.node_contact_pair = copy.node_contact_pair;
  model.mesh.node_contact_offset = copy.node_contact_offset;
  model.mesh.stable_dt = copy.stable_dt;
}

}  // namespace shard
