// Lattices, hex meshes, CAD solids and whole-scene discretization against analytic counts,
// volumes and masses.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <tuple>

#include "core/error.hpp"
#include "fem/hex8.hpp"
#include "geometry/discretize.hpp"
#include "geometry/hexmesh.hpp"
#include "geometry/lattice.hpp"
#include "geometry/shapes.hpp"
#include "materials/library.hpp"

using namespace shard;
using geometry::fill_lattice;
using materials::Lattice;

namespace {

io::ShapeSpec box_spec(Vec3 min, Vec3 max) {
  io::ShapeSpec s;
  s.type = "box";
  s.min = min;
  s.max = max;
  return s;
}

const materials::Library& library() {
  static const materials::Library lib = materials::load_library(materials::default_library_path());
  return lib;
}

std::vector<int> coordination(const geometry::LatticeFill& f) {
  std::vector<int> c(f.position.size(), 0);
  for (std::size_t e = 0; e < f.bond_i.size(); ++e) {
    ++c[static_cast<std::size_t>(f.bond_i[e])];
    ++c[static_cast<std::size_t>(f.bond_j[e])];
  }
  return c;
}

// Relative error of N * Omega against the solid's analytic volume.
double volume_error(const io::ShapeSpec& spec, Lattice lattice, double r0) {
  const auto shape = geometry::make_shape(spec);
  const auto fill = fill_lattice({shape.get()}, lattice, r0, Eigen::Matrix3d::Identity(), false);
  const double v = static_cast<double>(fill.position.size()) * materials::volume_per_particle(lattice, r0);
  return std::abs(v - shape->volume()) / shape->volume();
}

Model discretize_text(const std::string& text) {
  return geometry::discretize(io::parse_scene_text(text, "scene.yaml", SHARD_SOURCE_DIR), library());
}

// `run` throws an InputError whose message holds every one of `parts`.
template <class F>
void expect_input_error(F&& run, std::initializer_list<const char*> parts) {
  try {
    run();
    ADD_FAILURE() << "accepted; expected an error with '" << *parts.begin() << "'";
  } catch (const InputError& e) {
    for (const char* part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Lattice, FccCubeCountsBondsAndCoordination) {
  // A cube of 10 fcc cells (a = sqrt(2) r0): a grid of 20^3 points of step a/2, half of them
  // (i + j + k even) occupied -> 4000 particles, exactly 4 per cell.
  const double r0 = 1e-3, a = std::sqrt(2.0) * r0;
  auto cube = geometry::make_shape(box_spec(Vec3::Zero(), Vec3::Constant(10 * a)));
  const auto fill = fill_lattice({cube.get()}, Lattice::fcc, r0);
  EXPECT_EQ(fill.position.size(), 4000u);
  const auto c = coordination(fill);
  EXPECT_EQ(*std::max_element(c.begin(), c.end()), 12);
  // Interior particles (more than r0 from every face) have all 12 neighbours.
  for (std::size_t p = 0; p < c.size(); ++p) {
    const Vec3& x = fill.position[p];
    if ((x.array() > r0).all() && (x.array() < 10 * a - r0).all()) {
      EXPECT_EQ(c[p], 12);
    }
  }
  for (double length : fill.bond_length) EXPECT_NEAR(length, r0, 1e-15);
  // Bonds: sum of coordination / 2; every bond has i < j.
  EXPECT_EQ(2 * fill.bond_i.size(), static_cast<std::size_t>(std::accumulate(c.begin(), c.end(), 0)));
  for (std::size_t e = 0; e < fill.bond_i.size(); ++e) EXPECT_LT(fill.bond_i[e], fill.bond_j[e]);
}

TEST(Lattice, ScNeighboursAndLengths) {
  const double r0 = 1e-3;
  auto cube = geometry::make_shape(box_spec(Vec3::Zero(), Vec3::Constant(8 * r0)));
  const auto fill = fill_lattice({cube.get()}, Lattice::sc, r0);
  EXPECT_EQ(fill.position.size(), 512u);  // 8^3
  const auto c = coordination(fill);
  EXPECT_EQ(*std::max_element(c.begin(), c.end()), 18);  // 6 nearest + 12 next-nearest
  EXPECT_EQ(*std::min_element(c.begin(), c.end()), 6);   // a corner: 3 nearest + 3 face diagonals
  // Nearest: 3 axes x 8 x 8 x 7 pairs; next-nearest: 3 planes x 2 diagonals x 8 x 7 x 7.
  EXPECT_EQ(fill.bond_i.size(), static_cast<std::size_t>(3 * 8 * 8 * 7 + 6 * 8 * 7 * 7));
  std::size_t diagonal = 0;
  for (double length : fill.bond_length) diagonal += std::abs(length - std::sqrt(2.0) * r0) < 1e-15;
  EXPECT_EQ(diagonal, static_cast<std::size_t>(6 * 8 * 7 * 7));
}

TEST(Lattice, DoneWhenSphereCarriesItsMassWithTwelveBonds) {
  // Sphere r = 3.175 mm at 0.25 mm: analytic mass within 3 % (issue 2), 12 bonds per interior particle.
  const Model m = discretize_text(R"(version: 1
materials: {al: {library: Al2017-T4}}
bodies:
  - {name: ball, material: al, shape: {type: sphere, center: [0, 0, 0], radius: 3.175 mm}, spacing: 0.25 mm}
)");
  const double analytic = 4.0 / 3.0 * std::numbers::pi * std::pow(3.175e-3, 3) * 2790;
  double mass = 0;
  for (double mp : m.particles.mass) mass += mp;
  EXPECT_NEAR(mass / analytic, 1.0, 0.03);
  std::vector<int> c(m.particles.size(), 0);
  for (std::size_t e = 0; e < m.bonds.size(); ++e) {
    ++c[static_cast<std::size_t>(m.bonds.i[e])];
    ++c[static_cast<std::size_t>(m.bonds.j[e])];
  }
  for (std::size_t p = 0; p < c.size(); ++p)
    if (m.particles.position[p].norm() < 3.175e-3 - 0.3e-3) {
      EXPECT_EQ(c[p], 12) << p;
    }
  EXPECT_DOUBLE_EQ(m.particles.radius[0], 0.125e-3);
  EXPECT_EQ(m.bodies[0].calibration->lattice, "fcc");
}

TEST(Lattice, MassErrorShrinksWithResolution) {
  // Surface sampling error of N * Omega against V scales like h / L: halving the spacing
  // must shrink it; each tolerance is a few h / L for that resolution.
  std::vector<io::ShapeSpec> solids(4);
  solids[0].type = "sphere", solids[0].radius = 5e-3;
  solids[1].type = "cylinder", solids[1].start = Vec3::Zero(), solids[1].end = Vec3(0, 0, 8e-3),
  solids[1].radius = 4e-3;
  solids[2].type = "cone", solids[2].start = Vec3::Zero(), solids[2].end = Vec3(3e-3, 0, 8e-3),
  solids[2].radius_start = 5e-3, solids[2].radius_end = 1e-3;
  solids[3] = box_spec(Vec3::Zero(), Vec3(10.3e-3, 8.7e-3, 6.1e-3)), solids[3].type = "hollow_box",
  solids[3].wall = 1.3e-3;
  for (const auto& s : solids)
    for (Lattice lattice : {Lattice::fcc, Lattice::sc}) {
      // Averaged over slightly different sizes: one size can land luckily on the lattice
      // planes; the mean over sizes is the resolution's error.
      auto mean_error = [&](double r0) {
        double sum = 0;
        for (double scale : {1.0, 1.037, 1.071, 1.113}) {
          io::ShapeSpec sized = s;
          sized.min *= scale, sized.max *= scale, sized.end *= scale, sized.wall *= scale;
          sized.radius *= scale, sized.radius_start *= scale, sized.radius_end *= scale;
          sum += volume_error(sized, lattice, r0);
        }
        return sum / 4;
      };
      const double coarse = mean_error(0.5e-3), fine = mean_error(0.125e-3);
      // Bounds from the surface layer: at most about h/2 of misplaced material over the
      // thinnest extent (the 1.3 mm wall); measured at 0.5 / 0.125 mm: <= 4.1 % / <= 0.66 %.
      EXPECT_LT(coarse, 0.06) << s.type;
      EXPECT_LT(fine, 0.01) << s.type;
      EXPECT_LT(fine, coarse) << s.type;
    }
}

TEST(Lattice, TurnsWithTheBody) {
  // The lattice is laid out in the body's frame: a rotated box holds exactly the particles of
  // the same box unrotated.
  io::ShapeSpec s = box_spec(Vec3::Zero(), Vec3(6e-3, 4e-3, 2e-3));
  const auto plain = geometry::make_shape(s);
  const auto reference = fill_lattice({plain.get()}, Lattice::fcc, 0.25e-3, Eigen::Matrix3d::Identity(), false);
  s.transform.rotation = Eigen::AngleAxisd(0.5, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  s.transform.translation = Vec3(1e-3, -2e-3, 0.5e-3);
  const auto turned = geometry::make_shape(s);
  const auto fill = fill_lattice({turned.get()}, Lattice::fcc, 0.25e-3, s.transform.rotation, false);
  EXPECT_EQ(fill.position.size(), reference.position.size());
  EXPECT_GT(fill.position.size(), 0u);
}

TEST(HexMesh, DoneWhenPlateHas6400ElementsAndExactMass) {
  const double rho = 2703;
  const auto m = geometry::mesh_box(Vec3(-10e-3, -10e-3, 0), Vec3(10e-3, 10e-3, 2e-3), {}, 0.5e-3, rho);
  EXPECT_EQ(m.hex8.size(), 6400u);  // 40 x 40 x 4
  EXPECT_EQ(m.node_position.size(), 41u * 41u * 5u);
  double mass = 0;
  for (double nm : m.node_mass) mass += nm;
  EXPECT_NEAR(mass, rho * 20e-3 * 20e-3 * 2e-3, 1e-15);  // lumping conserves mass to round-off
  // VTK_HEXAHEDRON order: node 0 at the cell's min corner, 6 at its max corner, 1 along +x, 3 along +y, 4 along +z.
  const auto& cell = m.hex8[0];
  const Vec3 x0 = m.node_position[static_cast<std::size_t>(cell[0])];
  EXPECT_NEAR((m.node_position[static_cast<std::size_t>(cell[1])] - x0).x(), 0.5e-3, 1e-15);
  EXPECT_NEAR((m.node_position[static_cast<std::size_t>(cell[3])] - x0).y(), 0.5e-3, 1e-15);
  EXPECT_NEAR((m.node_position[static_cast<std::size_t>(cell[4])] - x0).z(), 0.5e-3, 1e-15);
  EXPECT_NEAR((m.node_position[static_cast<std::size_t>(cell[6])] - x0).norm(), std::sqrt(3.0) * 0.5e-3, 1e-15);
  // Corner nodes carry 1/8 of an element, interior nodes 8/8.
  EXPECT_NEAR(m.node_mass[0], rho * std::pow(0.5e-3, 3) / 8, 1e-20);
}

// Faces of a hex mesh by their sorted nodes: how many elements share each, and the exterior area.
struct FaceCount {
  std::size_t shared_by_more_than_two = 0;
  double exterior_area = 0;
};
FaceCount count_faces(const geometry::HexMesh& m) {
  std::map<std::array<Index, 4>, std::pair<int, double>> faces;
  for (const auto& cell : m.hex8)
    for (const auto& f : fem::hex8_faces) {
      std::array<Index, 4> key{cell[f[0]], cell[f[1]], cell[f[2]], cell[f[3]]};
      const auto x = [&](int k) { return m.node_position[static_cast<std::size_t>(key[k])]; };
      const double area = 0.5 * (x(2) - x(0)).cross(x(3) - x(1)).norm();
      std::sort(key.begin(), key.end());
      auto& entry = faces[key];
      ++entry.first;
      entry.second = area;
    }
  FaceCount c;
  for (const auto& [key, entry] : faces) {
    if (entry.first > 2) ++c.shared_by_more_than_two;
    if (entry.first == 1) c.exterior_area += entry.second;
  }
  return c;
}

std::size_t distinct_nodes(const geometry::HexMesh& m) {
  std::set<std::array<double, 3>> unique;
  for (const Vec3& x : m.node_position) unique.insert({x.x() + 0.0, x.y() + 0.0, x.z() + 0.0});
  return unique.size();
}

double mass_of(const geometry::HexMesh& m) { return std::accumulate(m.node_mass.begin(), m.node_mass.end(), 0.0); }

// A hollow box 20 x 10 x 8 mm with 1 mm walls, 2 mm in-plane elements and 2 through each wall:
// 13 x 8 x 7 cells (2 + 9 + 2, 2 + 4 + 2, 2 + 3 + 2) less the 9 x 4 x 3 of the cavity; the
// walls share their edge and corner nodes (the grid's 14 x 9 x 8 nodes less the 8 x 3 x 2
// strictly inside the cavity, none twice), and the mass is rho V.
TEST(HexMesh, HollowBoxWallsShareTheirEdgesAndMassIsExact) {
  io::ShapeSpec s;
  s.type = "hollow_box";
  s.min = Vec3::Zero();
  s.max = Vec3(20e-3, 10e-3, 8e-3);
  s.wall = 1e-3;
  const double rho = 2703;
  const auto m = geometry::mesh_shape(s, 2e-3, 2, rho, "box");
  EXPECT_EQ(m.hex8.size(), 13u * 8u * 7u - 9u * 4u * 3u);
  EXPECT_EQ(m.node_position.size(), 14u * 9u * 8u - 8u * 3u * 2u);
  EXPECT_EQ(distinct_nodes(m), m.node_position.size());
  const double volume = 20e-3 * 10e-3 * 8e-3 - 18e-3 * 8e-3 * 6e-3;
  EXPECT_NEAR(mass_of(m), rho * volume, 1e-12 * rho * volume);
  const FaceCount faces = count_faces(m);
  EXPECT_EQ(faces.shared_by_more_than_two, 0u);
  // Conforming: the exterior is the outer box's surface and the cavity's, nothing else.
  const double outer = 2 * (20e-3 * 10e-3 + 20e-3 * 8e-3 + 10e-3 * 8e-3),
               inner = 2 * (18e-3 * 8e-3 + 18e-3 * 6e-3 + 8e-3 * 6e-3);
  EXPECT_NEAR(faces.exterior_area, outer + inner, 1e-12 * outer);
  const auto q = geometry::check_quality(m, "box");
  EXPECT_NEAR(q.min_jacobian_ratio, 1.0, 1e-12);  // rectangular cells
  EXPECT_NEAR(q.max_aspect_ratio, 4.0, 1e-9);     // 2 mm in plane over 0.5 mm through the wall
}

// O-grids: the mesh has the shape's volume exactly (it is scaled to it), every corner Jacobian
// is positive, it conforms (no face shared by more than two elements, no node twice) and its
// exterior is the shape's surface to the polygon's error: a ring that did not join its core
// would add faces inside. Surface of the inscribed polygons: within 1 % at these sizes.
TEST(HexMesh, CylinderAndSphereOGridsHaveTheShapesVolumeAndConform) {
  const double rho = 2703, r = 5e-3, length = 15e-3;
  io::ShapeSpec can;
  can.type = "cylinder";
  can.start = Vec3(1e-3, 2e-3, 3e-3);
  can.end = can.start + length * Vec3(1, 1, 1).normalized();
  can.radius = r;
  io::ShapeSpec ball;
  ball.type = "sphere";
  ball.center = Vec3(-1e-3, 0, 2e-3);
  ball.radius = r;
  for (const auto& [shape, volume, surface] :
       {std::tuple{can, std::numbers::pi * r * r * length, 2 * std::numbers::pi * r * (r + length)},
        std::tuple{ball, 4.0 / 3.0 * std::numbers::pi * r * r * r, 4 * std::numbers::pi * r * r}}) {
    const auto m = geometry::mesh_shape(shape, 1e-3, 0, rho, shape.type);
    EXPECT_NEAR(mass_of(m), rho * volume, 1e-12 * rho * volume) << shape.type;
    const auto q = geometry::check_quality(m, shape.type);
    EXPECT_GT(q.min_jacobian_ratio, 0.3) << shape.type;
    EXPECT_LT(q.max_aspect_ratio, 3.5) << shape.type;  // measured 2.04 and 3.01
    EXPECT_EQ(distinct_nodes(m), m.node_position.size()) << shape.type;
    const FaceCount faces = count_faces(m);
    EXPECT_EQ(faces.shared_by_more_than_two, 0u) << shape.type;
    EXPECT_NEAR(faces.exterior_area, surface, 0.01 * surface) << shape.type;
    std::printf("%s: %zu elements, %zu nodes, exterior %.4f of the surface, Jacobian ratio >= %.3f, aspect <= %.2f\n",
                shape.type.c_str(), m.hex8.size(), m.node_position.size(), faces.exterior_area / surface,
                q.min_jacobian_ratio, q.max_aspect_ratio);
  }
}

TEST(HexMesh, BadElementsAreErrorsNamingTheBody) {
  // An inverted element (its top face below its bottom one).
  auto m = geometry::mesh_box(Vec3::Zero(), Vec3(1e-3, 1e-3, 1e-3), {}, 1e-3, 2703);
  for (std::size_t k = 0; k < 4; ++k) std::swap(m.hex8[0][k], m.hex8[0][k + 4]);
  expect_input_error([&] { (void)geometry::check_quality(m, "lid"); }, {"fem body 'lid': element 0 is inverted"});
  // A 0.1 mm wall, one element through it, 20 mm in plane: aspect ratio 200.
  io::ShapeSpec s;
  s.type = "hollow_box";
  s.max = Vec3(40e-3, 40e-3, 40e-3);
  s.wall = 0.1e-3;
  expect_input_error([&] { (void)geometry::check_quality(geometry::mesh_shape(s, 20e-3, 1, 2703, "shell"), "shell"); },
                     {"fem body 'shell'", "aspect ratio"});
}

TEST(Discretize, FemShapesOtherThanTheFourAreRefused) {
  const std::string head = "version: 1\nmaterials: {al: {library: Al6061-T6}}\nbodies:\n";
  const Model m = discretize_text(
      head +
      "  - {name: can, method: fem, material: al, shape: {type: cylinder, start: [0, 0, 0], end: [0, 0, 10 mm], "
      "radius: 3 mm}, spacing: 1 mm}\n");
  EXPECT_GT(m.mesh.element_count(), 0u);
  expect_input_error(
      [&] {
        (void)discretize_text(head +
                              "  - {name: tip, method: fem, material: al, shape: {type: cone, start: [0, 0, 0], "
                              "end: [0, 0, 10 mm], radius_start: 0, radius_end: 3 mm}, spacing: 1 mm}\n");
      },
      {"fem body 'tip' is a cone"});
  expect_input_error(
      [&] {
        (void)discretize_text(head +
                              "  - {name: a, material: al, shape: {type: hollow_box, min: [0, 0, 0], max: [9 mm, "
                              "9 mm, 9 mm], wall: 1 mm}, spacing: 0.5 mm, wall_elements: 2}\n");
      },
      {"wall_elements", "fem bodies of shape hollow_box only"});
}

// Joined FEM bodies share the nodes where they touch: two 10 x 4 x 2 mm boxes end to end at
// 1 mm share the 5 x 3 nodes of their common face; a board as wide as a hollow box's cavity,
// lying on its floor, shares its 9 x 9 bottom nodes and the 32 of its top edge that lie on the
// side walls; masses add up to rho V; meshes that do not meet node to node are an error naming
// both bodies.
TEST(Discretize, JoinedFemBodiesShareTheirNodes) {
  const std::string head = "version: 1\nmaterials: {al: {library: Al6061-T6}}\nbodies:\n";
  const Model bar = discretize_text(
      head +
      "  - {name: a, method: fem, material: al, shape: {type: box, min: [0, 0, 0], max: [10 mm, 4 mm, 2 mm]}, "
      "spacing: 1 mm, joined_with: b}\n"
      "  - {name: b, method: fem, material: al, shape: {type: box, min: [10 mm, 0, 0], max: [20 mm, 4 mm, 2 mm]}, "
      "spacing: 1 mm}\n");
  EXPECT_EQ(bar.mesh.node_count(), 2u * 11u * 5u * 3u - 5u * 3u);
  EXPECT_EQ(bar.mesh.element_count(), 2u * 10u * 4u * 2u);
  const double rho = bar.materials[0].density;
  double mass = std::accumulate(bar.mesh.node_mass.begin(), bar.mesh.node_mass.end(), 0.0);
  EXPECT_NEAR(mass, rho * 20e-3 * 4e-3 * 2e-3, 1e-12 * mass);
  const Model boxed = discretize_text(head +
                                      "  - {name: shell, method: fem, material: al, shape: {type: hollow_box, min: [0, "
                                      "0, 0], max: [20 mm, 20 mm, 20 mm], "
                                      "wall: 2 mm}, spacing: 2 mm, joined_with: board}\n"
                                      "  - {name: board, method: fem, material: al, shape: {type: box, min: [2 mm, 2 "
                                      "mm, 2 mm], max: [18 mm, 18 mm, 4 mm]}, "
                                      "spacing: 2 mm}\n");
  const std::size_t shell_nodes = 11u * 11u * 11u - 7u * 7u * 7u, board_nodes = 9u * 9u * 2u;
  EXPECT_EQ(boxed.mesh.node_count(), shell_nodes + board_nodes - 9u * 9u - 4u * 8u);
  mass = std::accumulate(boxed.mesh.node_mass.begin(), boxed.mesh.node_mass.end(), 0.0);
  const double volume = 20e-3 * 20e-3 * 20e-3 - 16e-3 * 16e-3 * 16e-3 + 16e-3 * 16e-3 * 2e-3;
  EXPECT_NEAR(mass, rho * volume, 1e-12 * mass);
  expect_input_error(
      [&] {
        (void)discretize_text(
            head +
            "  - {name: a, method: fem, material: al, shape: {type: box, min: [0, 0, 0], max: [10 mm, 4 mm, 2 mm]}, "
            "spacing: 1 mm, joined_with: b}\n"
            "  - {name: b, method: fem, material: al, shape: {type: box, min: [10 mm, 0, 0], max: [20 mm, 4 mm, 2 "
            "mm]}, "
            "spacing: 0.7 mm}\n");
      },
      {"is joined with", "do not meet node to node"});
}

TEST(CadSolid, InsideTestAndVolumeOfShippedSolids) {
  io::ShapeSpec cube;
  cube.type = "mesh";
  cube.file = std::string(SHARD_SOURCE_DIR) + "/tests/data/cube.off";
  cube.file_unit = 1e-2;  // 1 cm cube
  const auto c = geometry::make_shape(cube);
  EXPECT_NEAR(c->volume(), 1e-6, 1e-18);
  EXPECT_TRUE(c->contains(Vec3(0.5e-2, 0.5e-2, 0.5e-2)));
  EXPECT_TRUE(c->contains(Vec3(0.99e-2, 0.01e-2, 0.5e-2)));
  EXPECT_FALSE(c->contains(Vec3(1.01e-2, 0.5e-2, 0.5e-2)));

  io::ShapeSpec octa;
  octa.type = "mesh";
  octa.file = std::string(SHARD_SOURCE_DIR) + "/tests/data/octahedron.stl";
  const auto o = geometry::make_shape(octa);
  EXPECT_NEAR(o->volume(), 4.0 / 3.0, 1e-12);  // |x|+|y|+|z| <= 1
  EXPECT_TRUE(o->contains(Vec3(0.3, 0.3, 0.3)));
  EXPECT_FALSE(o->contains(Vec3(0.4, 0.4, 0.4)));
  // Lattice mass against the analytic volume, as for the analytic shapes.
  const auto fill = fill_lattice({o.get()}, Lattice::fcc, 0.05, Eigen::Matrix3d::Identity(), false);
  const double v = static_cast<double>(fill.position.size()) * materials::volume_per_particle(Lattice::fcc, 0.05);
  EXPECT_NEAR(v / (4.0 / 3.0), 1.0, 0.05);  // h / L = 0.035: a few per cent

  io::ShapeSpec open = cube;
  open.file = std::string(SHARD_SOURCE_DIR) + "/tests/data/open_box.off";
  EXPECT_THROW((void)geometry::make_shape(open), InputError);
}

namespace {
const char* two_bodies = R"(version: 1
materials: {al: {library: Al6061-T6}, st: {library: steel-4340}}
bodies:
  - {name: a, material: al, shape: {type: box, min: [0, 0, 0], max: [4 mm, 4 mm, 2 mm]}, spacing: 0.5 mm, lattice: sc}
  - {name: b, material: st, shape: {type: box, min: [0, 0, BZ], max: [4 mm, 4 mm, 4 mm]}, spacing: 0.5 mm, lattice: sc JOIN}
)";
std::string two(const std::string& bz, const std::string& join) {
  std::string t = two_bodies;
  t.replace(t.find("BZ"), 2, bz);
  t.replace(t.find(" JOIN"), 5, join);
  return t;
}
}  // namespace

TEST(Discretize, OverlapIsAnErrorUnlessJoined) {
  EXPECT_NO_THROW((void)discretize_text(two("2 mm", "")));  // touching is fine
  try {
    (void)discretize_text(two("1 mm", ""));
    ADD_FAILURE() << "overlap accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'a' and 'b' overlap"), std::string::npos) << e.what();
  }
  // Joined: one lattice, the overlap belongs to the first body, bonds cross the interface
  // with the two calibrated springs in series.
  const Model m = discretize_text(two("1 mm", ", joined_with: a"));
  EXPECT_EQ(m.particles.size(), 8u * 8u * 8u);
  std::size_t in_a = 0, across = 0;
  for (auto b : m.particles.body) in_a += b == 0;
  EXPECT_EQ(in_a, 8u * 8u * 4u);
  const double ka = m.bodies[0].calibration->bond_stiffness, kb = m.bodies[1].calibration->bond_stiffness;
  for (std::size_t e = 0; e < m.bonds.size(); ++e)
    if (m.particles.body[static_cast<std::size_t>(m.bonds.i[e])] !=
        m.particles.body[static_cast<std::size_t>(m.bonds.j[e])]) {
      ++across;
      EXPECT_NEAR(m.bonds.stiffness[e], 2 * ka * kb / (ka + kb), 1e-9 * ka);
    }
  // Across the interface plane: one nearest bond per column (8 x 8) and the face diagonals in
  // the xz and yz planes (2 x 8 rows x 7 pairs x 2 directions).
  EXPECT_EQ(across, 8u * 8u + 2u * 8u * 7u * 2u);
}

TEST(Discretize, ThinBodyNamesBodyAndDirection) {
  try {
    (void)discretize_text(R"(version: 1
materials: {al: {library: Al6061-T6}}
bodies:
  - {name: foil, material: al, shape: {type: box, min: [0, 0, 0], max: [4 mm, 4 mm, 0.1 mm]}, spacing: 0.2 mm}
)");
    ADD_FAILURE() << "thin body accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("body 'foil' is thinner than its spacing along z"), std::string::npos)
        << e.what();
  }
}

TEST(Discretize, BoundaryTracersAndFemBodies) {
  const Model m = discretize_text(R"(version: 1
materials: {al: {library: Al6061-T6}}
bodies:
  - {name: plate, method: fem, material: al, shape: {type: box, min: [-10 mm, -10 mm, 0], max: [10 mm, 10 mm, 2 mm]}, spacing: 0.5 mm}
  - {name: ball, material: al, shape: {type: sphere, center: [0, 0, 3 mm], radius: 0.9 mm}, spacing: 0.2 mm, velocity: [0, 0, -1 km/s]}
boundary:
  - {name: rim, body: plate, region: {type: hollow_box, min: [-10 mm, -10 mm, -1 mm], max: [10 mm, 10 mm, 3 mm], wall: 0.1 mm}, velocity: [0, 0, null]}
tracers:
  - {name: centre, position: [0.1 mm, 0, 2 mm]}
  - {name: ball_top, position: [0, 0, 4 mm], body: ball}
)");
  EXPECT_EQ(m.mesh.element_count(), 6400u);
  ASSERT_EQ(m.boundary.size(), 1u);
  EXPECT_EQ(m.boundary[0].nodes.size(), (41u * 4u - 4u) * 5u);  // the outer ring of nodes, 5 layers
  EXPECT_TRUE(m.boundary[0].particles.empty());
  EXPECT_TRUE(std::isnan(m.boundary[0].velocity.z()));
  EXPECT_EQ(m.tracers[0].target, Tracer::Target::node);
  EXPECT_NEAR((m.mesh.node_position[static_cast<std::size_t>(m.tracers[0].index)] - Vec3(0, 0, 2e-3)).norm(), 0, 1e-15);
  EXPECT_EQ(m.tracers[1].target, Tracer::Target::particle);
  EXPECT_DOUBLE_EQ(m.particles.velocity[0].z(), -1000.0);
  EXPECT_DOUBLE_EQ(m.mesh.node_velocity[0].z(), 0.0);
}

// The plate stage's own resolution: the FEM body of a model meshed again at half its element
// size, at the place the model's parameters (after --set) put it, with the model's materials,
// its rim set rebuilt and the DEM body, its tracer and its boundary set left out.
TEST(Discretize, RemeshFemKeepsThePlateAtAnotherElementSize) {
  const std::string text = R"(version: 1
parameters: {standoff: 5 mm, plate_size: 1 mm}
materials: {al: {library: Al6061-T6, density: 2800}}
bodies:
  - {name: plate, method: fem, material: al, shape: {type: box, min: [-10 mm, -10 mm, -2 mm], max: [10 mm, 10 mm, 0], transform: {translation: [0, 0, -$standoff]}}, spacing: $plate_size}
  - {name: ball, material: al, shape: {type: sphere, center: [0, 0, 3 mm], radius: 0.9 mm}, spacing: 0.3 mm, velocity: [0, 0, -1 km/s]}
boundary:
  - {name: rim, body: plate, region: {type: hollow_box, min: [-10 mm, -10 mm, -1 m], max: [10 mm, 10 mm, 1 m], wall: 0.1 mm}, velocity: [0, 0, 0]}
  - {name: hold, body: ball, region: {type: box, min: [-1 mm, -1 mm, 2 mm], max: [1 mm, 1 mm, 4 mm]}, velocity: [0, 0, 0]}
tracers:
  - {name: centre, position: [0, 0, -7 mm], body: plate}
  - {name: ball_top, position: [0, 0, 4 mm], body: ball}
)";
  const Model model =
      geometry::discretize(io::parse_scene_text(text, "scene.yaml", SHARD_SOURCE_DIR, {{"standoff", "8 mm"}}), library());
  ASSERT_EQ(model.scene_parameters.at("standoff"), "8 mm");
  Model with_settings = model;
  with_settings.run.hourglass = "stiffness";  // as a model file's /config may hold it
  const Model plate = geometry::remesh_fem(with_settings, 0.5e-3);
  EXPECT_EQ(plate.run.hourglass, "stiffness");
  EXPECT_EQ(model.mesh.element_count(), 20u * 20u * 2u);
  EXPECT_EQ(plate.mesh.element_count(), 40u * 40u * 4u);
  EXPECT_EQ(plate.particles.size(), 0u);
  // Where --set put it: front face at z = -8 mm, not at the scene's default -5 mm.
  double top = -1, bottom = 1, mass = 0;
  for (const auto& x : plate.mesh.node_position) {
    top = std::max(top, x.z());
    bottom = std::min(bottom, x.z());
  }
  for (double m : plate.mesh.node_mass) mass += m;
  EXPECT_NEAR(top, -8e-3, 1e-15);
  EXPECT_NEAR(bottom, -10e-3, 1e-15);
  // The model's material (density overridden by the scene): 2800 kg/m^3 times 20 x 20 x 2 mm^3.
  EXPECT_NEAR(mass, 2800 * 800e-9, 1e-12 * mass);
  ASSERT_EQ(plate.materials.size(), model.materials.size());
  EXPECT_EQ(plate.materials[0].library, "Al6061-T6");
  ASSERT_EQ(plate.boundary.size(), 1u);
  EXPECT_EQ(plate.boundary[0].nodes.size(), (41u * 4u - 4u) * 5u);  // the outer ring, 5 layers of nodes
  ASSERT_EQ(plate.tracers.size(), 1u);
  EXPECT_EQ(plate.tracers[0].name, "centre");
}

TEST(Discretize, MassPointBodiesAreUnbondedLatticePoints) {
  const Model m = discretize_text(R"(version: 1
materials: {al: {library: Al6061-T6}}
bodies:
  - {name: cloud, method: masspoints, material: al, shape: {type: box, min: [0, 0, 0], max: [2 mm, 2 mm, 2 mm]}, spacing: 0.5 mm, lattice: sc, velocity: [1 km/s, 0, 0]}
)");
  EXPECT_EQ(m.particles.size(), 0u);
  EXPECT_EQ(m.bonds.size(), 0u);
  ASSERT_EQ(m.masspoints.size(), 64u);  // 4^3
  double mass = 0;
  for (double q : m.masspoints.mass) mass += q;
  EXPECT_NEAR(mass, 2703 * 8e-9, 1e-15);  // exact: 2 mm holds 4 planes of 0.5 mm
  EXPECT_EQ(m.masspoints.fragment[0], -1);
  EXPECT_DOUBLE_EQ(m.masspoints.velocity[63].x(), 1000.0);
}

TEST(Discretize, OnlyDemBodiesOfOneLatticeJoin) {
  std::string mixed = two("2 mm", ", joined_with: a");
  mixed.replace(mixed.rfind("lattice: sc"), 11, "lattice: fcc");
  try {
    (void)discretize_text(mixed);
    ADD_FAILURE() << "joined fcc and sc accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("must share its lattice and spacing"), std::string::npos) << e.what();
  }
}
