#include "coupling/coupling_effect.hpp"

#include <algorithm>

#include "coupling/shape.hpp"

namespace shard::coupling {

TieTable tie_table(const Model& model) {
  TieTable t;
  const auto& c = model.coupling;
  t.offset.push_back(0);
  for (std::size_t k = 0; k < c.hybrid_particle.size(); ++k) {
    t.particle.push_back(c.hybrid_particle[k]);
    t.node.push_back(c.hybrid_node[k]);
    t.weight.push_back(1.0);
    t.offset.push_back(static_cast<std::int32_t>(t.node.size()));
  }
  for (const SlavedParticles* set : {&c.support, &c.virtuals})
    for (std::size_t k = 0; k < set->size(); ++k) {
      t.particle.push_back(set->particle[k]);
      auto n = hex8_shape(set->xi[k]);
      const auto& hex = model.mesh.hex8[static_cast<std::size_t>(set->element[k])];
      for (std::size_t a = 0; a < 8; ++a)
        if (n[a] > 1e-14) {  // nodes of the face or edge a point lies on take no share
          t.node.push_back(hex[a]);
          t.weight.push_back(n[a]);
        }
      t.offset.push_back(static_cast<std::int32_t>(t.node.size()));
    }
  return t;
}

void place_tied_particles(Model& model, const TieTable& table, bool positions) {
  auto& p = model.particles;
  const auto& m = model.mesh;
  for (std::size_t s = 0; s < table.particle.size(); ++s) {
    Vec3 x = Vec3::Zero(), v = Vec3::Zero();
    for (auto e = static_cast<std::size_t>(table.offset[s]); e < static_cast<std::size_t>(table.offset[s + 1]); ++e) {
      auto n = static_cast<std::size_t>(table.node[e]);
      x += table.weight[e] * m.node_position[n];
      v += table.weight[e] * m.node_velocity[n];
    }
    auto i = static_cast<std::size_t>(table.particle[s]);
    if (positions) p.position[i] = x;
    p.velocity[i] = v;
  }
}

CouplingEffect::CouplingEffect(Model& model) : model_(model) {
  rebuild(model);
  for (Index i : ties_.particle) file_position_.push_back(model.particles.position[static_cast<std::size_t>(i)]);
  place_tied_particles(model, ties_, true);
}

void CouplingEffect::restore(const std::vector<EnergyTerm>&, const std::vector<Counter>&) {
  for (std::size_t s = 0; s < file_position_.size(); ++s)
    model_.particles.position[static_cast<std::size_t>(ties_.particle[s])] = file_position_[s];
  file_position_ = {};
}

void CouplingEffect::rebuild(const Model& model) {
  ties_ = tie_table(model);
  touched_ = ties_.node;
  std::sort(touched_.begin(), touched_.end());
  touched_.erase(std::unique(touched_.begin(), touched_.end()), touched_.end());
  lumped_.assign(model.mesh.node_count(), 0.0);
  acceleration_.assign(model.mesh.node_count(), Vec3::Zero());
  revision_ = model.coupling.revision;
}

void CouplingEffect::add_forces(Model& model) {
  if (revision_ != model.coupling.revision) rebuild(model);
  file_position_ = {};  // a restart restores before the first force evaluation
  auto& p = model.particles;
  auto& m = model.mesh;
  const auto& t = ties_;
  for (Index n : touched_) {
    lumped_[static_cast<std::size_t>(n)] = 0;
  }
  // Bond forces of the tied particles and their masses go to the nodes.
  for (std::size_t s = 0; s < t.particle.size(); ++s) {
    auto i = static_cast<std::size_t>(t.particle[s]);
    for (auto e = static_cast<std::size_t>(t.offset[s]); e < static_cast<std::size_t>(t.offset[s + 1]); ++e) {
      auto n = static_cast<std::size_t>(t.node[e]);
      m.node_force[n] += t.weight[e] * p.force[i];
      lumped_[n] += t.weight[e] * p.mass[i];
    }
  }
  // a = f / (m + lumped); the integrator divides the node force by m alone.
  for (Index node : touched_) {
    auto n = static_cast<std::size_t>(node);
    double total = m.node_mass[n] + lumped_[n];
    acceleration_[n] = m.node_force[n] / total;
    m.node_force[n] = m.node_mass[n] * acceleration_[n];
  }
  for (std::size_t s = 0; s < t.particle.size(); ++s) {
    Vec3 a = Vec3::Zero();
    for (auto e = static_cast<std::size_t>(t.offset[s]); e < static_cast<std::size_t>(t.offset[s + 1]); ++e)
      a += t.weight[e] * acceleration_[static_cast<std::size_t>(t.node[e])];
    auto i = static_cast<std::size_t>(t.particle[s]);
    p.force[i] = p.mass[i] * a;
  }
}

bool CouplingEffect::after_step(Model& model, double) {
  if (revision_ != model.coupling.revision) rebuild(model);
  place_tied_particles(model, ties_, false);
  return false;
}

void CouplingEffect::report(const Model& model, std::vector<EnergyTerm>&, std::vector<Counter>& counters) const {
  // The tied particles this process books (all of them in a serial run).
  const auto& c = model.coupling;
  auto booked = [this](const std::vector<Index>& particles) {
    return static_cast<double>(std::count_if(particles.begin(), particles.end(),
                                             [this](Index i) { return books(static_cast<std::size_t>(i)); }));
  };
  counters.push_back({"hybrid_points", booked(c.hybrid_particle)});
  counters.push_back({"support_particles", booked(c.support.particle)});
  counters.push_back({"virtual_particles", booked(c.virtuals.particle)});
}

}  // namespace shard::coupling

namespace shard::coupling {

bool needs_coupling(const Model& model) {
  const auto& c = model.coupling;
  return !c.hybrid_particle.empty() || c.support.size() > 0 || c.virtuals.size() > 0 ||
         std::any_of(c.interfaces.begin(), c.interfaces.end(), [](const auto& i) { return i.conversion; });
}

}  // namespace shard::coupling
