// Hard cases stay stable (issue 3, DESIGN.md §7): no NaN, bounded energy and no
// interpenetration, or a clean exit 3 naming the cause. Short versions run in `make test`;
// the longer ones (label slow) run the same cases further.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "dem_lattice.hpp"
#include "dem/neighbour_grid.hpp"
#include "engine/registry.hpp"
#include "engine/runner.hpp"

using namespace shard;

namespace {

// The `slow` build of this file (dem_hard_cases_slow) runs each case about four times longer.
#ifdef SHARD_SLOW_VARIANT
constexpr bool long_runs() { return true; }
#else
constexpr bool long_runs() { return false; }
#endif

Material material(const std::string& name, double rho, double e, double nu, std::optional<double> failure) {
  Material m;
  m.name = name;
  m.library = name;
  m.density = rho;
  m.youngs_modulus = e;
  m.poisson_ratio = nu;
  m.failure_stretch = failure;
  return m;
}

// Smallest distance between particles of different bodies or not bonded, over r_i + r_j.
double closest_approach(const Model& m) {
  dem::NeighbourGrid grid;
  double d_max = 0;
  for (double r : m.particles.radius) d_max = std::max(d_max, 2 * r);
  grid.build(m.particles.position, d_max);
  double worst = 1e300;
  for (std::size_t i = 0; i < m.particles.size(); ++i)
    grid.for_each_near(m.particles.position[i], [&](std::int32_t j) {
      auto uj = static_cast<std::size_t>(j);
      if (uj <= i) return;
      double r0 = m.particles.radius[i] + m.particles.radius[uj];
      worst = std::min(worst, (m.particles.position[uj] - m.particles.position[i]).norm() / r0);
    });
  return worst;
}

struct Outcome {
  double energy_error;  // max |balance| / initial total
  double closest;       // closest approach / contact distance, at the end
  std::int64_t steps;
  double early_error = 0, late_error = 0;  // max |balance| / initial, first and second half
};

Outcome run(Model& m, double t_end, const std::string& tag) {
  Simulation sim(m, create_effects(m, select_effects(m)));
  RunOptions o;
  o.output = std::filesystem::temp_directory_path() / ("shard-dem-hard-" + tag + ".h5");
  o.t_end = t_end;
  o.output_every = t_end / 40;
  o.provenance = {"impact", "dem_hard_cases", {}};
  Runner runner(sim, o);
  auto summary = runner.run();  // an InstabilityError fails the test with its message
  const auto& h = runner.history();
  double e0 = h.column("kinetic").front();
  Outcome out{0, closest_approach(m), summary.steps};
  const auto& balance = h.column("balance");
  for (std::size_t k = 0; k < balance.size(); ++k) {
    double e = std::abs(balance[k]) / e0;
    out.energy_error = std::max(out.energy_error, e);
    double& half = 2 * k < balance.size() ? out.early_error : out.late_error;
    half = std::max(half, e);
  }
  for (const auto& x : m.particles.position) EXPECT_TRUE(x.allFinite());
  std::printf("%s: %lld steps, energy error %.3g of the initial energy, closest approach %.3g of contact distance, "
              "%g broken bonds\n",
              tag.c_str(), static_cast<long long>(summary.steps), out.energy_error, out.closest,
              summary.ledger.value("broken_bonds"));
  return out;
}

Model sphere_on_plate(const Material& sphere, const Material& plate, double speed, double plate_thickness,
                      const std::string& plate_lattice) {
  Model m;
  m.scene_name = "sphere-on-plate";
  m.scene_text = "version: 1\n";
  m.materials = {sphere, plate};
  double s = 0.1e-3;
  auto p = demtest::box_body("plate", plate_lattice, s, Vec3(-1.2e-3, -1.2e-3, -plate_thickness), Vec3(1.2e-3, 1.2e-3, 0));
  p.material = 1;
  demtest::add_body(m, p);
  auto b = demtest::sphere_body("sphere", "fcc", s, Vec3(0, 0, 0.45e-3), 0.3e-3);
  b.velocity = Vec3(0, 0, -speed);
  demtest::add_body(m, b);
  return m;
}

}  // namespace

TEST(DemHardCases, SphereOnPlateAt15KilometresPerSecond) {
  Material al = demtest::aluminium_6061(0.03);
  Model m = sphere_on_plate(al, al, 15e3, 0.6e-3, "fcc");
  auto o = run(m, long_runs() ? 0.5e-6 : 0.12e-6, "15kms");
  // Energy booked to within 5 % (the runner's instability bound) and no pair closer than
  // 20 % of its contact distance: the repulsion diverges as (r0/r)^6.
  EXPECT_LT(o.energy_error, 0.05);
  EXPECT_GT(o.closest, 0.2);
}

TEST(DemHardCases, OneParticleThickPlate) {
  Material al = demtest::aluminium_6061(0.03);
  Model m = sphere_on_plate(al, al, 5e3, 0.0, "sc");
  auto o = run(m, long_runs() ? 0.6e-6 : 0.15e-6, "thin");
  EXPECT_LT(o.energy_error, 0.05);
  EXPECT_GT(o.closest, 0.2);
}

// Two spheres head on at 7.5 km/s each: they close at 15 km/s, twice the speed of either,
// which the contact's kinematic bound takes from the pair (dem/approach_bound.hpp). At the
// default dt_safety 0.5 the energy error is bounded but not small (9 % measured): the contact
// stiffness bound comes from the last force evaluation and lags a compression this fast, as
// near the stability limit of the dt99 case below, so it is held to that case's 25 %. It falls
// as dt^2 once below the limit (0.28 % at dt_safety 0.25, 0.07 % at 0.125), and at 0.25 it is
// held to the 1 % of a smooth impact's O(dt^2) error (reference-data §4, test_runner).
TEST(DemHardCases, SpheresHeadOnClosingAt15KilometresPerSecond) {
  auto head_on = [] {
    Material al = demtest::aluminium_6061(0.03);
    Model m;
    m.scene_name = "head-on";
    m.scene_text = "version: 1\n";
    m.materials = {al};
    for (double side : {-1.0, 1.0}) {
      auto b = demtest::sphere_body(side < 0 ? "left" : "right", "fcc", 0.1e-3, Vec3(side * 0.4e-3, 0, 0), 0.3e-3);
      b.velocity = Vec3(-side * 7.5e3, 0, 0);
      demtest::add_body(m, b);
    }
    return m;
  };
  const double t_end = long_runs() ? 0.3e-6 : 0.08e-6;
  Model m = head_on();
  auto o = run(m, t_end, "head-on");
  EXPECT_LT(o.energy_error, 0.25);
  EXPECT_GT(o.closest, 0.2);
  Model fine = head_on();
  fine.run.dt_safety = 0.25;
  auto f = run(fine, t_end, "head-on-fine");
  EXPECT_LT(f.energy_error, 0.01);
  EXPECT_GT(f.closest, 0.2);
}

TEST(DemHardCases, SteelSphereOnSoftPcbPlate) {
  // Steel (7850 kg/m^3, 200 GPa) on an FR-4-like board (1850 kg/m^3, 22 GPa): density ratio
  // 4, stiffness ratio 9.
  Material steel = material("steel", 7850, 200e9, 0.29, std::nullopt);
  Material pcb = material("pcb", 1850, 22e9, 0.15, 0.02);
  Model m = sphere_on_plate(steel, pcb, 3e3, 0.4e-3, "fcc");
  auto o = run(m, long_runs() ? 0.8e-6 : 0.2e-6, "steel-pcb");
  EXPECT_LT(o.energy_error, 0.05);
  EXPECT_GT(o.closest, 0.2);
}

TEST(DemHardCases, TimeStepAt99PercentOfStableFor10000Steps) {
  Model m = demtest::add_body_model("fcc");
  std::mt19937 rng(7);
  std::normal_distribution<double> v(0.0, 1.0);  // 1 m/s thermal-like motion
  for (auto& u : m.particles.velocity) u = Vec3(v(rng), v(rng), v(rng));
  Simulation probe(m, create_effects(m, select_effects(m)));
  probe.compute_forces();
  m.run.dt = 0.99 * probe.stable_dt();
  const std::int64_t steps = 10000;
  auto o = run(m, static_cast<double>(steps) * *m.run.dt * (1 - 1e-9), "dt99");
  EXPECT_EQ(o.steps, steps);
  // Near the limit velocity Verlet's energy oscillates with an amplitude ~ (w dt/2)^2 /
  // (1 - (w dt/2)^2) of the energy of the highest modes, bounded but not small (~10 % here):
  // require it bounded (below 25 %) and not growing (the second half of the run no worse than
  // 1.5 times the first).
  EXPECT_LT(o.energy_error, 0.25);
  EXPECT_LT(o.late_error, 1.5 * o.early_error);
}
