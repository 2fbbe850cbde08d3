// Synthetic models with known fragments: simple-cubic blocks of bonded particles, rods,
// plates, and cuts that break every bond crossing a plane.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <vector>

#include "core/model.hpp"

namespace shard::testing {

inline constexpr double aluminium_density = 2703.0;  // kg/m^3, Al 6061-T6 (reference-data.md §3)

inline Model empty_model(int bodies = 1) {
  Model m;
  m.scene_name = "synthetic";
  m.scene_text = "version: 1\nname: synthetic\n";
  Material al;
  al.name = "plate_al";
  al.library = "Al6061-T6";
  al.density = aluminium_density;
  al.youngs_modulus = 68.9e9;
  al.poisson_ratio = 0.33;
  m.materials.push_back(al);
  Material steel = al;
  steel.name = "steel";
  steel.density = 7830;
  m.materials.push_back(steel);
  for (int b = 0; b < bodies; ++b) {
    Body body;
    body.name = "body" + std::to_string(b);
    body.spacing = 1e-3;
    m.bodies.push_back(body);
  }
  return m;
}

// Adds an nx × ny × nz simple-cubic block of spacing s with its lower corner centre at
// `origin`, bonded to its six nearest neighbours. Particles get radius s/2 and the mass of
// their lattice cell, ρ s³. Returns the index of the first particle added.
inline std::size_t add_block(Model& m, int nx, int ny, int nz, double s, const Vec3& origin, std::int32_t body = 0,
                             std::int32_t material = 0) {
  auto& p = m.particles;
  const std::size_t first = p.size();
  const double rho = m.materials[material].density;
  auto index = [&](int x, int y, int z) { return static_cast<Index>(first + ((z * ny) + y) * nx + x); };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        p.id.push_back(static_cast<Index>(p.id.size()));
        p.position.push_back(origin + s * Vec3(x, y, z));
        p.velocity.push_back(m.bodies[body].velocity);
        p.force.push_back(Vec3::Zero());
        p.radius.push_back(0.5 * s);
        p.mass.push_back(rho * s * s * s);
        p.volume.push_back(s * s * s);
        p.material.push_back(material);
        p.body.push_back(body);
      }
  auto bond = [&](Index i, Index j) {
    m.bonds.i.push_back(i);
    m.bonds.j.push_back(j);
    m.bonds.rest_length.push_back(s);
    m.bonds.stiffness.push_back(1e5);
    m.bonds.broken.push_back(0);
  };
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        if (x + 1 < nx) bond(index(x, y, z), index(x + 1, y, z));
        if (y + 1 < ny) bond(index(x, y, z), index(x, y + 1, z));
        if (z + 1 < nz) bond(index(x, y, z), index(x, y, z + 1));
      }
  return first;
}

// Adds an FEM bar of `elements` cubes of edge h along x, its first node at `origin`: nodes
// (i, j, k), i = 0 .. elements, j, k in {0, 1}, each with the lumped mass ρ h³ / 8 of every
// element it belongs to. Returns the index of the first node added.
inline std::size_t add_bar_mesh(Model& m, int elements, double h, const Vec3& origin, std::int32_t body = 0,
                                std::int32_t material = 0) {
  Mesh& mesh = m.mesh;
  const std::size_t first = mesh.node_count(), first_element = mesh.element_count();
  const double corner_mass = m.materials[material].density * h * h * h / 8;
  auto node = [&](int i, int j, int k) {
    return static_cast<Index>(first + static_cast<std::size_t>(4 * i + 2 * j + k));
  };
  mesh.resize_nodes(first + static_cast<std::size_t>(4 * (elements + 1)));
  for (int i = 0; i <= elements; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        const auto a = static_cast<std::size_t>(node(i, j, k));
        mesh.node_id[a] = static_cast<Index>(a);
        mesh.node_position[a] = origin + h * Vec3(i, j, k);
        mesh.node_velocity[a] = m.bodies[body].velocity;
      }
  mesh.resize_elements(first_element + static_cast<std::size_t>(elements));
  for (int i = 0; i < elements; ++i) {
    const std::size_t e = first_element + static_cast<std::size_t>(i);
    mesh.hex8[e] = {node(i, 0, 0), node(i + 1, 0, 0), node(i + 1, 1, 0), node(i, 1, 0),
                    node(i, 0, 1), node(i + 1, 0, 1), node(i + 1, 1, 1), node(i, 1, 1)};
    for (Index a : mesh.hex8[e]) mesh.node_mass[static_cast<std::size_t>(a)] += corner_mass;
    mesh.element_material[e] = material;
    mesh.element_body[e] = body;
  }
  return first;
}

// Breaks every bond whose particles lie on opposite sides of the plane n·x = d.
inline void cut(Model& m, const Vec3& n, double d) {
  for (std::size_t b = 0; b < m.bonds.size(); ++b) {
    double si = n.dot(m.particles.position[m.bonds.i[b]]) - d;
    double sj = n.dot(m.particles.position[m.bonds.j[b]]) - d;
    if (si * sj < 0) m.bonds.broken[b] = 1;
  }
}

// NASA X, Y, Z of a solid point set given by its corners, by brute force independent of
// the library: X the largest corner distance, Y the largest width over 36 000 directions
// orthogonal to X, Z the width along X × Y.
inline Vec3 nasa_extents_of_corners(const std::vector<Vec3>& corners) {
  double x = 0;
  Vec3 ux = Vec3::UnitX();
  for (const auto& a : corners)
    for (const auto& b : corners)
      if ((a - b).norm() > x) x = (a - b).norm(), ux = (b - a) / x;
  Vec3 helper = std::abs(ux.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  Vec3 e1 = ux.cross(helper).normalized(), e2 = ux.cross(e1);
  auto width = [&](const Vec3& u) {
    double lo = 1e300, hi = -1e300;
    for (const auto& c : corners) lo = std::min(lo, c.dot(u)), hi = std::max(hi, c.dot(u));
    return hi - lo;
  };
  double y = 0;
  Vec3 uy = e1;
  for (int k = 0; k < 36000; ++k) {
    double t = M_PI * k / 36000.0;
    Vec3 u = std::cos(t) * e1 + std::sin(t) * e2;
    if (width(u) > y) y = width(u), uy = u;
  }
  return {x, y, width(ux.cross(uy))};
}

inline std::vector<Vec3> box_corners(const Vec3& size) {
  std::vector<Vec3> c;
  for (int k = 0; k < 8; ++k) c.emplace_back(k & 1 ? size.x() : 0, k & 2 ? size.y() : 0, k & 4 ? size.z() : 0);
  return c;
}

}  // namespace shard::testing
