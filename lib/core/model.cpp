#include "core/model.hpp"

#include <algorithm>

namespace shard {

void Particles::resize(std::size_t n) {
  id.resize(n);
  position.resize(n, Vec3::Zero());
  velocity.resize(n, Vec3::Zero());
  force.resize(n, Vec3::Zero());
  radius.resize(n);
  mass.resize(n);
  volume.resize(n);
  material.resize(n);
  body.resize(n);
}

void Bonds::resize(std::size_t n) {
  i.resize(n);
  j.resize(n);
  rest_length.resize(n);
  stiffness.resize(n);
  broken.resize(n);
}

void Mesh::resize_nodes(std::size_t n) {
  node_id.resize(n);
  node_position.resize(n, Vec3::Zero());
  node_velocity.resize(n, Vec3::Zero());
  node_force.resize(n, Vec3::Zero());
  node_mass.resize(n);
}

void Mesh::resize_elements(std::size_t n) {
  hex8.resize(n);
  element_material.resize(n);
  element_body.resize(n);
  eroded.resize(n);
  plastic_strain.resize(n);
  damage.resize(n);
  stress.resize(n, std::array<double, 6>{});
  internal_energy.resize(n);
}

void Mesh::sort_node_contact_pairs() {
  std::vector<std::size_t> order(node_contact_pair.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return node_contact_pair[a] < node_contact_pair[b]; });
  std::vector<std::array<std::int64_t, 2>> pairs(order.size());
  std::vector<double> offsets(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    pairs[k] = node_contact_pair[order[k]];
    offsets[k] = node_contact_offset[order[k]];
  }
  node_contact_pair = std::move(pairs);
  node_contact_offset = std::move(offsets);
}

double Mesh::take_element_energy(std::size_t e) {
  double energy = internal_energy[e];
  internal_energy[e] = 0;
  stress[e].fill(0.0);
  if (e < hourglass_energy.size()) {
    energy += hourglass_energy[e];
    hourglass_energy[e] = 0;
    hourglass_force[e].fill(0.0);
  }
  return energy;
}

void MassPoints::resize(std::size_t n) {
  position.resize(n, Vec3::Zero());
  velocity.resize(n, Vec3::Zero());
  mass.resize(n);
  radius.resize(n);
  fragment.resize(n);
}

}  // namespace shard
