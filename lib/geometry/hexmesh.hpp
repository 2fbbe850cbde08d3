// Structured hex8 meshes of the FEM bodies' shapes (docs/scene-format.md, "FEM bodies").
// A box of edges L_a is cut into n_a = max(1, round(L_a / h)) elements per axis, so element
// edges are L_a / n_a (within a factor 2/3..2 of the requested size h, exact when h divides
// L_a). Node order of a cell is the VTK_HEXAHEDRON order: the bottom face (k) counter-clockwise
// seen from +z, then the top face (k + 1) in the same order. Mass is lumped: each element
// gives rho V_e / 8 to each of its nodes, so the nodal masses sum to rho times the volume.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "io/scene.hpp"

namespace shard::geometry {

struct HexMesh {
  std::array<Index, 3> cells{};     // elements along x, y, z (local)
  std::vector<Vec3> node_position;  // world, m
  std::vector<std::array<Index, 8>> hex8;
  std::vector<double> node_mass;       // kg
  std::vector<double> element_volume;  // m^3
};

// Meshes a box (local min/max plus transform) at element size h with density rho.
HexMesh mesh_box(const Vec3& min, const Vec3& max, const io::TransformSpec& transform, double h, double rho);

// Meshes a FEM body's shape at in-plane element size h with density rho:
//  - box: mesh_box;
//  - hollow_box: the box's grid with its lines at the cavity's faces, each wall `wall_elements`
//    elements thick (0: max(1, round(wall / h))), the cavity's cells left out; walls share
//    their edge and corner nodes;
//  - cylinder: an O-grid cross-section (a square core of half the radius, a ring mapped onto
//    the circle; about pi r / (2 h) cells a quarter turn) extruded along the axis;
//  - sphere: the same in three dimensions (a cube core, six shells mapped onto the sphere).
// The mapped meshes are scaled about their axis or centre so that their volume is the
// shape's (a polygon of straight-edged faces is smaller than the circle it is mapped onto);
// the lumped node masses then sum to rho times the shape's volume. Elements are ordered so
// that every corner Jacobian is positive. Other shapes are an InputError naming `body`.
HexMesh mesh_shape(const io::ShapeSpec& shape, double h, int wall_elements, double rho, const std::string& body);

// What check_quality found: the smallest corner Jacobian over the element's volume / 8 (1 for a
// cube, <= 0 for an inverted or degenerate corner) and the largest edge over the smallest.
struct MeshQuality {
  double min_jacobian_ratio = 1;
  double max_aspect_ratio = 1;
};
inline constexpr double max_aspect_ratio = 100;  // refused above: thin walls stay well inside it
// The mesh's quality; an InputError naming `body` if a corner Jacobian is not positive or an
// element's aspect ratio exceeds max_aspect_ratio.
MeshQuality check_quality(const HexMesh& mesh, const std::string& body);

}  // namespace shard::geometry
