// DEM effects in isolation: the bond law, the CSR topology, the stable time step against the
// analytic chain limit, failure bookkeeping, contact, and what an inactive effect costs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "../../verification/dem_lattice.hpp"
#include "dem/bond_failure.hpp"
#include "dem/bond_law.hpp"
#include "dem/bonds.hpp"
#include "dem/contact.hpp"
#include "dem/inference.hpp"
#include "dem/neighbour_grid.hpp"
#include "dem/shock.hpp"
#include "dem/topology.hpp"
#include "engine/simulation.hpp"

using namespace shard;
using namespace shard::dem;

namespace {

// A straight chain of n particles of mass m joined by springs k at spacing s along x.
Model chain(int n, double k, double m, double s) {
  Model model;
  model.materials.push_back(demtest::aluminium_6061());
  model.bodies.push_back(Body{});
  model.particles.resize(static_cast<std::size_t>(n));
  for (int a = 0; a < n; ++a) {
    auto i = static_cast<std::size_t>(a);
    model.particles.id[i] = a;
    model.particles.position[i] = Vec3(s * a, 0, 0);
    model.particles.mass[i] = m;
    model.particles.radius[i] = 0.5 * s;
    model.particles.volume[i] = s * s * s;
  }
  for (int a = 0; a + 1 < n; ++a) {
    model.bonds.i.push_back(a);
    model.bonds.j.push_back(a + 1);
    model.bonds.rest_length.push_back(s);
    model.bonds.stiffness.push_back(k);
    model.bonds.broken.push_back(0);
  }
  return model;
}

}  // namespace

TEST(BondLaw, IsHookeanInTensionAndMatchedInSlopeAtRest) {
  const double k = 2.0e5, r0 = 1e-4;
  for (double beta : {0.02, 0.32, 1.0}) {
    // Tension: T = k (r - r0) exactly.
    // (1.01 r0 - r0 loses about 1e-14 relative to cancellation.)
    EXPECT_NEAR(bond_response(k, r0, 1.01 * r0, beta).tension, k * 0.01 * r0, 1e-12 * k * 0.01 * r0);
    // Force and slope continuous at r0: compare the two one-sided differences of T; their
    // difference is O(h) (second derivative of the compression branch, (n + 1) beta k / r0),
    // so below 1e-4 relative at h = 1e-6 r0.
    double h = 1e-6 * r0;
    double left = (bond_response(k, r0, r0, beta).tension - bond_response(k, r0, r0 - h, beta).tension) / h;
    double right = (bond_response(k, r0, r0 + h, beta).tension - bond_response(k, r0, r0, beta).tension) / h;
    EXPECT_NEAR(left, k, 1e-4 * k) << "beta " << beta;
    EXPECT_NEAR(right, k, 1e-9 * k) << "beta " << beta;
  }
  // Compression at r = r0/2 (delta = 1/2, x = 2), n = 20:
  //   T = -k r0 [(1 - beta)/2 + (beta/20)(2^20 - 1)],  dT/dr = k [(1 - beta) + beta 2^21].
  static_assert(repulsion_exponent == 20);
  const double beta = 0.32;
  const double t = -k * r0 * ((1 - beta) * 0.5 + beta / 20.0 * (1048576.0 - 1.0));
  EXPECT_NEAR(bond_response(k, r0, 0.5 * r0, beta).tension, t, 1e-12 * std::abs(t));
  EXPECT_NEAR(bond_response(k, r0, 0.5 * r0, beta).stiffness, k * ((1 - beta) + beta * 2097152.0), 1e-9 * k);
}

TEST(BondLaw, EnergyIsTheIntegralOfTheTension) {
  const double k = 3.0e5, r0 = 2e-4;
  for (double beta : {0.02, 0.32, 1.0}) {
    // T = dU/dr: a centred difference of U agrees with T to O(h^2), 1e-6 relative at h = 1e-5 r0
    // (the relative error is ~ (n+1)(n+2)/6 (h/r)^2 < 1e-7 even at r = 0.3 r0).
    for (double r : {0.3 * r0, 0.7 * r0, 0.95 * r0, 1.02 * r0}) {
      double h = 1e-5 * r0;
      double dudr = (bond_energy(k, r0, r + h, beta) - bond_energy(k, r0, r - h, beta)) / (2 * h);
      double t = bond_response(k, r0, r, beta).tension;
      EXPECT_NEAR(dudr, t, 1e-6 * std::abs(t)) << "beta " << beta << ", r/r0 = " << r / r0;
    }
    EXPECT_DOUBLE_EQ(bond_energy(k, r0, r0, beta), 0.0);
    // The energy diverges as r -> 0 for any beta > 0, so no finite kinetic energy pushes a pair
    // through: beta (k r0^2/n) x^(n-1)/(n-1) at r = 0.1 r0 is 2e13 k r0^2 for beta = 0.02.
    EXPECT_GT(bond_energy(k, r0, 0.1 * r0, beta), 1e13 * k * r0 * r0) << "beta " << beta;
  }
}

TEST(ShockResponse, TheColdLatticeIsElasticAtSmallStrainAndMatchesTheHugoniot) {
  const double c = 6146;  // c_L of Al 6061-T6, m/s (reference-data.md)
  for (const char* lattice : {"fcc", "sc"}) {
    // Small strain: sigma = M eps (C11 of the calibration) and U_s -> c_L; the first
    // correction is O(eps), 1e-3 relative at eps = 1e-5 (the repulsion stiffens at O(eps)).
    ShockState weak = lattice_shock(lattice, c, 0.32, 1e-5);
    EXPECT_NEAR(weak.stress, 1e-5, 1e-3 * 1e-5) << lattice;
    EXPECT_NEAR(weak.shock_speed, c, 1e-3 * c) << lattice;
    // The share matches the Hugoniot at the match velocity (bisection to ~1e-16 in beta, so
    // U_s to 1e-9) and U_s grows with beta at a given u_p.
    Hugoniot h{5240, 1.40};
    double beta = repulsion_share(lattice, c, h);
    double u = hugoniot_match_velocity;
    EXPECT_NEAR(lattice_shock_at(lattice, c, beta, u).shock_speed, h.c0 + h.s * u, 1e-6 * (h.c0 + h.s * u)) << lattice;
    EXPECT_NEAR(lattice_shock_at(lattice, c, beta, u).particle_velocity, u, 1e-9 * u) << lattice;
    EXPECT_LT(lattice_shock_at(lattice, c, 0.5 * beta, u).shock_speed, h.c0 + h.s * u) << lattice;
  }
  // Al 6061-T6 on fcc: beta = 0.32 (docs/dem-calibration.md table), to the 3 digits printed there.
  EXPECT_NEAR(repulsion_share("fcc", c, Hugoniot{5240, 1.40}), 0.323, 0.0005);
}

TEST(BondTopology, OrdersPartnersByParticleId) {
  Model m = chain(4, 1.0, 1.0, 1.0);
  // Ids in reverse of the storage order, bonds listed in a scrambled order.
  m.particles.id = {30, 20, 10, 0};
  m.bonds.i = {1, 0, 2};
  m.bonds.j = {2, 1, 3};
  auto t = BondTopology::build(m);
  ASSERT_EQ(t.offset, (std::vector<std::int32_t>{0, 1, 3, 5, 6}));
  // Particle 1 (id 20): partners index 2 (id 10) before index 0 (id 30).
  EXPECT_EQ(t.partner[1], 2);
  EXPECT_EQ(t.partner[2], 0);
  EXPECT_EQ(t.bond[1], 0);
  EXPECT_EQ(t.bond[2], 1);
}

TEST(Bonds, StableTimeStepIsTheChainLimit) {
  // A uniform chain has omega_max -> 2 sqrt(k/m) (reference-data §4), dt = 1/sqrt(k/m);
  // the Gershgorin bound is exact for interior particles.
  const double k = 1.0e5, m = 1e-6;
  Model model = chain(50, k, m, 1e-4);
  BondsEffect bonds(model);
  EXPECT_NEAR(bonds.stable_dt(model), 1.0 / std::sqrt(k / m), 1e-12 / std::sqrt(k / m));
  // Compressed to r = r0/2 every bond stiffens by (1 - beta) + beta (r0/r)^(n+1), n = 20:
  // dt falls by the square root of that.
  for (std::size_t i = 0; i < model.particles.size(); ++i) model.particles.position[i] *= 0.5;
  model.particles.force.assign(model.particles.size(), Vec3::Zero());
  bonds.add_forces(model);
  const double beta = repulsion_share(model, 0), stiffening = (1 - beta) + beta * 2097152.0;
  EXPECT_NEAR(bonds.stable_dt(model), 1.0 / std::sqrt(stiffening * k / m), 1e-9 / std::sqrt(stiffening * k / m));
}

// omega_max^2 of the bonded lattice at rest, from below: the Rayleigh quotient of
// M^(-1/2) K M^(-1/2) after `iterations` power iterations from the mode in which the lattice
// planes x = n h move along x in antiphase (the top of the fcc and sc branches, q = (pi/h, 0, 0)).
// K y is the force the bonds give for a displacement eps y, over eps (the law is linear to
// ~1e-9 at that amplitude; at rest the forces are zero).
double lattice_omega2(Model model, double h, int iterations) {
  const std::size_t n = model.particles.size();
  const std::vector<Vec3> rest = model.particles.position;
  std::vector<Vec3> y(n);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (std::size_t i = 0; i < n; ++i)
    y[i] = Vec3((std::lround(rest[i].x() / h) % 2 == 0 ? 1.0 : -1.0) + noise(rng), noise(rng), noise(rng));
  BondsEffect bonds(model);
  const double eps = 1e-9 * h;
  double rayleigh = 0;
  for (int it = 0; it < iterations; ++it) {
    double norm2 = 0;
    for (const auto& v : y) norm2 += v.squaredNorm();
    for (auto& v : y) v /= std::sqrt(norm2);
    for (std::size_t i = 0; i < n; ++i)
      model.particles.position[i] = rest[i] + eps * y[i] / std::sqrt(model.particles.mass[i]);
    model.particles.force.assign(n, Vec3::Zero());
    bonds.add_forces(model);
    rayleigh = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3 ky = -model.particles.force[i] / (eps * std::sqrt(model.particles.mass[i]));
      rayleigh += ky.dot(y[i]);
      y[i] = ky;
    }
  }
  return rayleigh;
}

TEST(Bonds, StableTimeStepIsBelowTheLatticeLimit) {
  // For the infinite fcc and sc lattices (docs/dem.md, "Stable time step") omega_max^2 is 8 k/m
  // and 12 k/m, and the Gershgorin sum gives 24 and 36 k/m: its step is 1/sqrt(3) = 0.577 of the
  // limit. A 6 x 6 x 6 cube with free faces has its largest frequency a little below the
  // infinite lattice's (0.97 of it by 300 power iterations on the bonds' own forces): the
  // bound must stay above it (stability), here by the factor 1.7-1.9.
  for (const char* lattice : {"fcc", "sc"}) {
    Model model = demtest::add_body_model(lattice);
    BondsEffect bonds(model);
    const double omega2_bound = std::pow(2.0 / bonds.stable_dt(model), 2);
    const double k_over_m = model.bonds.stiffness[0] / model.particles.mass[0];
    EXPECT_NEAR(omega2_bound / k_over_m, std::string(lattice) == "fcc" ? 24.0 : 36.0, 1e-9) << lattice;
    const double ratio = std::sqrt(lattice_omega2(model, 1e-4, 300) / omega2_bound);
    EXPECT_LT(ratio, 1.0 / std::sqrt(3.0)) << lattice;
    EXPECT_GT(ratio, 0.95 / std::sqrt(3.0)) << lattice;
    std::printf("%s: omega_max / bound = %.4f\n", lattice, ratio);
  }
}

TEST(Bonds, ForcesAreEqualAndOppositeAndSumToZero) {
  Model model = demtest::add_body_model("fcc");
  for (auto& x : model.particles.position) x += 1e-6 * Vec3(std::sin(1e4 * x[0]), std::cos(2e4 * x[1]), 0.3);
  model.particles.force.assign(model.particles.size(), Vec3::Zero());
  BondsEffect bonds(model);
  bonds.add_forces(model);
  Vec3 sum = Vec3::Zero();
  double scale = 0;
  for (const auto& f : model.particles.force) {
    sum += f;
    scale = std::max(scale, f.norm());
  }
  EXPECT_GT(scale, 0.0);
  // Gathered pair forces cancel to round-off (1e-12 of the largest force times the count).
  EXPECT_LT(sum.norm(), 1e-12 * scale * static_cast<double>(model.particles.size()));
}

TEST(BondFailure, BreaksAtTheCriticalStretchAndBooksTheEnergy) {
  const double k = 1.0e5, s = 1e-4;
  Model model = chain(3, k, 1e-6, s);
  model.materials[0].failure_stretch = 0.01;
  // Bond 0 stretched 1.5 % (breaks), bond 1 0.5 % (holds).
  model.particles.position[1] = Vec3(1.015 * s, 0, 0);
  model.particles.position[2] = Vec3(1.015 * s + 1.005 * s, 0, 0);
  ASSERT_TRUE(needs_bond_failure(model));
  BondFailureEffect failure(model);
  failure.add_forces(model);
  EXPECT_EQ(model.bonds.broken, (std::vector<std::uint8_t>{1, 0}));
  std::vector<EnergyTerm> terms;
  std::vector<Counter> counters;
  failure.report(model, terms, counters);
  ASSERT_EQ(terms.size(), 1u);
  double stretch = 0.015 * s;
  EXPECT_NEAR(terms[0].value, 0.5 * k * stretch * stretch, 1e-9 * 0.5 * k * stretch * stretch);
  EXPECT_EQ(counters[0].value, 1.0);
  // Idempotent: evaluating the same state again breaks nothing more (restart identity).
  failure.add_forces(model);
  terms.clear();
  counters.clear();
  failure.report(model, terms, counters);
  EXPECT_EQ(counters[0].value, 1.0);
}

TEST(Inference, FollowsTheRulesOfTheDesign) {
  Model one = demtest::add_body_model("fcc");
  EXPECT_TRUE(needs_bonds(one));
  EXPECT_FALSE(needs_bond_failure(one));  // no failure stretch
  EXPECT_FALSE(needs_contact(one));       // one body, no failure
  one.materials[0].failure_stretch = 0.02;
  EXPECT_TRUE(needs_bond_failure(one));
  EXPECT_TRUE(needs_contact(one));        // broken neighbours will touch
}

TEST(Contact, ASceneWithoutContactBuildsNoNeighbourGrid) {
  auto before = NeighbourGrid::constructed();
  Model m = demtest::add_body_model("fcc");
  ASSERT_FALSE(needs_contact(m));
  std::vector<std::unique_ptr<Effect>> effects;
  effects.push_back(std::make_unique<BondsEffect>(m));
  Simulation sim(m, std::move(effects));
  sim.compute_forces();
  for (int k = 0; k < 10; ++k) sim.step(0.5 * sim.stable_dt());
  EXPECT_EQ(NeighbourGrid::constructed(), before);
  ContactEffect contact(m);
  EXPECT_EQ(NeighbourGrid::constructed(), before + 1);
}

// The grid visits every point of the 27 cells around a position exactly once and no other:
// dense (a compact block), hashed (clusters spread over metres) and hashed into a table so
// small that rows collide and runs wrap around its end (the fallback path).
TEST(NeighbourGrid, VisitsEachPointOfThe27CellsOnce) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  const double cell = 1e-3;
  auto check = [&](const std::vector<Vec3>& points, bool dense) {
    NeighbourGrid grid;
    grid.build(points, cell);
    EXPECT_EQ(grid.dense(), dense);
    Vec3 lo = points.front();
    for (const Vec3& x : points) lo = lo.cwiseMin(x);
    auto cell_of = [&](const Vec3& x) {
      return std::array<std::int64_t, 3>{static_cast<std::int64_t>(std::floor((x[0] - lo[0]) / cell)),
                                         static_cast<std::int64_t>(std::floor((x[1] - lo[1]) / cell)),
                                         static_cast<std::int64_t>(std::floor((x[2] - lo[2]) / cell))};
    };
    std::size_t wrong = 0, visits = 0;
    for (std::size_t q = 0; q < points.size(); q += 7) {
      const auto c = cell_of(points[q]);
      std::vector<int> seen(points.size(), 0);
      grid.for_each_near(points[q], [&](std::int32_t j) { ++seen[static_cast<std::size_t>(j)]; });
      for (std::size_t j = 0; j < points.size(); ++j) {
        const auto cj = cell_of(points[j]);
        bool near = true;
        for (int a = 0; a < 3; ++a)
          near = near && std::abs(cj[static_cast<std::size_t>(a)] - c[static_cast<std::size_t>(a)]) <= 1;
        // A hashed grid may also visit points of colliding cells (each once), never miss one.
        if ((near && seen[j] != 1) || seen[j] > 1 || (dense && !near && seen[j] != 0)) ++wrong;
        visits += static_cast<std::size_t>(seen[j]);
      }
    }
    EXPECT_EQ(wrong, 0u);
    EXPECT_GT(visits, points.size() / 7);
  };
  std::vector<Vec3> block;
  for (int k = 0; k < 2000; ++k) block.emplace_back(5e-3 * u(rng), 5e-3 * u(rng), 5e-3 * u(rng));
  check(block, true);
  std::vector<Vec3> clusters;
  for (int k = 0; k < 2000; ++k) {
    const double x0 = (k % 10) * 0.7;  // ten clusters 0.7 m apart along x
    clusters.emplace_back(x0 + 4e-3 * u(rng), 4e-3 * u(rng) + 0.3 * (k % 3), 4e-3 * u(rng));
  }
  check(clusters, false);
  std::vector<Vec3> few;  // 40 points: a table of 64 buckets
  for (int k = 0; k < 40; ++k)
    few.emplace_back((k % 5) * 0.9 + 3e-3 * u(rng), (k % 4) * 0.5 + 3e-3 * u(rng), 3e-3 * u(rng));
  check(few, false);
}

TEST(Contact, ForcesDoNotDependOnWhenTheListWasRebuilt) {
  // Two bodies pressed together; the same final state evaluated by an effect whose list was
  // built at the start and by one built fresh must give the same bits.
  Model m;
  m.materials.push_back(demtest::aluminium_6061());
  double s = 1e-4;
  demtest::add_body(m, demtest::box_body("a", "sc", s, Vec3(0, 0, 0), Vec3(4e-4, 4e-4, 3e-4)));
  demtest::add_body(m, demtest::box_body("b", "sc", s, Vec3(0.3e-4, 0.2e-4, 3.9e-4), Vec3(4e-4, 4e-4, 7e-4)));
  m.particles.force.assign(m.particles.size(), Vec3::Zero());
  ContactEffect early(m);
  early.add_forces(m);  // list built here
  // Move every particle by less than half the skin (no rebuild), then evaluate.
  for (std::size_t i = 0; i < m.particles.size(); ++i)
    m.particles.position[i] += 0.2 * s * Vec3(0.3 * std::sin(static_cast<double>(i)), 0.2, m.particles.body[i] == 1 ? -0.4 : 0.1);
  m.particles.force.assign(m.particles.size(), Vec3::Zero());
  early.add_forces(m);
  EXPECT_EQ(early.rebuilds(), 1);
  auto f_early = m.particles.force;
  m.particles.force.assign(m.particles.size(), Vec3::Zero());
  ContactEffect fresh(m);
  fresh.add_forces(m);
  ASSERT_EQ(fresh.rebuilds(), 1);
  double max_f = 0;
  for (const auto& f : f_early) max_f = std::max(max_f, f.norm());
  EXPECT_GT(max_f, 0.0);  // the bodies do touch
  EXPECT_EQ(std::memcmp(f_early.data(), m.particles.force.data(), f_early.size() * sizeof(Vec3)), 0);
}

TEST(Contact, PartialRebuildsGiveTheForcesOfAFreshList) {
  // A sphere at 2 km/s into a plate: the sphere's particles are searched again as they move
  // while the plate keeps most of its lists. At every check the contact forces must equal,
  // bit for bit, those of an effect that builds its list from scratch at that state.
  Model m = demtest::sphere_on_plate({.name = "partial-rebuilds", .failure_stretch = 0.02, .spacing = 1e-4,
                                      .half_side = 1.5e-3, .thickness = 0.4e-3, .radius = 0.3e-3, .gap = 0.1e-3,
                                      .speed = 2000, .offset = 0.02e-3});
  std::vector<std::unique_ptr<Effect>> effects;
  effects.push_back(std::make_unique<BondFailureEffect>(m));
  effects.push_back(std::make_unique<BondsEffect>(m));
  effects.push_back(std::make_unique<ContactEffect>(m));
  auto* contact = dynamic_cast<ContactEffect*>(effects.back().get());
  Simulation sim(m, std::move(effects));
  sim.compute_forces();
  int compared = 0;
  for (int step = 1; step <= 240; ++step) {
    sim.step(0.5 * sim.stable_dt());
    if (step % 20 != 0) continue;
    m.particles.force.assign(m.particles.size(), Vec3::Zero());
    contact->add_forces(m);
    auto kept = m.particles.force;
    m.particles.force.assign(m.particles.size(), Vec3::Zero());
    ContactEffect fresh(m);
    fresh.add_forces(m);
    EXPECT_EQ(std::memcmp(kept.data(), m.particles.force.data(), kept.size() * sizeof(Vec3)), 0) << "step " << step;
    ++compared;
    sim.compute_forces();
  }
  EXPECT_EQ(compared, 12);
  EXPECT_GT(contact->partial_rebuilds(), 5);
  std::vector<EnergyTerm> terms;
  std::vector<Counter> counters;
  contact->report(m, terms, counters);
  EXPECT_GT(counters[0].value, 0.0);  // contacts exist at the end
  std::printf("full rebuilds %lld, partial %lld\n", static_cast<long long>(contact->rebuilds()),
              static_cast<long long>(contact->partial_rebuilds()));
}

TEST(Contact, TwoMovingParticlesSearchedAtDifferentStepsKeepTheirPair) {
  // Two particles that move (beyond a quarter of the skin since the full rebuild) are searched
  // again at steps of their own. Between its searches a particle moves at most the re-search
  // distance d from where it was last searched, so since the *later* search of a pair the
  // other one may have moved 2 d (back through its own search point and beyond): the pair
  // closes by at most 3 d, which must not exceed the skin (d = skin / 3). Here k swings back
  // by just under half the skin, which a re-search distance of half the skin let through:
  // at the third evaluation the two touch with neither in the other's list.
  Model m;
  m.scene_name = "swing";
  m.scene_text = "version: 1\n";
  m.materials = {demtest::aluminium_6061(0.02)};
  demtest::add_body(m, demtest::box_body("b", "sc", 1e-4, Vec3(0, 0, 0), Vec3(1e-3, 1e-4, 0)));
  m.bonds = Bonds{};
  const double r = m.particles.radius[0];
  ASSERT_GE(m.particles.size(), 12u);  // two moving ones stay below a quarter: no full rebuild
  for (std::size_t p = 2; p < m.particles.size(); ++p)
    m.particles.position[p] = Vec3(10.0 * r * static_cast<double>(p), 100.0 * r, 0);  // at rest, apart
  auto& x = m.particles.position;
  ContactEffect contact(m);  // skin = r
  auto evaluate = [&](double xi, double xk) {
    x[0] = Vec3(xi * r, 0, 0);
    x[1] = Vec3(xk * r, 0, 0);
    m.particles.force.assign(m.particles.size(), Vec3::Zero());
    contact.add_forces(m);
    auto kept = m.particles.force;
    m.particles.force.assign(m.particles.size(), Vec3::Zero());
    ContactEffect fresh(m);
    fresh.add_forces(m);
    return std::memcmp(kept.data(), m.particles.force.data(), kept.size() * sizeof(Vec3)) == 0;
  };
  EXPECT_TRUE(evaluate(0.0, 4.0));    // the full rebuild: 4 r apart, no pair
  EXPECT_TRUE(evaluate(0.0, 4.3));    // k moves 0.3 r: searched, i out of reach (2 r + skin)
  EXPECT_TRUE(evaluate(1.59, 4.79));  // k 0.49 r further; i moves and is searched, 3.2 r apart
  EXPECT_TRUE(evaluate(2.08, 3.81));  // k swings back 0.98 r, i 0.49 r on: 1.73 r, touching
  EXPECT_GT((x[1] - x[0]).norm(), 0.0);
  EXPECT_EQ(contact.rebuilds(), 1);
  m.particles.force.assign(m.particles.size(), Vec3::Zero());
  contact.add_forces(m);
  EXPECT_NE(m.particles.force[0].norm(), 0.0) << "the pair touches";
}

TEST(Contact, AWiderSkinInAnExpandingCloudKeepsTheForcesOfAFreshList) {
  // An unbonded block flying apart (v = x / 2 us from its centre, plus a random jitter that
  // makes pairs meet): every particle moves, full rebuilds come every few steps and the skin
  // widens to 1.6 R_max. The forces must still be those of a list built from scratch.
  Model m;
  m.scene_name = "expanding";
  m.scene_text = "version: 1\n";
  m.materials = {demtest::aluminium_6061(0.02)};
  demtest::add_body(m, demtest::box_body("block", "sc", 1e-4, Vec3(-0.6e-3, -0.6e-3, -0.6e-3), Vec3(0.6e-3, 0.6e-3, 0.6e-3)));
  m.bonds = Bonds{};
  std::mt19937 rng(3);
  std::normal_distribution<double> jitter(0.0, 20.0);
  for (std::size_t i = 0; i < m.particles.size(); ++i)
    m.particles.velocity[i] = m.particles.position[i] / 2e-6 + Vec3(jitter(rng), jitter(rng), jitter(rng));
  std::vector<std::unique_ptr<Effect>> effects;
  effects.push_back(std::make_unique<ContactEffect>(m));
  auto* contact = dynamic_cast<ContactEffect*>(effects.back().get());
  Simulation sim(m, std::move(effects));
  sim.compute_forces();
  const double r_max = m.particles.radius[0];
  int compared = 0, wide = 0, touching = 0;
  for (int step = 1; step <= 300; ++step) {
    sim.step(0.5 * sim.stable_dt());
    if (step % 10 != 0) continue;
    auto kept = m.particles.force;
    m.particles.force.assign(m.particles.size(), Vec3::Zero());
    ContactEffect fresh(m);
    fresh.add_forces(m);
    EXPECT_EQ(std::memcmp(kept.data(), m.particles.force.data(), kept.size() * sizeof(Vec3)), 0) << "step " << step;
    m.particles.force = kept;
    for (const Vec3& f : kept) touching += f.squaredNorm() > 0 ? 1 : 0;
    ++compared;
    if (contact->skin() > 1.5 * r_max) ++wide;
  }
  EXPECT_EQ(compared, 30);
  EXPECT_GT(wide, 10) << "the skin should widen in the cloud";
  EXPECT_GT(touching, 0) << "pairs should meet";
  std::printf("full rebuilds %lld, partial %lld, checks with the wide skin %d\n",
              static_cast<long long>(contact->rebuilds()), static_cast<long long>(contact->partial_rebuilds()), wide);
}

TEST(Bonds, FailureDecidedInTheForcePassMatchesTheSeparatePass) {
  // A 2 km/s sphere into a plate, run twice: bond_failure making its own pass before the bond
  // forces, and the bond pass deciding failure itself (as the registry links the two). The
  // broken flags, the booked energy and every position must agree bit for bit.
  Model base = demtest::sphere_on_plate({.name = "failure-in-pass", .failure_stretch = 0.02, .spacing = 1e-4,
                                         .half_side = 1e-3, .thickness = 0.4e-3, .radius = 0.3e-3, .gap = 0.05e-3,
                                         .speed = 2000, .offset = 0.02e-3});
  Model separate = base, fused = base;
  auto run = [](Model& m, bool decide_in_pass) {
    std::vector<std::unique_ptr<Effect>> effects;
    auto failure = std::make_unique<BondFailureEffect>(m);
    auto bonds = std::make_unique<BondsEffect>(m, decide_in_pass ? failure.get() : nullptr);
    effects.push_back(std::move(failure));
    effects.push_back(std::move(bonds));
    effects.push_back(std::make_unique<ContactEffect>(m));
    Simulation sim(m, std::move(effects));
    sim.compute_forces();
    for (int step = 0; step < 150; ++step) sim.step(0.5 * sim.stable_dt());
    return sim.ledger();
  };
  Ledger a = run(separate, false);
  Ledger b = run(fused, true);
  EXPECT_GT(a.value("broken_bonds"), 10.0);  // the impact does break bonds
  EXPECT_EQ(a.value("broken_bonds"), b.value("broken_bonds"));
  EXPECT_EQ(a.value("dissipated"), b.value("dissipated"));
  EXPECT_EQ(separate.bonds.broken, fused.bonds.broken);
  ASSERT_EQ(separate.particles.size(), fused.particles.size());
  EXPECT_EQ(std::memcmp(separate.particles.position.data(), fused.particles.position.data(),
                        separate.particles.size() * sizeof(Vec3)),
            0);
}

TEST(Bonds, EachBondOnceGivesTheBitsOfTheGatherFromBothEnds) {
  // The same strained lattice twice: with ids increasing along the index (each bond evaluated
  // once, its force sent to both ends) and with two appended unbonded particles whose ids are
  // out of order (every bond gathered from both ends). The terms and their partner-id order are
  // the same, so every force and the time-step bound must agree bit for bit.
  Model once = demtest::add_body_model("fcc");
  const double s = 1e-4;
  for (std::size_t i = 0; i < once.particles.size(); ++i) {
    auto a = static_cast<double>(i);
    once.particles.position[i] += 0.04 * s * Vec3(std::sin(a), std::cos(1.7 * a), std::sin(2.3 * a));
  }
  std::size_t n = once.particles.size();
  once.particles.resize(n + 2);
  for (std::size_t k = n; k < n + 2; ++k) {
    once.particles.position[k] = Vec3(1.0, static_cast<double>(k), 0);  // far from everything
    once.particles.radius[k] = once.particles.radius[0];
    once.particles.mass[k] = once.particles.mass[0];
    once.particles.volume[k] = once.particles.volume[0];
  }
  Model gathered = once;
  once.particles.id[n] = once.particles.id[n - 1] + 1;
  once.particles.id[n + 1] = once.particles.id[n - 1] + 2;
  gathered.particles.id[n] = gathered.particles.id[n - 1] + 2;
  gathered.particles.id[n + 1] = gathered.particles.id[n - 1] + 1;
  BondsEffect a(once), b(gathered);
  once.particles.force.assign(n + 2, Vec3::Zero());
  gathered.particles.force.assign(n + 2, Vec3::Zero());
  a.add_forces(once);
  b.add_forces(gathered);
  double largest = 0;
  for (const auto& f : once.particles.force) largest = std::max(largest, f.norm());
  EXPECT_GT(largest, 0.0);  // the lattice is strained
  EXPECT_EQ(std::memcmp(once.particles.force.data(), gathered.particles.force.data(), (n + 2) * sizeof(Vec3)), 0);
  EXPECT_EQ(a.stable_dt(once), b.stable_dt(gathered));
}
