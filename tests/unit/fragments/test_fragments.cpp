// Fragment extraction on synthetic models whose fragments are known: counts, masses,
// characteristic lengths, areas, velocities, and conservation of mass and momentum.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <numbers>
#include <random>

#include "fragments/catalogue.hpp"
#include "fragments/components.hpp"
#include "fragments/shape.hpp"
#include "synthetic.hpp"

using namespace shard;
using namespace shard::testing;
using fragments::Catalogue;

namespace {
constexpr double pi = std::numbers::pi;
constexpr double s = 1e-3;  // lattice spacing, m
// Sums of a few hundred doubles agree to round-off: 1e-12 relative is ~10^4 ulp.
constexpr double roundoff = 1e-12;

Catalogue extract(const Model& m, std::int64_t min_particles = 27) {
  fragments::Options options;
  options.min_particles = min_particles;
  return fragments::extract(m, options, "synthetic");
}
}  // namespace

TEST(UnionFind, JoinsAndCountsComponents) {
  fragments::DisjointSets sets(6);
  EXPECT_TRUE(sets.unite(0, 1));
  EXPECT_TRUE(sets.unite(4, 5));
  EXPECT_TRUE(sets.unite(1, 5));
  EXPECT_FALSE(sets.unite(0, 4));
  EXPECT_EQ(sets.find(0), sets.find(4));
  EXPECT_NE(sets.find(2), sets.find(3));
}

TEST(Fragments, IntactCubeIsOneFragmentWithSteinerArea) {
  Model m = empty_model();
  const int n = 5;
  add_block(m, n, n, n, s, Vec3::Zero());
  auto c = extract(m);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.n_particles[0], n * n * n);
  EXPECT_NEAR(c.mass[0], n * n * n * aluminium_density * s * s * s, roundoff * c.mass[0]);
  EXPECT_TRUE(c.resolved[0]);
  // Hull of the centres: a cube of side a = (n-1)s; with the balls of radius r = s/2 its
  // surface is 6a² + 6πar + 4πr² (Steiner formula for a cube: M = 3πa). Exact up to round-off.
  const double a = (n - 1) * s, r = 0.5 * s;
  EXPECT_NEAR(c.area[0], 0.25 * (6 * a * a + 6 * pi * a * r + 4 * pi * r * r), roundoff * c.area[0]);
  EXPECT_NEAR(c.area_to_mass[0], c.area[0] / c.mass[0], roundoff * c.area_to_mass[0]);
  // X of the balls: the centres' space diagonal plus one diameter.
  EXPECT_NEAR(c.extents[0].x(), std::sqrt(3.0) * a + s, roundoff * a);
}

TEST(Fragments, RodHasExactExtentsAndCapsuleArea) {
  Model m = empty_model();
  const int n = 12;
  add_block(m, n, 1, 1, s, Vec3(0.1, -0.2, 0.3));
  auto c = extract(m);
  ASSERT_EQ(c.size(), 1u);
  // A line of n balls of diameter s: X = n s, Y = Z = s; L_c = (n + 2) s / 3, exact.
  EXPECT_NEAR(c.extents[0].x(), n * s, roundoff * s);
  EXPECT_NEAR(c.extents[0].y(), s, roundoff * s);
  EXPECT_NEAR(c.extents[0].z(), s, roundoff * s);
  EXPECT_NEAR(c.lc[0], (n + 2) * s / 3, roundoff * s);
  // Capsule of length L = (n-1)s and radius r: mean projected area π r² + π r L / 2.
  const double r = 0.5 * s, length = (n - 1) * s;
  EXPECT_NEAR(c.area[0], pi * r * r + 0.5 * pi * r * length, roundoff * c.area[0]);
  EXPECT_FALSE(c.resolved[0]);  // 12 < 27 particles
}

TEST(Fragments, FlatPlateOneParticleThick) {
  Model m = empty_model();
  const int n = 6;
  add_block(m, n, n, 1, s, Vec3::Zero());
  auto c = extract(m);
  ASSERT_EQ(c.size(), 1u);
  // Flat hull (square of side a): S = 2a² + π r P + 4π r², P = 4a.
  const double a = (n - 1) * s, r = 0.5 * s;
  EXPECT_NEAR(c.area[0], 0.25 * (2 * a * a + 4 * pi * r * a + 4 * pi * r * r), roundoff * c.area[0]);
  // Against the solid plate n s × n s × s: each extent within one particle diameter s
  // (the balls lie inside the plate and contain the plate shrunk by s/2 per face).
  Vec3 ideal = nasa_extents_of_corners(box_corners(Vec3(n * s, n * s, s)));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.extents[0][k], ideal[k], s) << "extent " << k;
}

TEST(Fragments, CubeCutByBrokenPlanesGivesFourBlocks) {
  Model m = empty_model();
  const int n = 8;
  add_block(m, n, n, n, s, Vec3::Zero());
  cut(m, Vec3::UnitX(), 2.5 * s);  // slabs of 3 and 5 particles along x
  cut(m, Vec3::UnitY(), 3.5 * s);  // 4 and 4 along y
  auto c = extract(m);
  ASSERT_EQ(c.size(), 4u);
  // Ordered by decreasing mass: two 5×4×8 blocks, then two 3×4×8 blocks.
  const std::int64_t big = 5 * 4 * 8, small = 3 * 4 * 8;
  EXPECT_EQ(c.n_particles, (std::vector<std::int64_t>{big, big, small, small}));
  const double cell = aluminium_density * s * s * s;
  for (std::size_t f = 0; f < 4; ++f)
    EXPECT_NEAR(c.mass[f], static_cast<double>(c.n_particles[f]) * cell, roundoff * c.mass[f]);
  // The big blocks' centre: x from 3s to 7s, so centre x = 5s; y either 1.5s or 5.5s.
  EXPECT_NEAR(c.center[0].x(), 5 * s, roundoff);
  EXPECT_NEAR(c.center[2].x(), 1 * s, roundoff);
  // L_c within one diameter s of the ideal solid block's NASA L_c (see FlatPlate).
  Vec3 ideal_big = nasa_extents_of_corners(box_corners(Vec3(5 * s, 4 * s, 8 * s)));
  Vec3 ideal_small = nasa_extents_of_corners(box_corners(Vec3(3 * s, 4 * s, 8 * s)));
  EXPECT_NEAR(c.lc[0], ideal_big.sum() / 3, s);
  EXPECT_NEAR(c.lc[3], ideal_small.sum() / 3, s);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(c.extents[1][k], ideal_big[k], s);
  // Every particle carries its fragment; particle 0 (corner at the origin) is in a small one.
  EXPECT_GE(c.particle_fragment[0], 2);
  std::vector<std::int64_t> counted(4, 0);
  for (Index f : c.particle_fragment) ++counted[f];
  EXPECT_EQ(counted, c.n_particles);
}

TEST(Fragments, BrokenBondsLeaveSingletonsOfOneDiameter) {
  Model m = empty_model();
  add_block(m, 3, 3, 3, s, Vec3::Zero());
  std::fill(m.bonds.broken.begin(), m.bonds.broken.end(), 1);
  auto c = extract(m);
  ASSERT_EQ(c.size(), 27u);
  const double r = 0.5 * s;
  for (std::size_t f = 0; f < c.size(); ++f) {
    EXPECT_EQ(c.n_particles[f], 1);
    EXPECT_NEAR(c.lc[f], s, roundoff * s);                     // a ball: X = Y = Z = 2r
    EXPECT_NEAR(c.area[f], pi * r * r, roundoff * c.area[f]);  // its cross-section
    EXPECT_FALSE(c.resolved[f]);
  }
  // Singletons keep particle order on equal masses.
  EXPECT_EQ(c.particle_fragment[0], 0);
  EXPECT_EQ(c.particle_fragment[26], 26);
}

TEST(Fragments, TwoAndThreeParticleFragments) {
  Model m = empty_model();
  add_block(m, 2, 1, 1, s, Vec3::Zero());
  add_block(m, 3, 1, 1, s, Vec3(0, 5 * s, 0));
  // Bend the triangle: move the third particle of the 3-rod off the axis into an L.
  m.particles.position[4] = Vec3(s, 6 * s, 0);
  auto c = extract(m);
  ASSERT_EQ(c.size(), 2u);
  const double r = 0.5 * s;
  // Three particles at (0,5s), (s,5s), (s,6s): right triangle with legs s. Flat hull:
  // S = 2A + π r P + 4π r², A = s²/2, P = (2 + √2) s.
  EXPECT_NEAR(c.area[0], 0.25 * (s * s + pi * r * (2 + std::sqrt(2.0)) * s + 4 * pi * r * r), roundoff * c.area[0]);
  // X = hypotenuse √2 s + s; Y = triangle height over the hypotenuse s/√2 + s; Z = s.
  EXPECT_NEAR(c.extents[0].x(), std::sqrt(2.0) * s + s, roundoff * s);
  EXPECT_NEAR(c.extents[0].y(), s / std::sqrt(2.0) + s, roundoff * s);
  EXPECT_NEAR(c.extents[0].z(), s, roundoff * s);
  // Pair: capsule with L = s.
  EXPECT_NEAR(c.area[1], pi * r * r + 0.5 * pi * r * s, roundoff * c.area[1]);
  EXPECT_NEAR(c.lc[1], (2 * s + s + s) / 3, roundoff * s);
}

TEST(Fragments, VelocitiesAndDeltaVRelativeToParentBody) {
  Model m = empty_model(2);
  m.bodies[0].velocity = Vec3(0, 0, -5260);  // projectile
  add_block(m, 4, 4, 4, s, Vec3::Zero(), 0);
  add_block(m, 4, 4, 2, s, Vec3(0, 0, -4 * s), 1, 1);  // target at rest
  cut(m, Vec3::UnitX(), 1.5 * s);
  // After the "impact": each half of the projectile and the target move rigidly.
  const Vec3 v_left(-300, 20, -4000), v_right(250, 0, -4100), v_target(0, 0, -150);
  for (std::size_t k = 0; k < m.particles.size(); ++k) {
    const auto& x = m.particles.position[k];
    if (m.particles.body[k] == 1)
      m.particles.velocity[k] = v_target;
    else
      m.particles.velocity[k] = x.x() < 1.5 * s ? v_left : v_right;
  }
  auto c = extract(m);
  ASSERT_EQ(c.size(), 4u);  // the cut also splits the target
  for (std::size_t f = 0; f < c.size(); ++f) {
    Vec3 expected = c.body[f] == 1 ? v_target : (c.center[f].x() < 1.5 * s ? v_left : v_right);
    Vec3 parent = m.bodies[c.body[f]].velocity;
    EXPECT_NEAR((c.velocity[f] - expected).norm(), 0, roundoff * 5260);
    EXPECT_NEAR(c.delta_v[f], (expected - parent).norm(), roundoff * 5260);
    EXPECT_EQ(c.material[f], c.body[f]);
  }
}

TEST(Fragments, FragmentSpanningTwoBodiesTakesTheHeavierAsOrigin) {
  Model m = empty_model(2);
  m.bodies[1].velocity = Vec3(100, 0, 0);
  add_block(m, 2, 2, 2, s, Vec3::Zero(), 0, 0);       // 8 aluminium particles
  add_block(m, 1, 2, 2, s, Vec3(2 * s, 0, 0), 1, 1);  // 4 steel particles, heavier in total
  m.bonds.i.push_back(1);
  m.bonds.j.push_back(8);
  m.bonds.rest_length.push_back(s);
  m.bonds.stiffness.push_back(1e5);
  m.bonds.broken.push_back(0);
  auto c = extract(m);
  ASSERT_EQ(c.size(), 1u);
  // 4 · 7830 > 8 · 2703: the steel body is the origin.
  EXPECT_EQ(c.body[0], 1);
  EXPECT_EQ(c.material[0], 1);
  // The parent velocity is the mass-weighted initial velocity of the fragment's particles:
  // v_parent = (m_steel · 100) / m_total; the particles now move with the body velocities
  // they started with, so Δv = 0.
  EXPECT_NEAR(c.delta_v[0], 0, 1e-12);
}

TEST(Fragments, MassAndMomentumConservedToRoundOff) {
  Model m = empty_model(2);
  add_block(m, 10, 10, 6, s, Vec3::Zero(), 0);
  add_block(m, 5, 5, 5, s, Vec3(0, 0, 7 * s), 1, 1);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> speed(-3000, 3000);
  // 20 % intact bonds: below the simple-cubic bond-percolation threshold (0.249), so many fragments.
  std::bernoulli_distribution breaks(0.8);
  for (auto& v : m.particles.velocity) v = Vec3(speed(rng), speed(rng), speed(rng));
  for (auto& b : m.bonds.broken) b = breaks(rng) ? 1 : 0;
  auto c = extract(m, 3);
  double particle_mass = 0, fragment_mass = 0;
  Vec3 particle_momentum = Vec3::Zero(), fragment_momentum = Vec3::Zero();
  for (std::size_t k = 0; k < m.particles.size(); ++k) {
    particle_mass += m.particles.mass[k];
    particle_momentum += m.particles.mass[k] * m.particles.velocity[k];
  }
  std::int64_t particles = 0;
  for (std::size_t f = 0; f < c.size(); ++f) {
    fragment_mass += c.mass[f];
    fragment_momentum += c.mass[f] * c.velocity[f];
    particles += c.n_particles[f];
  }
  EXPECT_GT(c.size(), 200u);
  EXPECT_EQ(particles, static_cast<std::int64_t>(m.particles.size()));
  EXPECT_NEAR(fragment_mass, particle_mass, roundoff * particle_mass);
  // Momentum of 725 particles at up to 3 km/s: compare with the sum of |m v| as scale.
  double scale = 0;
  for (std::size_t k = 0; k < m.particles.size(); ++k) scale += m.particles.mass[k] * m.particles.velocity[k].norm();
  EXPECT_NEAR((fragment_momentum - particle_momentum).norm(), 0, roundoff * scale);
  // Sorted by decreasing mass.
  EXPECT_TRUE(std::is_sorted(c.mass.rbegin(), c.mass.rend()));
}

TEST(Fragments, LabelsDoNotDependOnBondOrder) {
  Model m = empty_model();
  add_block(m, 6, 6, 3, s, Vec3::Zero());
  std::mt19937_64 rng(7);
  std::bernoulli_distribution breaks(0.5);
  for (auto& b : m.bonds.broken) b = breaks(rng) ? 1 : 0;
  auto reference = extract(m);
  // Reverse the bond list (as another rank count would store it).
  Model shuffled = m;
  std::reverse(shuffled.bonds.i.begin(), shuffled.bonds.i.end());
  std::reverse(shuffled.bonds.j.begin(), shuffled.bonds.j.end());
  std::reverse(shuffled.bonds.broken.begin(), shuffled.bonds.broken.end());
  auto other = extract(shuffled);
  EXPECT_EQ(other.particle_fragment, reference.particle_fragment);
  EXPECT_EQ(other.lc, reference.lc);
}

TEST(FemFragments, BarTornInTwoGivesTwoPiecesWithTheMassOfTheirNodes) {
  // Five 1 mm elements along x, the middle one eroded: two pieces of two elements each. The
  // eroded element's mass stays on its nodes (fem/erosion.hpp), so each piece carries its two
  // elements and half of the eroded one, 2.5 rho h^3, with its centre at (0 + 2 h 2 + 2 h 2)/5 =
  // 1.2 h from its free end (node planes weighted 1, 2, 2).
  const double h = 1e-3, rho = aluminium_density, element = rho * h * h * h;
  Model m = empty_model();
  add_bar_mesh(m, 5, h, Vec3::Zero());
  m.mesh.eroded[2] = 1;
  const Vec3 v_left(-200, 0, 10), v_right(300, 5, 0);
  for (std::size_t k = 0; k < m.mesh.node_count(); ++k)
    m.mesh.node_velocity[k] = m.mesh.node_position[k].x() < 2.5 * h ? v_left : v_right;
  auto c = extract(m);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c.eroded_node_mass, 0.0);
  // The NASA extents of a 2h x h x h box from its corners by brute force (synthetic.hpp), balls of radius 0.
  const Vec3 extents = nasa_extents_of_corners(box_corners(Vec3(2 * h, h, h)));
  for (std::size_t f = 0; f < 2; ++f) {
    const bool left = c.center[f].x() < 2.5 * h;
    EXPECT_EQ(c.n_particles[f], 0);
    EXPECT_EQ(c.n_nodes[f], 12);
    EXPECT_EQ(c.n_elements[f], 2);
    EXPECT_TRUE(c.resolved[f]);
    EXPECT_NEAR(c.mass[f], 2.5 * element, roundoff * element);
    EXPECT_NEAR(c.center[f].x(), left ? 1.2 * h : 3.8 * h, roundoff * h);
    EXPECT_NEAR((c.velocity[f] - (left ? v_left : v_right)).norm(), 0, roundoff * 300);
    // The directions are searched (1e-4 rad steps): Y and Z to 1e-7 relative.
    EXPECT_NEAR(c.extents[f].x(), extents.x(), 1e-7 * h);
    EXPECT_NEAR(c.extents[f].y(), extents.y(), 1e-7 * h);
    EXPECT_NEAR(c.extents[f].z(), extents.z(), 1e-7 * h);
    EXPECT_EQ(c.body[f], 0);
  }
  for (std::size_t k = 0; k < m.mesh.node_count(); ++k)
    EXPECT_EQ(c.center[static_cast<std::size_t>(c.node_fragment[k])].x() < 2.5 * h,
              m.mesh.node_position[k].x() < 2.5 * h);

  // With the first element eroded too, its four end nodes are left without an element: each a
  // piece of its own, unresolved, their mass reported as eroded; the total is conserved.
  m.mesh.eroded[0] = 1;
  auto d = extract(m);
  ASSERT_EQ(d.size(), 6u);
  EXPECT_NEAR(d.eroded_node_mass, 4 * element / 8, roundoff * element);
  double total = 0;
  std::size_t free_nodes = 0;
  for (std::size_t f = 0; f < d.size(); ++f) {
    total += d.mass[f];
    if (d.n_elements[f] == 0) {
      ++free_nodes;
      EXPECT_FALSE(d.resolved[f]);
      EXPECT_EQ(d.n_nodes[f], 1);
    }
  }
  EXPECT_EQ(free_nodes, 4u);
  EXPECT_NEAR(total, 5 * element, roundoff * element);
  EXPECT_NEAR(d.mass[0], 2.5 * element, roundoff * element);  // the intact right piece comes first
  EXPECT_NEAR(d.mass[1], 2.0 * element, roundoff * element);  // element 1 and the halves of 0 and 2 on its nodes

  // Nodes without mass (a conversion or a hybrid pair moved it to particles) make no fragment
  // of their own: the four free end nodes, massless, are labelled -1 and the two pieces remain.
  for (std::size_t k = 0; k < 4; ++k) m.mesh.node_mass[k] = 0;
  auto e = extract(m);
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e.eroded_node_mass, 0.0);
  for (std::size_t k = 0; k < m.mesh.node_count(); ++k) EXPECT_EQ(e.node_fragment[k] < 0, k < 4) << "node " << k;
}

TEST(FemFragments, ParticlesTiedToTheMeshJoinItsPiece) {
  // A DEM block beside an FEM bar: two pieces, until one of the block's particles is tied to a
  // node of the bar (a variant (a) hybrid pair), which makes them one; tied to an eroded
  // element's only nodes (a virtual), it holds nothing.
  const double h = 1e-3;
  Model m = empty_model(2);
  add_bar_mesh(m, 2, h, Vec3::Zero(), 0);
  add_block(m, 2, 2, 2, s, Vec3(3 * h, 0, 0), 1);
  EXPECT_EQ(extract(m).size(), 2u);
  m.coupling.hybrid_particle.push_back(0);
  m.coupling.hybrid_node.push_back(8);  // a node of the bar's end face x = 2h
  m.coupling.hybrid_interface.push_back(0);
  auto c = extract(m);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c.n_particles[0], 8);
  EXPECT_EQ(c.n_nodes[0], 12);
  EXPECT_EQ(c.n_elements[0], 2);
  double mass = 0;
  for (double x : m.mesh.node_mass) mass += x;
  for (double x : m.particles.mass) mass += x;
  EXPECT_NEAR(c.mass[0], mass, roundoff * mass);
  EXPECT_EQ(c.body[0], 1);  // the block's 8 mm^3 outweighs the bar's 2 mm^3
  m.coupling.hybrid_particle.clear();
  m.coupling.hybrid_node.clear();
  m.coupling.hybrid_interface.clear();
  m.coupling.virtuals.particle.push_back(3);
  m.coupling.virtuals.element.push_back(1);
  m.coupling.virtuals.xi.push_back({0, 0, 0});
  m.coupling.virtuals.interface.push_back(0);
  EXPECT_EQ(extract(m).size(), 1u);
  // The tie's element eroded: the block comes apart from what is left of the bar (element 0),
  // and the four nodes only element 1 held are free: 6 pieces.
  m.mesh.eroded[1] = 1;
  EXPECT_EQ(extract(m).size(), 6u);
}

TEST(Shape, MassBasedCharacteristicLengthInvertsTheNasaDensity) {
  // A sphere of diameter L_c and density 92.937 L_c^-0.74 kg/m³ (the NASA size–density
  // relation) has mass π/6 · 92.937 · L_c^2.26; lc_from_mass must return L_c.
  for (double lc : {1e-3, 2e-2, 0.5}) {
    double mass = pi / 6 * 92.937 * std::pow(lc, 2.26);
    EXPECT_NEAR(fragments::lc_from_mass(mass), lc, 1e-12 * lc);
  }
}

TEST(Shape, LargeHullFallsBackToDirectionSearchWithinItsBound) {
  // 6000 points on a sphere of radius R: more hull vertices than the exact pair search
  // takes. The direction search with 2000 directions (spacing ≈ 0.04 rad) followed by the
  // double-normal refinement finds a chord within 1 - cos(0.04) ≈ 1e-3 of the diameter 2R.
  std::vector<Vec3> points;
  const double R = 0.01;
  const int count = 6000;
  const double golden = pi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < count; ++k) {
    double z = 1.0 - 2.0 * (k + 0.5) / count, rho = std::sqrt(1 - z * z);
    points.emplace_back(R * rho * std::cos(golden * k), R * rho * std::sin(golden * k), R * z);
  }
  auto shape = fragments::measure_shape(points, 0.0);
  EXPECT_FALSE(shape.exact_diameter);
  EXPECT_NEAR(shape.extents.x(), 2 * R, 1e-3 * 2 * R);
  EXPECT_LE(shape.extents.x(), 2 * R * (1 + 1e-12));
  // Mean projected area of a ball: π R²; the polyhedral hull is inscribed, within 0.1 %.
  EXPECT_NEAR(shape.area, pi * R * R, 1e-3 * pi * R * R);
}

TEST(Shape, MeasuresDoNotDependOnOrientation) {
  // X, Y, Z, L_c and the area are geometric invariants: a rotated block must give the same
  // values to round-off. Rotation makes the lattice lines on the block's edges slightly
  // non-collinear, so the hull gains sliver facets; their normals are computed exactly
  // (shape.cpp), without which the area differed by 1.6e-7 relative here.
  Model m = empty_model();
  add_block(m, 5, 4, 3, s, Vec3::Zero());
  auto upright = extract(m);
  const Eigen::Matrix3d rotation =
      (Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()) * Eigen::AngleAxisd(-1.3, Vec3::UnitZ())).toRotationMatrix();
  for (auto& x : m.particles.position) x = rotation * x + Vec3(0.3, -0.1, 2.0);
  auto turned = extract(m);
  ASSERT_EQ(turned.size(), 1u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(turned.extents[0][k], upright.extents[0][k], 1e-12) << "extent " << k;
  EXPECT_NEAR(turned.lc[0], upright.lc[0], 1e-12);
  EXPECT_NEAR(turned.area[0], upright.area[0], 1e-9 * upright.area[0]);
}

TEST(Fragments, LatticeBallConvergesToTheSphere) {
  // A ball of radius R cut from a simple-cubic lattice of spacing h: the NASA dimensions of
  // a sphere are X = Y = Z = 2R, so L_c = 2R, and its mean projected area is π R². The lattice
  // ball's outermost centres lie within h·√3/2 of the sphere and its particles add h/2, so
  // each extent, and L_c, is within h of 2R and the area within that radius error:
  // |A - π R²| <= 2π R h (first order in h/R). Both bounds must hold at every resolution.
  const double R = 5e-3;
  for (int per_radius : {4, 8, 16}) {
    const double h = R / per_radius;
    Model m = empty_model();
    const int n = 2 * per_radius + 1;
    add_block(m, n, n, n, h, Vec3::Constant(-per_radius * h));
    // Break every bond touching a particle outside the sphere, then keep the ball: the
    // largest fragment.
    auto outside = [&](Index k) { return m.particles.position[k].norm() > R * (1 + 1e-12); };
    for (std::size_t b = 0; b < m.bonds.size(); ++b)
      if (outside(m.bonds.i[b]) || outside(m.bonds.j[b])) m.bonds.broken[b] = 1;
    auto c = extract(m);
    // The bound is attained when lattice points lie on the sphere (R a multiple of h): allow round-off.
    EXPECT_NEAR(c.lc[0], 2 * R, h * (1 + 1e-9)) << "h = R/" << per_radius;
    EXPECT_NEAR(c.area[0], pi * R * R, 2 * pi * R * h) << "h = R/" << per_radius;
    EXPECT_NEAR(c.center[0].norm(), 0, 1e-12);
    std::printf("h = R/%d: L_c - 2R = %+.3f h, A/(pi R^2) - 1 = %+.4f\n", per_radius, (c.lc[0] - 2 * R) / h,
                c.area[0] / (pi * R * R) - 1);
  }
}

// A 4×4×4 block moving at (100, 0, -2000) m/s and a 2×1×1 pair at rest: the block is resolved
// (64 ≥ 27 particles) and hits as one sphere of its volume, 64 s³, at its centre; the pair's
// two particles stay as they are.
TEST(Fragments, WholeFragmentCloudMakesEachResolvedFragmentOneSphereOfItsVolume) {
  Model m = empty_model();
  m.bodies[0].velocity = Vec3(100, 0, -2000);
  add_block(m, 4, 4, 4, s, Vec3::Zero());
  m.bodies[0].velocity = Vec3::Zero();
  const std::size_t pair = add_block(m, 2, 1, 1, s, Vec3(10 * s, 0, 0));
  auto c = extract(m);
  ASSERT_EQ(c.size(), 2u);
  MassPoints cloud = fragments::whole_fragment_cloud(m, c);
  ASSERT_EQ(cloud.size(), 3u);
  EXPECT_NEAR(cloud.mass[0], 64 * aluminium_density * s * s * s, roundoff * cloud.mass[0]);
  EXPECT_NEAR((cloud.position[0] - Vec3::Constant(1.5 * s)).norm(), 0.0, roundoff * s);
  EXPECT_NEAR((cloud.velocity[0] - Vec3(100, 0, -2000)).norm(), 0.0, roundoff * 2000);
  EXPECT_NEAR(cloud.radius[0], std::cbrt(3.0 * 64 * s * s * s / (4.0 * pi)), roundoff * s);
  EXPECT_EQ(cloud.fragment[0], 0);
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_EQ(cloud.position[k], m.particles.position[pair + k - 1]);
    EXPECT_EQ(cloud.radius[k], 0.5 * s);
    EXPECT_EQ(cloud.fragment[k], 1);
  }
  // Mass and momentum are those of the particles.
  double mass = 0;
  Vec3 momentum = Vec3::Zero();
  for (std::size_t k = 0; k < cloud.size(); ++k) {
    mass += cloud.mass[k];
    momentum += cloud.mass[k] * cloud.velocity[k];
  }
  double particle_mass = 0;
  for (double x : m.particles.mass) particle_mass += x;
  EXPECT_NEAR(mass, particle_mass, roundoff * mass);
  EXPECT_NEAR(momentum[2], -2000 * cloud.mass[0], roundoff * 2000 * cloud.mass[0]);
}
