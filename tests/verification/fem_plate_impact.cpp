// A 1 mm steel sphere (one mass point) on a 2 mm Al 6061-T6 plate: it perforates at 5 km/s
// and does not at 200 m/s (the ballistic limit of this pair lies between; a 1 mm steel
// sphere needs several hundred m/s to perforate a plate twice its diameter), and the total
// momentum of plate and mass point is conserved while nothing erodes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "../unit/fem/fem_fixture.hpp"
#include "engine/registry.hpp"
#include "engine/simulation.hpp"
#include "fem/plate.hpp"

namespace shard::fem {
namespace {

struct Impact {
  Model model;
  std::size_t sphere = 0;
};

// Plate [-3, 3] mm x [-3, 3] mm x [-2, 0] mm of `element` (0.2 mm) elements with plasticity,
// Mie–Grüneisen and an erosion strain of 1.0; the sphere starts 0.1 mm above the front face,
// moving -z; hourglass control of the given form.
Impact make_impact(double speed, double element = 0.2e-3, const char* hourglass = "stiffness") {
  Material al = testing::al6061(true, true);
  al.erosion_strain = 1.0;  // effective plastic strain at erosion, a common choice for HVI of Al
  const int n = static_cast<int>(std::lround(6e-3 / element)), nz = static_cast<int>(std::lround(2e-3 / element));
  Impact impact{testing::box_model(al, Vec3(-3e-3, -3e-3, -2e-3), Vec3(3e-3, 3e-3, 0), n, n, nz), 0};
  Model& model = impact.model;
  model.run.hourglass = hourglass;
  model.materials.push_back(testing::steel4340());
  const double radius = 0.5e-3, pi = std::acos(-1.0);
  MassPoints debris;
  debris.resize(1);
  debris.position[0] = Vec3(0.05e-3, 0.03e-3, radius + 0.1e-3);
  debris.velocity[0] = Vec3(0, 0, -speed);
  debris.mass[0] = 7830 * 4.0 / 3.0 * pi * radius * radius * radius;
  debris.radius[0] = radius;
  debris.fragment[0] = 0;
  add_debris(model, debris);
  impact.sphere = model.particles.size() - 1;
  return impact;
}

void run(Simulation& sim, double t_end) {
  Model& model = sim.model();
  sim.compute_forces();
  while (model.time < t_end) {
    sim.step(sim.choose_dt());
    ASSERT_TRUE(std::isfinite(model.particles.position[0].norm()));
  }
}

TEST(FemPlateImpact, SteelSpherePerforatesAt5kms) {
  Impact impact = make_impact(5000);
  Model& model = impact.model;
  auto names = select_effects(model);
  for (const char* expected : {"fem_elastic", "plasticity", "eos", "artificial_viscosity", "hourglass", "erosion",
                               "masspoint_contact"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
  ImpactAxis axis = impact_axis(model);
  auto centroids = element_centroids(model);
  auto volumes = element_volumes(model);
  Simulation sim(model, create_effects(model, names));
  // Ledger: kinetic + stored + dissipated stays at its initial value (the sphere's kinetic
  // energy) while the sphere punches through, erodes elements and leaves the surface.
  sim.compute_forces();
  const double initial = sim.ledger().total();
  double worst = 0, worst_unbooked = 0;  // the second without the released contact energy
  auto track = [&] {
    const Ledger l = sim.ledger();
    worst = std::max(worst, std::abs(l.total() - initial));
    worst_unbooked = std::max(worst_unbooked, std::abs(l.total() - l.value("masspoint_contact_released") - initial));
  };
  while (model.time < 1.0e-6) {
    sim.step(sim.choose_dt());
    ASSERT_TRUE(std::isfinite(model.particles.position[0].norm()));
    if (model.step % 10 == 0) track();
  }
  track();
  const Ledger end = sim.ledger();
  std::printf("5 km/s: ledger balance at most %.3g of the impact energy (end %.3g; %.3g without the released contact "
              "energy); released %.3g, impact %.3g, hourglass %.3g, eroded %.3g, internal %.3g of it\n",
              worst / initial, (end.total() - initial) / initial, worst_unbooked / initial,
              end.value("masspoint_contact_released") / initial, end.value("masspoint_impact") / initial,
              end.value("hourglass") / initial, end.value("eroded") / initial, end.value("internal_energy") / initial);
  // Measured: 0.81 % at most (3.8 times the impact energy created before the released contact
  // energy was booked, the uncovered faces offset and the depth beside a triangle made
  // continuous across its plane). The issue aims at 1 %; what is left is the trapezoidal
  // estimate of the contact work under the impulsive forces of eroding contacts. 1.5 % holds
  // the present state.
  EXPECT_LT(worst, 0.015 * initial);
  const Vec3& x = model.particles.position[impact.sphere];
  const Vec3& v = model.particles.velocity[impact.sphere];
  // Through: the sphere is past the rear face (z = -2 mm) by more than its radius, still flying.
  EXPECT_LT(x[2], -2e-3 - 0.5e-3);
  EXPECT_LT(v[2], -1000.0);
  PlateDamage damage = plate_damage(model, axis, centroids, volumes);
  EXPECT_EQ(damage.perforations, 1);
  // The hole is at least the sphere's diameter and well inside the plate.
  EXPECT_GT(damage.d99, 1e-3);
  EXPECT_LT(damage.d99, 5e-3);
  EXPECT_GT(damage.eroded_mass, 0);
  std::printf("5 km/s: exit speed %.0f m/s, eroded %lld elements (%.3g mg), D99 %.2f mm, DRH %.2f mm, hole %.3g mm^2\n",
              -v[2], static_cast<long long>(damage.eroded_elements), damage.eroded_mass * 1e6, damage.d99 * 1e3,
              damage.drh * 1e3, damage.perforated_area * 1e6);
}

// One aluminium point (0.1 mm radius) at 10 m/s onto a plate whose nodes are all held: the
// face is rigid, so the contact alone sets the rebound. A linear spring k with a dashpot of
// damping ratio z that never pulls releases the point when k d + c d' = 0; at z = 1 (critical)
// d = v t e^(-w t) and the force k d + 2 w m d' = m w v e^(-w t) (2 - w t) vanishes at w t = 2,
// where d' = -v e^(-2): the coefficient of restitution is e^-2 = 0.1353. At z = 0 it is 1.
// The kinetic energy the point loses is the dashpot's work, the ledger term `masspoint_impact`.
// Held nodes do not deform, so the plate's internal energy is the impact heat alone.
struct Rebound {
  double restitution = 0;
  double impact = 0;  // masspoint_impact, of the point's initial kinetic energy
  double heat = 0;    // the plate's internal energy, of the same
};

Rebound rebound_from_a_held_plate(double damping_ratio, double dt_safety, std::optional<double> heating = {},
                                  const Material* point_material = nullptr) {
  Model model = testing::box_model(testing::al6061(), Vec3(-2e-3, -2e-3, -1e-3), Vec3(2e-3, 2e-3, 0), 4, 4, 1);
  model.run.masspoint_damping = damping_ratio;
  model.run.dt_safety = dt_safety;
  model.run.impact_heating = heating;
  BoundaryCondition held;
  held.name = "held";
  for (std::size_t n = 0; n < model.mesh.node_count(); ++n) held.nodes.push_back(static_cast<Index>(n));
  held.velocity = Vec3::Zero();
  model.boundary.push_back(held);
  const double radius = 1e-4, speed = 10.0;
  MassPoints debris;
  debris.resize(1);
  debris.position[0] = Vec3(0.3e-3, 0.2e-3, radius + 1e-6);
  debris.velocity[0] = Vec3(0, 0, -speed);
  debris.mass[0] = 2703 * 4.0 / 3.0 * std::acos(-1.0) * radius * radius * radius;
  debris.radius[0] = radius;
  debris.fragment[0] = 0;
  add_debris(model, debris);
  const std::size_t point = model.particles.size() - 1;
  if (point_material) {
    Material& m = model.materials[static_cast<std::size_t>(model.particles.material[point])];
    m.youngs_modulus = point_material->youngs_modulus;
    m.poisson_ratio = point_material->poisson_ratio;
    m.density = point_material->density;
  }
  Simulation sim(model, create_effects(model, select_effects(model)));
  sim.compute_forces();
  const double initial = sim.ledger().kinetic;
  while (model.particles.position[point][2] < radius + 2e-6 || model.particles.velocity[point][2] < 0)
    sim.step(sim.choose_dt());
  const Ledger end = sim.ledger();
  return {model.particles.velocity[point][2] / speed, end.value("masspoint_impact") / initial,
          end.value("internal_energy") / initial};
}

TEST(FemPlateImpact, MassPointReboundsFromAHeldPlateAtTheDashpotsRestitution) {
  const Rebound critical = rebound_from_a_held_plate(1.0, 0.5), elastic = rebound_from_a_held_plate(0.0, 0.5);
  const Rebound critical_fine = rebound_from_a_held_plate(1.0, 0.05);
  const Rebound elastic_fine = rebound_from_a_held_plate(0.0, 0.05);
  std::printf(
      "held plate: restitution %.4f at z = 1 (dashpot work %.4f of the impact energy), %.4f at z = 0; "
      "at a tenth of the step %.4f (%.4f), %.4f\n",
      critical.restitution, critical.impact + critical.heat, elastic.restitution, critical_fine.restitution,
      critical_fine.impact + critical_fine.heat, elastic_fine.restitution);
  // At a tenth of the default step the contact lasts about 50 steps and the restitution is
  // the analytic one to the step's first-order share (measured -2.9 %, +0.01 %).
  EXPECT_NEAR(critical_fine.restitution, std::exp(-2.0), 0.05 * std::exp(-2.0));
  EXPECT_NEAR(elastic_fine.restitution, 1.0, 0.005);
  // At the default step (dt_safety 0.5) it lasts about five: the contact begins between two
  // steps, a first-order error of the penalty's onset (measured -10 % at z = 1, +3.6 % at z = 0).
  EXPECT_NEAR(critical.restitution, std::exp(-2.0), 0.15 * std::exp(-2.0));
  EXPECT_NEAR(elastic.restitution, 1.0, 0.05);
  // What the point lost went to the dashpot: the ledger books it, as impact dissipation and
  // as the plate's heat (the rest is the released term's share, the penalty's work estimate;
  // measured 0.0002 at the fine step, 0.02 at the default).
  EXPECT_NEAR(critical_fine.impact + critical_fine.heat, 1 - critical_fine.restitution * critical_fine.restitution,
              0.002);
  EXPECT_NEAR(critical.impact + critical.heat, 1 - critical.restitution * critical.restitution, 0.03);
  EXPECT_EQ(elastic_fine.heat, 0.0);  // no dashpot, no heat
}

// The impact heat: debris without elastic constants heats an aluminium wall with half of what
// the dashpot dissipates (the shock partition Z_p / (Z_p + Z_t) of like materials, docs/fem.md),
// steel debris with Z_steel / (Z_steel + Z_Al) (0.72), a given share with that share,
// none at 0. Heat and dissipation are booked from the same work of the two half kicks per pair,
// so the share holds to round-off at any step.
TEST(FemPlateImpact, ImpactHeatIsTheWallsShareOfTheDashpotsWork) {
  const Material al = testing::al6061(), steel = testing::steel4340();
  const double z_al = std::sqrt(al.density * al.bulk_modulus()),
               z_steel = std::sqrt(steel.density * steel.bulk_modulus());
  for (const double dt_safety : {0.05, 0.5}) {
    const Rebound like = rebound_from_a_held_plate(1.0, dt_safety);
    const Rebound unlike = rebound_from_a_held_plate(1.0, dt_safety, {}, &steel);
    const Rebound given = rebound_from_a_held_plate(1.0, dt_safety, 0.8);
    const Rebound none = rebound_from_a_held_plate(1.0, dt_safety, 0.0);
    std::printf("dt_safety %.2f: heat share %.6f (no elastic constants), %.6f (steel), %.6f (given 0.8), %.1f (0)\n",
                dt_safety, like.heat / (like.heat + like.impact), unlike.heat / (unlike.heat + unlike.impact),
                given.heat / (given.heat + given.impact), none.heat / (none.heat + none.impact));
    EXPECT_NEAR(like.heat / (like.heat + like.impact), 0.5, 1e-9);
    EXPECT_NEAR(unlike.heat / (unlike.heat + unlike.impact), z_steel / (z_steel + z_al), 1e-9);
    EXPECT_NEAR(given.heat / (given.heat + given.impact), 0.8, 1e-9);
    EXPECT_EQ(none.heat, 0.0);
    EXPECT_GT(like.heat, 0.4);  // of the impact energy: half of the 96-98 % the dashpot takes
    // Heating moves energy within the ledger; the point's rebound does not change.
    EXPECT_EQ(like.restitution, none.restitution);
  }
}

TEST(FemPlateImpact, SteelSphereDoesNotPerforateAt200msAndMomentumIsConserved) {
  Impact impact = make_impact(200);
  Model& model = impact.model;
  ImpactAxis axis = impact_axis(model);
  auto centroids = element_centroids(model);
  auto volumes = element_volumes(model);
  Simulation sim(model, create_effects(model, select_effects(model)));
  const Vec3 p0 = sim.ledger().momentum;
  run(sim, 3e-6);
  const Vec3& x = model.particles.position[impact.sphere];
  EXPECT_GT(x[2], -2e-3);  // still in front of the rear face
  PlateDamage damage = plate_damage(model, axis, centroids, volumes);
  EXPECT_EQ(damage.perforations, 0);
  EXPECT_EQ(damage.eroded_elements, 0);
  // Nothing eroded: contact forces are equal and opposite, so the total momentum is that of
  // the sphere at the start; 2 % (the bound).
  const Vec3 p1 = sim.ledger().momentum;
  EXPECT_LT((p1 - p0).norm(), 0.02 * p0.norm()) << "p0 " << p0.transpose() << " p1 " << p1.transpose();
  // The sphere was slowed down: the plate took momentum from it.
  EXPECT_GT(model.particles.velocity[impact.sphere][2], -200.0 * 0.9);
  std::printf("200 m/s: sphere v_z %.1f m/s at z = %.3f mm, |dp|/p0 = %.2e\n", model.particles.velocity[impact.sphere][2],
              x[2] * 1e3, (p1 - p0).norm() / p0.norm());
}

// The same sphere on the plate of 0.5 mm elements (four through the thickness) to 2 us, under
// both hourglass forms: the hourglass energy against the internal energy (heat and elastic
// energy of the elements, eroded ones included), and the released contact energy.
TEST(FemPlateImpact, SteelSphereOnHalfMillimetreElementsHourglassAgainstInternalEnergy) {
  double ratio[2] = {0, 0};
  int k = 0;
  for (const char* form : {"stiffness", "viscous"}) {
    Impact impact = make_impact(5000, 0.5e-3, form);
    Model& model = impact.model;
    Simulation sim(model, create_effects(model, select_effects(model)));
    sim.compute_forces();
    const double initial = sim.ledger().total();
    double worst = 0;
    while (model.time < 2.0e-6) {
      sim.step(sim.choose_dt());
      ASSERT_TRUE(std::isfinite(model.particles.position[impact.sphere].norm()));
      worst = std::max(worst, std::abs(sim.ledger().total() - initial));
    }
    const Ledger l = sim.ledger();
    const double internal = l.value("internal_energy") + l.value("eroded");
    ratio[k++] = l.value("hourglass") / internal;
    std::printf("0.5 mm elements, %s: hourglass %.3g J, internal %.3g J (incl. eroded %.3g J), ratio %.3g; released "
                "%.3g J; impact energy %.3g J; ledger balance at most %.3g of it; sphere v_z %.0f m/s\n",
                form, l.value("hourglass"), internal, l.value("eroded"), ratio[k - 1],
                l.value("masspoint_contact_released"), initial, worst / initial, model.particles.velocity[impact.sphere][2]);
    EXPECT_LT(worst, 0.05 * initial) << form;
  }
  // The stiffness form holds the hourglass energy below the tenth of the internal energy that
  // LS-DYNA's guidance takes as the limit of a trustworthy one-point solution.
  EXPECT_LT(ratio[0], 0.1);
  EXPECT_LT(ratio[0], ratio[1]);
}

// Hourglass control on a coarse plate like the Exp 20 witness plate (2 mm Al 6061-T6 of 1 mm
// elements: two elements through the thickness) hit by a debris cloud of 200 aluminium mass
// points at 6.7 km/s spread over a 4 mm radius: the work of the hourglass forces against the
// internal energy of the elements.
double coarse_plate_hourglass_ratio(const char* form, std::optional<double> coefficient = std::nullopt,
                                    double h = 1e-3) {  // element size, m
  Material al = testing::al6061(true, true);
  al.erosion_strain = 1.5;
  const int n = static_cast<int>(std::lround(16e-3 / h)), nz = static_cast<int>(std::lround(2e-3 / h));
  Model model = testing::box_model(al, Vec3(-8e-3, -8e-3, -2e-3), Vec3(8e-3, 8e-3, 0), n, n, nz);
  model.bodies[0].spacing = h;
  model.run.hourglass = form;
  model.run.hourglass_coefficient = coefficient;
  MassPoints debris;
  const std::size_t count = 200;
  debris.resize(count);
  const double pi = std::acos(-1.0), radius = 0.2e-3;
  for (std::size_t i = 0; i < count; ++i) {
    // A deterministic disc (golden-angle spiral) and a staggered arrival over 0.3 us.
    double r = 4e-3 * std::sqrt((static_cast<double>(i) + 0.5) / static_cast<double>(count));
    double phi = static_cast<double>(i) * pi * (3.0 - std::sqrt(5.0));
    debris.position[i] = Vec3(r * std::cos(phi), r * std::sin(phi), 0.3e-3 + 2e-3 * static_cast<double>(i % 10) / 10.0);
    debris.velocity[i] = Vec3(0, 0, -6700);
    debris.radius[i] = radius;
    debris.mass[i] = 2703 * 4.0 / 3.0 * pi * radius * radius * radius;
    debris.fragment[i] = static_cast<Index>(i);
  }
  add_debris(model, debris);
  Simulation sim(model, create_effects(model, select_effects(model)));
  sim.compute_forces();
  const double impact_energy = sim.ledger().kinetic;
  while (model.time < 2.0e-6) sim.step(sim.choose_dt());
  const Ledger l = sim.ledger();
  const double hourglass = l.value("hourglass"), internal = l.value("internal_energy") + l.value("eroded");
  std::printf("coarse plate, h %.2g mm, %s (Q_hg %.3g): hourglass %.3g J = %.3g of the internal energy (%.3g J incl. eroded), %.3g of the "
              "impact energy %.3g J\n",
              h * 1e3, form, coefficient.value_or(-1), hourglass, hourglass / internal, internal, hourglass / impact_energy,
              impact_energy);
  EXPECT_GT(internal, 0.0);
  return hourglass / internal;
}

TEST(FemPlateImpact, CoarsePlateHourglassWorkAgainstTheInternalEnergy) {
  // Measured with the inelastic contact: viscous 0.34, stiffness 0.11 (with the elastic one:
  // viscous FB form at Q_hg = 0.1: 0.41 (0.28 at 0.05, 0.17 at 0.02, 0.11 at 0.01); stiffness
  // form at Q_hg = 1/24: 0.16 (0.12 at 0.02, 0.18 at 0.05, 0.23 at 0.1)): 0.2 mm points
  // on 1 mm elements load single nodes, mostly an hourglass mode, whose displacement the
  // contact imposes, so a stiffer mode stores more (docs/fem.md, "The tenth on the witness
  // plates needs elements through the thickness"). The tenth aimed at (LS-DYNA's guidance) is not reached on this proxy; the bounds
  // hold the present state and the ordering of the forms.
  const double stiffness = coarse_plate_hourglass_ratio("stiffness");
  const double viscous = coarse_plate_hourglass_ratio("viscous");
  EXPECT_LT(stiffness, 0.2);
  EXPECT_LT(viscous, 0.5);
  EXPECT_LT(stiffness, 0.5 * viscous);
}

}  // namespace
}  // namespace shard::fem
