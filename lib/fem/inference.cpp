#include "fem/inference.hpp"

namespace shard::fem {

namespace {

template <class Pred> bool any_element_material(const Model& model, Pred pred) {
  std::vector<bool> seen(model.materials.size(), false);
  for (std::size_t e = 0; e < model.mesh.element_count(); ++e)
    if (!model.mesh.eroded[e]) seen[static_cast<std::size_t>(model.mesh.element_material[e])] = true;
  for (std::size_t m = 0; m < seen.size(); ++m)
    if (seen[m] && pred(model.materials[m])) return true;
  return false;
}

bool has_masspoints(const Model& model) {
  for (auto b : model.particles.body)
    if (model.bodies[static_cast<std::size_t>(b)].method == Method::masspoints) return true;
  return false;
}

bool has_dem_particles(const Model& model) {
  for (auto b : model.particles.body)
    if (model.bodies[static_cast<std::size_t>(b)].method == Method::dem) return true;
  return false;
}

}  // namespace

bool needs_fem(const Model& model) {
  for (auto eroded : model.mesh.eroded)
    if (!eroded) return true;
  return false;
}

bool needs_plasticity(const Model& model) {
  return any_element_material(model, [](const Material& m) { return m.johnson_cook.has_value(); });
}

bool needs_eos(const Model& model) {
  return any_element_material(model, [](const Material& m) { return m.mie_gruneisen.has_value(); });
}

bool needs_artificial_viscosity(const Model& model) {
  if (!needs_fem(model)) return false;
  if (needs_plasticity(model) || needs_eos(model) || has_masspoints(model)) return true;
  for (const auto& b : model.bodies)
    if (b.method == Method::fem && b.velocity.norm() > 0) return true;
  return false;
}

bool needs_erosion(const Model& model) {
  if (!needs_fem(model)) return false;
  return has_masspoints(model) ||
         any_element_material(model, [](const Material& m) { return m.erosion_strain.has_value(); });
}

bool needs_masspoint_contact(const Model& model) {
  return needs_fem(model) && (has_masspoints(model) || has_dem_particles(model));
}

bool needs_fem_contact(const Model& model) {
  const auto& mesh = model.mesh;
  std::int32_t first = -1;
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    if (mesh.eroded[e]) continue;
    if (first < 0)
      first = mesh.element_body[e];
    else if (mesh.element_body[e] != first)
      return true;
  }
  return false;
}

}  // namespace shard::fem
