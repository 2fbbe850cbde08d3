// The exterior surface of an FEM mesh and the geometry that its contacts share
// (masspoint_contact: debris and DEM particles on the faces; fem_contact: FEM bodies on each
// other's faces; docs/fem.md).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/model.hpp"
#include "fem/solid.hpp"

namespace shard::fem {

// A face of the exterior surface: the face of one live element that no other live element shares.
struct SurfaceFace {
  std::array<Index, 4> node;  // outward order
  std::size_t element;
  std::uint32_t slot;  // element * 6 + local face
  bool uncovered;      // shared with an eroded element: exposed by erosion
};

class ExteriorSurface {
 public:
  // The table of every face of every element grouped by its nodes (built once: erosion and
  // conversion remove elements but never add faces), and the surface of the live elements.
  explicit ExteriorSurface(const Mesh& mesh);
  // The faces that exactly one live (not eroded, not converted) element holds, in the order of
  // their sorted nodes.
  void rebuild(const Mesh& mesh);
  [[nodiscard]] const std::vector<SurfaceFace>& faces() const { return faces_; }

 private:
  std::vector<std::uint32_t> face_slot_;  // element * 6 + local face, grouped by shared face
  std::vector<std::uint32_t> group_start_;
  std::vector<SurfaceFace> faces_;
};

// Closest point of triangle (a, b, c) to p as barycentric weights (Ericson, "Real-Time
// Collision Detection", §5.1.5).
std::array<double, 3> closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// The penalty stiffness of a face, N/m: the LS-DYNA segment form k = f_s K A^2 / V
// (Hallquist, LS-DYNA Theory Manual §23.8) with f_s = 1, K the element's bulk modulus and
// A^2 / V taken on the reference element as V0^(1/3) (A^2 / V = h for a cube of edge h), so
// that a face does not stiffen as its element is crushed.
inline constexpr double contact_penalty_scale = 1.0;  // f_s
double face_stiffness(const Solid& solid, const Mesh& mesh, std::size_t element);

// The stable step of one row of a contact's stiffness and damping (K, C summed over the pairs
// of a point or node of mass m, each pair's weights summing to 1 on either side): by
// Gershgorin its frequencies are w^2 <= 2 K / m, and central differences keep a damped
// oscillator of frequency w and damping ratio z = C / (2 sqrt(K m)) stable for
// dt <= (2 / w) (sqrt(1 + z^2) - z).
double contact_row_dt(double m, double stiffness, double damping);

}  // namespace shard::fem
