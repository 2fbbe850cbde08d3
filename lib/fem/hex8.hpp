// Geometry of the eight-node hexahedron with one-point integration (Flanagan & Belytschko,
// "A uniform strain hexahedron and quadrilateral with orthogonal hourglass control",
// IJNME 17 (1981) 679–706). Node order is VTK_HEXAHEDRON: 0–3 the bottom face counter-
// clockwise seen from above, 4–7 the top face above them.
#pragma once

#include <array>
#include <cmath>

#include "core/model.hpp"

namespace shard::fem {

// Natural coordinates (xi, eta, zeta) of the eight nodes.
inline constexpr std::array<std::array<double, 3>, 8> hex8_natural = {{
    {-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
    {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1},
}};

// The four hourglass base vectors h_a (FB eq. 31): xi*eta, eta*zeta, zeta*xi, xi*eta*zeta
// at the nodes. They are orthogonal to the constant and linear fields on the reference cube.
inline constexpr std::array<std::array<double, 8>, 4> hourglass_base = [] {
  std::array<std::array<double, 8>, 4> h{};
  for (int i = 0; i < 8; ++i) {
    const auto& x = hex8_natural[i];
    h[0][i] = x[0] * x[1];
    h[1][i] = x[1] * x[2];
    h[2][i] = x[2] * x[0];
    h[3][i] = x[0] * x[1] * x[2];
  }
  return h;
}();

// Projections h_a . w of a nodal field w on the four hourglass base vectors, a = 0..3 as in
// hourglass_base, by the shared partial sums of a fast Walsh transform (18 additions).
inline std::array<double, 4> hourglass_project(const std::array<double, 8>& w) {
  const double u01 = w[0] - w[1], u23 = w[2] - w[3], s01 = w[0] + w[1], s23 = w[2] + w[3];
  const double u45 = w[4] - w[5], u67 = w[6] - w[7], s45 = w[4] + w[5], s67 = w[6] + w[7];
  const double d_bottom = u01 + u23, d_top = u45 + u67;
  return {d_bottom + d_top, (s01 - s23) - (s45 - s67), (u01 - u23) - (u45 - u67), d_top - d_bottom};
}

// The nodal field sum_a k_a h_aI of four hourglass amplitudes k_a (the transpose of
// hourglass_project, 12 additions).
inline std::array<double, 8> hourglass_expand(const std::array<double, 4>& k) {
  const double p = k[0] + k[2], m = k[0] - k[2], s = k[1] + k[3], d = k[1] - k[3];
  return {p + d, s - p, m - s, -m - d, m - d, -m - s, p + s, d - p};
}

// The six faces, node lists ordered so that the right-hand normal points out of the element.
inline constexpr std::array<std::array<int, 4>, 6> hex8_faces = {{
    {0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7},
}};

// Coordinates of one element, relative to its node 0 (the volume and its derivatives are
// translation invariant; relative coordinates avoid cancellation far from the origin).
struct HexCoords {
  std::array<double, 8> x, y, z;
};

// The uniform-strain gradient operator B_I = (1/V) dV/dx_I (FB §3) as dV/dx_I, and the
// exact volume V = (1/3) sum_I x_I . dV/dx_I (V is homogeneous of degree 3 in the nodes).
struct HexGradient {
  std::array<double, 8> dvdx, dvdy, dvdz;  // m^2
  double volume = 0;                       // m^3
};

// The twelve edges of the hexahedron (node pairs).
inline constexpr std::array<std::array<int, 2>, 12> hex8_edges = {{
    {0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7},
}};

// dV/dx_I of the exact trilinear volume (FB eq. 79) in its compact edge form: with the edge
// sums E_ab = x_a + x_b, each face (a, b, c, d) of hex8_faces (outward cycle) gives its node a
// the term E_bc x E_cd / 12, and so on round the cycle; dV/dx_I is the sum over the three faces
// of I. It is the formula of LULESH's VoluDer with the 36 edge sums formed once instead of
// 288 times. Table: per face, its four edges in cycle order (index into hex8_edges).
inline constexpr std::array<std::array<int, 4>, 6> hex8_face_edges = {{
    {3, 2, 1, 0}, {4, 5, 6, 7}, {0, 9, 4, 8}, {1, 10, 5, 9}, {2, 11, 6, 10}, {3, 8, 7, 11},
}};

inline HexGradient hex8_gradient(const HexCoords& c) {
  std::array<double, 12> ex, ey, ez;
  for (int k = 0; k < 12; ++k) {
    const int a = hex8_edges[k][0], b = hex8_edges[k][1];
    ex[k] = c.x[a] + c.x[b];
    ey[k] = c.y[a] + c.y[b];
    ez[k] = c.z[a] + c.z[b];
  }
  HexGradient g;
  g.dvdx.fill(0.0);
  g.dvdy.fill(0.0);
  g.dvdz.fill(0.0);
  for (int f = 0; f < 6; ++f) {
    const auto& node = hex8_faces[f];
    const auto& edge = hex8_face_edges[f];
    for (int j = 0; j < 4; ++j) {
      // Node node[j] takes the cross product of the two edges of the face it does not touch.
      const int p = edge[(j + 1) % 4], q = edge[(j + 2) % 4];
      const auto n = static_cast<std::size_t>(node[j]);
      g.dvdx[n] += ey[p] * ez[q] - ez[p] * ey[q];
      g.dvdy[n] += ez[p] * ex[q] - ex[p] * ez[q];
      g.dvdz[n] += ex[p] * ey[q] - ey[p] * ex[q];
    }
  }
  constexpr double twelfth = 1.0 / 12.0;
  double v = 0;
  for (int i = 0; i < 8; ++i) {
    g.dvdx[i] *= twelfth;
    g.dvdy[i] *= twelfth;
    g.dvdz[i] *= twelfth;
    v += c.x[i] * g.dvdx[i] + c.y[i] * g.dvdy[i] + c.z[i] * g.dvdz[i];
  }
  g.volume = v / 3.0;
  return g;
}

// Largest face area (m^2): with the volume it gives the characteristic length L_e = V / A_max
// of the explicit time-step bound dt <= L_e / c (Hallquist, LS-DYNA Theory Manual §19).
inline double hex8_max_face_area(const HexCoords& c) {
  double amax = 0;
  for (const auto& f : hex8_faces) {
    // Quadrilateral area = |d1 x d2| / 2 with the diagonals d1, d2.
    double ax = c.x[f[2]] - c.x[f[0]], ay = c.y[f[2]] - c.y[f[0]], az = c.z[f[2]] - c.z[f[0]];
    double bx = c.x[f[3]] - c.x[f[1]], by = c.y[f[3]] - c.y[f[1]], bz = c.z[f[3]] - c.z[f[1]];
    double nx = ay * bz - az * by, ny = az * bx - ax * bz, nz = ax * by - ay * bx;
    amax = std::max(amax, nx * nx + ny * ny + nz * nz);
  }
  return 0.5 * std::sqrt(amax);
}

// det J of the trilinear map at natural coordinates (xi, eta, zeta) in [-1, 1]^3.
double hex8_jacobian(const HexCoords& c, double xi, double eta, double zeta);

// Exact volume by 2x2x2 Gauss quadrature of det J (exact for the trilinear map; used to
// check hex8_gradient and for mesh set-up, not in the hot loop).
double hex8_volume_gauss(const HexCoords& c);

// Gathers the coordinates of element e relative to its node 0.
inline HexCoords gather_coords(const Mesh& mesh, std::size_t e) {
  HexCoords c;
  const auto& h = mesh.hex8[e];
  const Vec3& x0 = mesh.node_position[static_cast<std::size_t>(h[0])];
  for (int i = 0; i < 8; ++i) {
    const Vec3& x = mesh.node_position[static_cast<std::size_t>(h[i])];
    c.x[i] = x[0] - x0[0];
    c.y[i] = x[1] - x0[1];
    c.z[i] = x[2] - x0[2];
  }
  return c;
}

}  // namespace shard::fem
