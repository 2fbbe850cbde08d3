#include "fragments/components.hpp"

#include <algorithm>
#include <numeric>

namespace shard::fragments {

DisjointSets::DisjointSets(std::size_t n) : parent_(n), set_size_(n, 1) {
  std::iota(parent_.begin(), parent_.end(), Index{0});
}

Index DisjointSets::find(Index x) {
  while (parent_[x] != x) {
    parent_[x] = parent_[parent_[x]];
    x = parent_[x];
  }
  return x;
}

bool DisjointSets::unite(Index a, Index b) {
  Index ra = find(a);
  Index rb = find(b);
  if (ra == rb) return false;
  if (set_size_[ra] < set_size_[rb]) std::swap(ra, rb);
  parent_[rb] = ra;
  set_size_[ra] += set_size_[rb];
  return true;
}

bool moves_mesh(const std::vector<std::string>& effects) {
  return std::find(effects.begin(), effects.end(), "fem_elastic") != effects.end();
}

bool intact_element(const Model& model, std::size_t element) {
  const auto& converted = model.coupling.converted;
  return model.mesh.eroded[element] == 0 && (element >= converted.size() || converted[element] == 0);
}

Labels label_components(const Model& model, bool mesh_members) {
  const std::size_t n = model.particles.size(), nodes = mesh_members ? model.mesh.node_count() : 0;
  DisjointSets sets(n + nodes);
  const auto node = [n](Index k) { return static_cast<Index>(n) + k; };
  const Bonds& bonds = model.bonds;
  for (std::size_t b = 0; b < bonds.size(); ++b)
    if (bonds.broken[b] == 0) sets.unite(bonds.i[b], bonds.j[b]);
  const Mesh& mesh = model.mesh;
  const std::size_t elements = mesh_members ? mesh.element_count() : 0;
  for (std::size_t e = 0; e < elements; ++e)
    if (intact_element(model, e))
      for (std::size_t a = 1; a < 8; ++a) sets.unite(node(mesh.hex8[e][0]), node(mesh.hex8[e][a]));
  const Coupling& c = model.coupling;
  const std::size_t hybrids = mesh_members ? c.hybrid_particle.size() : 0;
  for (std::size_t k = 0; k < hybrids; ++k) sets.unite(c.hybrid_particle[k], node(c.hybrid_node[k]));
  for (const SlavedParticles* slaved : {&c.support, &c.virtuals})
    for (std::size_t k = 0; mesh_members && k < slaved->size(); ++k) {
      const auto e = static_cast<std::size_t>(slaved->element[k]);
      if (intact_element(model, e)) sets.unite(slaved->particle[k], node(mesh.hex8[e][0]));
    }

  // One pass in member order numbers the roots as they are first met; a node without mass (its
  // mass moved to particles by a hybrid pair or a conversion) joins its component's label but
  // starts none: a component of such nodes alone is no fragment (label -1).
  Labels labels;
  labels.particle_fragment.assign(n, -1);
  labels.node_fragment.assign(model.mesh.node_count(), -1);
  std::vector<Index> root_label(n + nodes, -1);
  const auto massless = [&](std::size_t v) { return v >= n && !(mesh.node_mass[v - n] > 0); };
  for (std::size_t v = 0; v < n + nodes; ++v) {
    if (massless(v)) continue;
    Index root = sets.find(static_cast<Index>(v));
    if (root_label[root] < 0) root_label[root] = static_cast<Index>(labels.count++);
    (v < n ? labels.particle_fragment[v] : labels.node_fragment[v - n]) = root_label[root];
  }
  for (std::size_t v = n; v < n + nodes; ++v)
    if (massless(v)) labels.node_fragment[v - n] = root_label[sets.find(static_cast<Index>(v))];
  return labels;
}

}  // namespace shard::fragments
