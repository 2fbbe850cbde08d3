// FEM bodies meeting each other's faces (effect fem_contact), against the elastic theory of
// colliding bars: two equal bars of length L, one at speed v, the other at rest, touch for
// 2 L / c (c = sqrt(E / rho)) and part with their speeds exchanged (Saint-Venant's solution;
// Johnson, "Impact Strength of Materials", 1972, §1.4; Graff, "Wave Motion in Elastic Solids",
// 1975, §2.4). With Poisson's ratio 0 the hex8 mesh of a square bar carries the 1D wave
// exactly up to the mesh's dispersion (no lateral coupling: lambda = 0).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "engine/registry.hpp"
#include "engine/simulation.hpp"
#include "fem/hex8.hpp"
#include "geometry/discretize.hpp"
#include "io/scene.hpp"

namespace shard {
namespace {

// The slow build (fem_body_contact_slow) runs the hard cases at the end only.
#ifndef SHARD_SLOW_VARIANT
// Two 10 x 1 x 1 mm aluminium bars (nu = 0) of 0.5 mm elements, 0.01 mm apart along x; the
// left one at 10 m/s (contact stress rho c v / 2 = 68 MPa: elastic); SPACING_LEFT and
// SPACING_RIGHT set the bars' element sizes (unequal: the nodes of one do not face the other's).
const char* bars_scene = R"(version: 1
name: colliding_bars
materials:
  al: {library: Al6061-T6, poisson_ratio: 0}
bodies:
  - name: striker
    method: fem
    material: al
    shape: {type: box, min: [-10.01 mm, 0, 0], max: [-0.01 mm, 1 mm, 1 mm]}
    spacing: SPACING_LEFT
    velocity: [10 m/s, 0, 0]
  - name: target
    method: fem
    material: al
    shape: {type: box, min: [0, 0, 0], max: [10 mm, 1 mm, 1 mm]}
    spacing: SPACING_RIGHT
effects: [fem_elastic, hourglass, fem_contact]
run: {t_end: 10 us}
)";

struct Collision {
  double contact_start = -1, contact_end = -1;  // s, first and last step with a pair
  double striker_speed = 0, target_speed = 0;   // m/s, mean x velocities at the end
  double momentum_error = 0;                    // |p1 - p0| / |p0|
  double ledger_error = 0;                      // worst |E - E0| / E0
  double overlap = 0;                           // m, largest x of a striker node beyond the target's least x
  double released = 0, energy = 0;              // J: fem_contact_released at the end; the initial energy
};

constexpr double bar_speed = 10, bar_length = 10e-3;  // m/s, m
// 2 L / c, c = sqrt(E / rho) of the library's Al 6061-T6.
const double bar_contact_time = 2 * bar_length / std::sqrt(68.9e9 / 2703);

Collision collide(const std::string& spacing_left, const std::string& spacing_right) {
  std::string text = bars_scene;
  text.replace(text.find("SPACING_LEFT"), 12, spacing_left);
  text.replace(text.find("SPACING_RIGHT"), 13, spacing_right);
  auto parsed = io::parse_scene_text(text, "colliding_bars.yaml");
  Model model = geometry::discretize(parsed, materials::load_library(materials::default_library_path()));
  Simulation sim(model, create_effects(model, select_effects(model)));
  sim.compute_forces();
  const auto& mesh = model.mesh;
  std::vector<std::int32_t> node_body(mesh.node_count(), -1);
  for (std::size_t e = 0; e < mesh.element_count(); ++e)
    for (Index n : mesh.hex8[e]) node_body[static_cast<std::size_t>(n)] = mesh.element_body[e];
  auto momentum = [&](std::int32_t body) {
    double p = 0, m = 0;
    for (std::size_t n = 0; n < mesh.node_count(); ++n)
      if (body < 0 || node_body[n] == body) {
        p += mesh.node_mass[n] * mesh.node_velocity[n][0];
        m += mesh.node_mass[n];
      }
    return std::make_pair(p, m);
  };
  const double p0 = momentum(-1).first, e0 = sim.ledger().total();
  Collision c;
  while (model.time < model.run.t_end) {
    sim.step(sim.choose_dt());
    c.ledger_error = std::max(c.ledger_error, std::abs(sim.ledger().total() - e0) / e0);
    if (sim.ledger().value("fem_contacts") > 0) {
      if (c.contact_start < 0) c.contact_start = model.time;
      c.contact_end = model.time;
    }
    double striker_front = -1, target_back = 1;
    for (std::size_t n = 0; n < mesh.node_count(); ++n)
      (node_body[n] == 0 ? striker_front = std::max(striker_front, mesh.node_position[n][0])
                         : target_back = std::min(target_back, mesh.node_position[n][0]));
    c.overlap = std::max(c.overlap, striker_front - target_back);
  }
  const auto [p_striker, m_striker] = momentum(0);
  const auto [p_target, m_target] = momentum(1);
  c.striker_speed = p_striker / m_striker;
  c.target_speed = p_target / m_target;
  c.momentum_error = std::abs(momentum(-1).first - p0) / std::abs(p0);
  c.released = sim.ledger().value("fem_contact_released");
  c.energy = e0;
  return c;
}

// The contact lasts 2 L / c and the striker stops, to the mesh's dispersion: the lumped mesh
// spreads the front of the step wave over a few elements, so the bars part later and with some
// ringing, an error of first order in the element size (measured 4.1 % of 2 L / c and 1.3 % of v
// at 20 elements along the bar, 2.2 % and 0.7 % at 40). Bound: 5 %. The penalty itself adds a
// delay of about Z / (2 k_total) = 3e-11 s (Z = rho c A; 18 pairs of k = K h): nothing.
void expect_saint_venant(const Collision& c, const char* what) {
  std::printf(
      "%s: contact %.3f us (2L/c %.3f us), speeds %.3f / %.3f m/s, overlap %.3g um, |dp| %.2g, ledger %.2g, "
      "released %.2g\n",
      what, (c.contact_end - c.contact_start) * 1e6, bar_contact_time * 1e6, c.striker_speed, c.target_speed,
      c.overlap * 1e6, c.momentum_error, c.ledger_error, c.released);
  ASSERT_GT(c.contact_start, 0.0) << "the bars never touched";
  EXPECT_NEAR(c.contact_end - c.contact_start, bar_contact_time, 0.05 * bar_contact_time);
  EXPECT_NEAR(c.striker_speed, 0.0, 0.05 * bar_speed);
  EXPECT_NEAR(c.target_speed, bar_speed, 0.05 * bar_speed);
  // Equal and opposite contact forces: momentum to round-off.
  EXPECT_LT(c.momentum_error, 1e-12);
  // Elastic contact: the measured energy of the contact springs (about 1 % of the total, the
  // step set by their rows at omega dt of about 1) oscillates by (omega dt)^2 / 4 of it, as
  // velocity Verlet's does (fem_elastic_waves): 0.25 %, bound 0.5 %. What jumps of the
  // contact set carry away (pairs of rim nodes within the edge tolerance) stays below 0.1 %.
  EXPECT_LT(c.ledger_error, 5e-3);
  EXPECT_LT(std::abs(c.released), 1e-3 * c.energy);
  // The faces stay apart but for the penalty's give: the centre node's share of the contact
  // force (rho c v / 2 over a quarter of the end face, 17 N) on its two pairs of K h, 0.7 um.
  // Bound: 1 % of an element.
  EXPECT_LT(c.overlap, 0.01 * 0.5e-3);
}

TEST(FemBodyContact, EqualBarsExchangeTheirSpeeds) {
  const Collision coarse = collide("0.5 mm", "0.5 mm"), fine = collide("0.25 mm", "0.25 mm");
  expect_saint_venant(coarse, "0.5 mm elements");
  expect_saint_venant(fine, "0.25 mm elements");
  // The errors are the mesh's: they fall as it is refined (measured by 1.9 and 1.8 times).
  auto time_error = [](const Collision& c) { return std::abs(c.contact_end - c.contact_start - bar_contact_time); };
  EXPECT_GT(time_error(coarse), 1.5 * time_error(fine));
  EXPECT_GT(std::abs(coarse.striker_speed), 1.5 * std::abs(fine.striker_speed));
}

// The target's mesh finer, so that most nodes of one bar face no node of the other: each bar's
// nodes meet the other's faces, and the result is the same.
TEST(FemBodyContact, BarsOfDifferentMeshesExchangeTheirSpeeds) {
  expect_saint_venant(collide("0.5 mm", "0.3333 mm"), "0.5 mm on 0.333 mm elements");
}

#endif

// A 1 mm aluminium sphere at SPEED (800 m/s; 5 and 7 km/s in the slow build) onto an aluminium
// plate (effects auto: plasticity, EOS, viscosity, hourglass, erosion and fem_contact):
// elements erode under the sphere and the faces they uncover meet nodes already behind them.
// At 800 m/s the sphere is stopped, momentum is conserved, and the exposures inject no energy:
// the contact's released energy is what leaving pairs carry away, not what arriving ones bring.
const char* sphere_scene = R"(version: 1
name: fem_sphere_on_plate
materials:
  al: {library: Al6061-T6}
bodies:
  - name: plate
    method: fem
    material: al
    shape: {type: box, min: [-2 mm, -2 mm, -1 mm], max: [2 mm, 2 mm, 0]}
    spacing: 0.25 mm
  - name: ball
    method: fem
    material: al
    shape: {type: sphere, center: [0.05 mm, 0.1 mm, 0.53 mm], radius: 0.5 mm}
    spacing: 0.125 mm
    velocity: [0, 0, -SPEED]
effects: auto
run: {t_end: 1.5 us}
)";

// The node-face pairs of /mesh/node_contact_pair whose face an eroded element shares.
std::size_t pairs_on_uncovered_faces(const Mesh& mesh) {
  auto face_nodes = [&](std::size_t e, int f) {
    std::array<Index, 4> key;
    for (int k = 0; k < 4; ++k) key[k] = mesh.hex8[e][fem::hex8_faces[f][k]];
    std::sort(key.begin(), key.end());
    return key;
  };
  std::set<std::array<Index, 4>> eroded_faces;
  for (std::size_t e = 0; e < mesh.element_count(); ++e)
    if (mesh.eroded[e])
      for (int f = 0; f < 6; ++f) eroded_faces.insert(face_nodes(e, f));
  std::size_t count = 0;
  for (const auto& [node, slot] : mesh.node_contact_pair)
    count += eroded_faces.count(face_nodes(static_cast<std::size_t>(slot / 6), static_cast<int>(slot % 6)));
  return count;
}

struct Strike {
  double eroded = 0;                                         // elements eroded at the end
  std::size_t uncovered_pairs = 0;                           // most pairs on uncovered faces at once
  double ball_before = 0, ball_after = 0;                    // N s, the sphere's z momentum
  double momentum_error = 0;                                 // |p1 - p0| / sum |m v|
  double ledger_error = 0;                                   // worst |E - E0| / E0
  double least_released = 0, most_released = 0, energy = 0;  // J
};

Strike strike(const std::string& speed) {
  std::string text = sphere_scene;
  text.replace(text.find("SPEED"), 5, speed);
  auto parsed = io::parse_scene_text(text, "fem_sphere_on_plate.yaml");
  Model model = geometry::discretize(parsed, materials::load_library(materials::default_library_path()));
  const auto names = select_effects(model);
  EXPECT_NE(std::find(names.begin(), names.end(), "fem_contact"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "erosion"), names.end());
  Simulation sim(model, create_effects(model, names));
  sim.compute_forces();
  const auto& mesh = model.mesh;
  std::vector<std::uint8_t> ball(mesh.node_count(), 0);
  for (std::size_t e = 0; e < mesh.element_count(); ++e)
    if (mesh.element_body[e] == 1)
      for (Index n : mesh.hex8[e]) ball[static_cast<std::size_t>(n)] = 1;
  auto momentum = [&](bool ball_only) {
    Vec3 p = Vec3::Zero();
    double scale = 0;
    for (std::size_t n = 0; n < mesh.node_count(); ++n)
      if (!ball_only || ball[n]) {
        p += mesh.node_mass[n] * mesh.node_velocity[n];
        scale += mesh.node_mass[n] * mesh.node_velocity[n].norm();
      }
    return std::make_pair(p, scale);
  };
  const auto [p0, scale] = momentum(false);
  Strike s;
  s.ball_before = momentum(true).first[2];
  s.energy = sim.ledger().total();
  while (model.time < model.run.t_end) {
    sim.step(sim.choose_dt());
    const double released = sim.ledger().value("fem_contact_released");
    s.ledger_error = std::max(s.ledger_error, std::abs(sim.ledger().total() - s.energy) / s.energy);
    s.most_released = std::max(s.most_released, released);
    s.least_released = std::min(s.least_released, released);
    s.uncovered_pairs = std::max(s.uncovered_pairs, pairs_on_uncovered_faces(mesh));
  }
  s.eroded = sim.ledger().value("eroded_elements");
  s.ball_after = momentum(true).first[2];
  s.momentum_error = (momentum(false).first - p0).norm() / scale;
  std::printf(
      "%s: eroded %g, uncovered pairs %zu at most, ball p_z %.4g -> %.4g N s, |dp| %.2g, ledger %.3g, "
      "released %.3g to %.3g of %.4g J\n",
      speed.c_str(), s.eroded, s.uncovered_pairs, s.ball_before, s.ball_after, s.momentum_error, s.ledger_error,
      s.least_released, s.most_released, s.energy);
  return s;
}

#ifndef SHARD_SLOW_VARIANT
TEST(FemBodyContact, ASphereErodingThePlateIsStoppedWithoutEnergyFromTheUncoveredFaces) {
  const Strike s = strike("800 m/s");
  // The case exercises the exposures it is about.
  EXPECT_GT(s.eroded, 10);
  EXPECT_GT(s.uncovered_pairs, 0u);
  // Stopped: the sphere keeps less than a tenth of its downward momentum (measured 0.031).
  EXPECT_GT(s.ball_after, 0.1 * s.ball_before);
  EXPECT_LT(s.momentum_error, 1e-12);
  EXPECT_LT(s.ledger_error, 0.01);
  // No energy from the uncovered faces: the released term never goes below -0.1 % of the
  // impact energy (measured 0; without the offsets it falls to -2.4 %), and what leaving pairs
  // release stays below 2 % (measured 0.7 %).
  EXPECT_GT(s.least_released, -1e-3 * s.energy);
  EXPECT_LT(s.most_released, 0.02 * s.energy);
}

#else
// The hard cases: the same sphere at 5 and 7 km/s (it perforates), at the default dt_safety,
// finishes with the ledger within 1 % (measured 0.40 % and 0.34 %); the pairs that begin beside
// or behind a face start with their offsets, so the contact creates at most 3 % of the impact
// energy at jumps of its pairs (measured 2.3 % and 0.6 %; without those offsets 31 % and 44 %).
class FemBodyContactHard : public ::testing::TestWithParam<const char*> {};

TEST_P(FemBodyContactHard, ASphereAtHypervelocityKeepsTheLedger) {
  const Strike s = strike(GetParam());
  EXPECT_GT(s.eroded, 100);
  EXPECT_LT(s.momentum_error, 1e-12);
  EXPECT_LT(s.ledger_error, 0.01);
  EXPECT_GT(s.least_released, -0.03 * s.energy);
}

INSTANTIATE_TEST_SUITE_P(Speeds, FemBodyContactHard, ::testing::Values("5 km/s", "7 km/s"));
#endif

}  // namespace
}  // namespace shard
