// A DEM sphere that no coupling interface ties to the FEM, dropped onto an FEM plate in the
// coupled solver: its particles meet the plate's exterior faces (masspoint_contact) instead of
// passing through them. Nothing else acts (no boundary condition), so the total momentum of
// sphere and plate is conserved to round-off; with the elastic contact (run.masspoint_damping
// 0) the sphere rebounds, with the default inelastic one it keeps a fraction of its speed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <tuple>

#include "engine/registry.hpp"
#include "engine/simulation.hpp"
#include "geometry/discretize.hpp"
#include "io/scene.hpp"

namespace shard {
namespace {

// A 1 mm aluminium sphere of 0.1 mm DEM spacing, 0.05 mm above a 4 x 4 x 1 mm aluminium plate
// of 0.25 mm elements, at 20 m/s (elastic: the contact pressure of a particle is far below
// the yield stress, so the plate's plasticity stays out).
const char* scene = R"(version: 1
name: dem_sphere_on_fem_plate
materials:
  al: {library: Al6061-T6}
bodies:
  - name: sphere
    method: dem
    material: al
    shape: {type: sphere, center: [0, 0, 0.55 mm], radius: 0.5 mm}
    spacing: 0.1 mm
    velocity: [0, 0, -20 m/s]
  - name: plate
    method: fem
    material: al
    shape: {type: box, min: [-2 mm, -2 mm, -1 mm], max: [2 mm, 2 mm, 0]}
    spacing: 0.25 mm
effects: auto
run: {t_end: 0.3 us, masspoint_damping: DAMPING}
)";

struct Drop {
  double sphere_momentum_before = 0, sphere_momentum_after = 0;  // N s, along z
  double lowest = 0;                                             // m, lowest particle centre
  double momentum_error = 0;                                     // |p1 - p0| / sum |m v|
  double ledger_error = 0;                                       // worst |E - E0| / E0
};

Drop drop(const std::string& damping, double t_end) {
  std::string text = scene;
  text.replace(text.find("DAMPING"), 7, damping);
  auto parsed = io::parse_scene_text(text, "dem_sphere_on_fem_plate.yaml");
  Model model = geometry::discretize(parsed, materials::load_library(materials::default_library_path()));
  const auto names = select_effects(model);
  EXPECT_NE(std::find(names.begin(), names.end(), "masspoint_contact"), names.end());
  Simulation sim(model, create_effects(model, names));
  sim.compute_forces();
  auto momentum = [&](bool with_plate) {
    Vec3 p = Vec3::Zero();
    double scale = 0;
    for (std::size_t i = 0; i < model.particles.size(); ++i) {
      p += model.particles.mass[i] * model.particles.velocity[i];
      scale += model.particles.mass[i] * model.particles.velocity[i].norm();
    }
    if (with_plate)
      for (std::size_t n = 0; n < model.mesh.node_count(); ++n) {
        p += model.mesh.node_mass[n] * model.mesh.node_velocity[n];
        scale += model.mesh.node_mass[n] * model.mesh.node_velocity[n].norm();
      }
    return std::make_pair(p, scale);
  };
  Drop d;
  const auto [p0, scale0] = momentum(true);
  d.sphere_momentum_before = momentum(false).first[2];
  const double e0 = sim.ledger().total();
  d.lowest = 1;
  while (model.time < t_end) {
    sim.step(sim.choose_dt());
    d.ledger_error = std::max(d.ledger_error, std::abs(sim.ledger().total() - e0) / e0);
    for (const Vec3& x : model.particles.position) d.lowest = std::min(d.lowest, x[2]);
  }
  d.sphere_momentum_after = momentum(false).first[2];
  d.momentum_error = (momentum(true).first - p0).norm() / scale0;
  return d;
}

TEST(CoupledFaceContact, AFreeDemSphereBouncesOffAnFemPlate) {
  // 0.05 mm gap at 20 m/s: contact from 2.5 us; 10 us covers it and the rebound.
  const Drop elastic = drop("0", 10e-6), inelastic = drop("1", 10e-6);
  std::printf("elastic: sphere p_z %.4g -> %.4g N s, lowest centre %.4f mm, |dp| %.2g, ledger %.3g; "
              "inelastic: -> %.4g N s, ledger %.3g\n",
              elastic.sphere_momentum_before, elastic.sphere_momentum_after, elastic.lowest * 1e3,
              elastic.momentum_error, elastic.ledger_error, inelastic.sphere_momentum_after, inelastic.ledger_error);
  // The particles stay in front of the plate (radius 0.05 mm): none passes its face z = 0.
  EXPECT_GT(elastic.lowest, 0.0);
  EXPECT_GT(inelastic.lowest, 0.0);
  // The elastic sphere turns round; the inelastic one keeps less of its momentum (measured 0.640
  // and 0.630 of the incoming: the sphere's own bonds give most of the rebound).
  EXPECT_GT(elastic.sphere_momentum_after, 0.0);
  EXPECT_LT(inelastic.sphere_momentum_after, elastic.sphere_momentum_after);
  // Contact forces are equal and opposite: momentum to round-off.
  EXPECT_LT(elastic.momentum_error, 1e-12);
  EXPECT_LT(inelastic.momentum_error, 1e-12);
  // The ledger closes within 1 % (the bound of the other coupled cases).
  EXPECT_LT(elastic.ledger_error, 0.01);
  EXPECT_LT(inelastic.ledger_error, 0.01);
}

// An FEM lid dropped at 20 m/s onto the DEM layer of a coupled block (the layer tied to the
// FEM block under it by a variant (c) interface): the layer's particles meet the lid's faces,
// as a free body's would, while they do not meet the faces of the block they are tied to
// (which they touch all along the interface).
const char* coupled_scene = R"(version: 1
name: fem_lid_on_coupled_layer
materials:
  al: {library: Al6061-T6}
bodies:
  - name: block
    method: fem
    material: al
    shape: {type: box, min: [-1 mm, -1 mm, -0.6 mm], max: [1 mm, 1 mm, 0]}
    spacing: 0.2 mm
  - name: layer
    method: dem
    material: al
    lattice: sc
    shape: {type: box, min: [-1 mm, -1 mm, 0], max: [1 mm, 1 mm, 0.3 mm]}
    spacing: 0.1 mm
  - name: lid
    method: fem
    material: al
    shape: {type: box, min: [-0.6 mm, -0.6 mm, 0.35 mm], max: [0.6 mm, 0.6 mm, 0.75 mm]}
    spacing: 0.2 mm
    velocity: [0, 0, -20 m/s]
coupling:
  - {name: joint, fem: block, dem: layer, variant: c}
effects: auto
run: {t_end: 0.3 us}
)";

TEST(CoupledFaceContact, AnFemLidStopsOnTheDemLayerOfACoupledBlock) {
  auto parsed = io::parse_scene_text(coupled_scene, "fem_lid_on_coupled_layer.yaml");
  Model model = geometry::discretize(parsed, materials::load_library(materials::default_library_path()));
  const auto names = select_effects(model);
  ASSERT_NE(std::find(names.begin(), names.end(), "masspoint_contact"), names.end());
  Simulation sim(model, create_effects(model, names));
  sim.compute_forces();
  const auto lid = static_cast<std::int32_t>(2);
  std::vector<std::uint8_t> lid_node(model.mesh.node_count(), 0);
  for (std::size_t e = 0; e < model.mesh.element_count(); ++e)
    if (model.mesh.element_body[e] == lid)
      for (Index n : model.mesh.hex8[e]) lid_node[static_cast<std::size_t>(n)] = 1;
  auto totals = [&] {
    Vec3 p = Vec3::Zero(), p_lid = Vec3::Zero();
    double scale = 0;
    for (std::size_t i = 0; i < model.particles.size(); ++i) {
      p += model.particles.mass[i] * model.particles.velocity[i];
      scale += model.particles.mass[i] * model.particles.velocity[i].norm();
    }
    for (std::size_t n = 0; n < model.mesh.node_count(); ++n) {
      const Vec3 q = model.mesh.node_mass[n] * model.mesh.node_velocity[n];
      p += q;
      if (lid_node[n]) p_lid += q;
      scale += model.mesh.node_mass[n] * model.mesh.node_velocity[n].norm();
    }
    return std::make_tuple(p, p_lid, scale);
  };
  const auto [p0, lid0, scale0] = totals();
  const double e0 = sim.ledger().total();
  double ledger_error = 0, gap = 1, contacts = 0;  // gap: lowest lid node over the highest particle centre
  // 0.05 mm gap at 20 m/s: contact from 2.5 us; 8 us covers the stop.
  while (model.time < 8e-6) {
    sim.step(sim.choose_dt());
    ledger_error = std::max(ledger_error, std::abs(sim.ledger().total() - e0) / e0);
    contacts = std::max(contacts, sim.ledger().value("masspoint_contacts"));
    double lowest_lid = 1, highest_particle = -1;
    for (std::size_t n = 0; n < model.mesh.node_count(); ++n)
      if (lid_node[n]) lowest_lid = std::min(lowest_lid, model.mesh.node_position[n][2]);
    for (const Vec3& x : model.particles.position) highest_particle = std::max(highest_particle, x[2]);
    gap = std::min(gap, lowest_lid - highest_particle);
  }
  const auto [p1, lid1, scale1] = totals();
  std::printf(
      "lid p_z %.4g -> %.4g N s, lid at least %.4f mm over the particle centres, %g contacts at most, "
      "|dp| %.2g, ledger %.3g\n",
      lid0[2], lid1[2], gap * 1e3, contacts, (p1 - p0).norm() / scale0, ledger_error);
  EXPECT_GT(contacts, 0);
  // The lid stays above the layer's particle centres (radius 0.05 mm; before, it passed
  // through the layer) and is stopped: it keeps under half of its downward momentum (the
  // layer, bonded, tied and far heavier, takes it).
  EXPECT_GT(gap, 0.0);
  EXPECT_GT(lid1[2], 0.5 * lid0[2]);
  // Contact forces are equal and opposite: momentum to round-off.
  EXPECT_LT((p1 - p0).norm(), 1e-12 * scale0);
  // The ledger closes within 1 % (the bound of the other coupled cases).
  EXPECT_LT(ledger_error, 0.01);
}

}  // namespace
}  // namespace shard
