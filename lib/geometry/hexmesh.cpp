#include "geometry/hexmesh.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "core/error.hpp"
#include "fem/hex8.hpp"

namespace shard::geometry {

namespace {

// Elements along a length at element size h: max(1, round(length / h)).
Index cells_for(double length, double h) { return std::max<Index>(1, static_cast<Index>(std::llround(length / h))); }

}  // namespace

HexMesh mesh_box(const Vec3& min, const Vec3& max, const io::TransformSpec& transform, double h, double rho) {
  HexMesh m;
  const Vec3 size = max - min;
  for (int a = 0; a < 3; ++a) m.cells[a] = cells_for(size[a], h);
  const Index nx = m.cells[0], ny = m.cells[1], nz = m.cells[2];
  const Vec3 step(size.x() / static_cast<double>(nx), size.y() / static_cast<double>(ny),
                  size.z() / static_cast<double>(nz));

  auto node = [&](Index i, Index j, Index k) { return i + (nx + 1) * (j + (ny + 1) * k); };
  const auto nodes = static_cast<std::size_t>((nx + 1) * (ny + 1) * (nz + 1));
  m.node_position.resize(nodes);
  m.node_mass.assign(nodes, 0.0);
  for (Index k = 0; k <= nz; ++k)
    for (Index j = 0; j <= ny; ++j)
      for (Index i = 0; i <= nx; ++i) {
        // The last node of each axis sits exactly on max (no round-off from summing steps).
        const Vec3 local(i == nx ? max.x() : min.x() + static_cast<double>(i) * step.x(),
                         j == ny ? max.y() : min.y() + static_cast<double>(j) * step.y(),
                         k == nz ? max.z() : min.z() + static_cast<double>(k) * step.z());
        m.node_position[static_cast<std::size_t>(node(i, j, k))] = transform.rotation * local + transform.translation;
      }

  const double volume = step.prod();
  const double lumped = rho * volume / 8.0;
  m.hex8.reserve(static_cast<std::size_t>(nx * ny * nz));
  for (Index k = 0; k < nz; ++k)
    for (Index j = 0; j < ny; ++j)
      for (Index i = 0; i < nx; ++i) {
        const std::array<Index, 8> cell = {
            node(i, j, k),     node(i + 1, j, k),     node(i + 1, j + 1, k),     node(i, j + 1, k),
            node(i, j, k + 1), node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)};
        m.hex8.push_back(cell);
        for (Index n : cell) m.node_mass[static_cast<std::size_t>(n)] += lumped;
      }
  m.element_volume.assign(m.hex8.size(), volume);
  return m;
}

namespace {

// The cell's corners relative to its node 0, as the FEM solid takes them (fem/hex8.hpp).
fem::HexCoords coords_of(const std::vector<Vec3>& node, const std::array<Index, 8>& cell) {
  fem::HexCoords c;
  const Vec3& x0 = node[static_cast<std::size_t>(cell[0])];
  for (std::size_t n = 0; n < 8; ++n) {
    const Vec3 d = node[static_cast<std::size_t>(cell[n])] - x0;
    c.x[n] = d.x();
    c.y[n] = d.y();
    c.z[n] = d.z();
  }
  return c;
}

// A mesh in local coordinates being built: nodes, and cells turned so that they are not inverted.
struct LocalMesh {
  std::vector<Vec3> node;
  std::vector<std::array<Index, 8>> hex8;

  Index add(const Vec3& x) {
    node.push_back(x);
    return static_cast<Index>(node.size() - 1);
  }
  void cell(std::array<Index, 8> c) {
    if (fem::hex8_jacobian(coords_of(node, c), 0, 0, 0) < 0) {
      // Mirror the parent cube (swap the bottom and top faces): the same element, not inverted.
      for (std::size_t k = 0; k < 4; ++k) std::swap(c[k], c[k + 4]);
    }
    hex8.push_back(c);
  }
  [[nodiscard]] double volume() const {
    double v = 0;
    for (const auto& c : hex8) v += fem::hex8_volume_gauss(coords_of(node, c));
    return v;
  }
  // World positions, element volumes and lumped masses.
  [[nodiscard]] HexMesh finish(const io::TransformSpec& transform, double rho) const {
    HexMesh m;
    m.node_position.reserve(node.size());
    for (const Vec3& x : node) m.node_position.push_back(transform.rotation * x + transform.translation);
    m.hex8 = hex8;
    m.node_mass.assign(node.size(), 0.0);
    for (const auto& c : hex8) {
      const double v = fem::hex8_volume_gauss(coords_of(m.node_position, c));
      m.element_volume.push_back(v);
      for (Index n : c) m.node_mass[static_cast<std::size_t>(n)] += rho * v / 8.0;
    }
    return m;
  }
};

// Coordinates of n + 1 grid lines from a to b, the last exactly b.
std::vector<double> grid_lines(double a, double b, Index n) {
  std::vector<double> x;
  for (Index i = 0; i <= n; ++i)
    x.push_back(i == n ? b : a + (b - a) * static_cast<double>(i) / static_cast<double>(n));
  return x;
}

LocalMesh hollow_box(const io::ShapeSpec& s, double h, int wall_elements) {
  const Index through = wall_elements > 0 ? wall_elements : cells_for(s.wall, h);
  std::array<std::vector<double>, 3> line;
  std::array<Index, 3> first_inner{}, last_inner{};  // the cavity's cell range per axis
  for (int a = 0; a < 3; ++a) {
    const double lo = s.min[a], hi = s.max[a], in_lo = lo + s.wall, in_hi = hi - s.wall;
    auto& x = line[static_cast<std::size_t>(a)];
    x = grid_lines(lo, in_lo, through);
    const auto middle = grid_lines(in_lo, in_hi, cells_for(in_hi - in_lo, h));
    x.insert(x.end(), middle.begin() + 1, middle.end());
    const auto outer = grid_lines(in_hi, hi, through);
    first_inner[static_cast<std::size_t>(a)] = through;
    last_inner[static_cast<std::size_t>(a)] = static_cast<Index>(x.size()) - 1;  // cells below this line are inner
    x.insert(x.end(), outer.begin() + 1, outer.end());
  }
  auto in_cavity = [&](Index i, Index j, Index k) {
    const std::array<Index, 3> c{i, j, k};
    for (std::size_t a = 0; a < 3; ++a)
      if (c[a] < first_inner[a] || c[a] >= last_inner[a]) return false;
    return true;
  };
  const Index nx = static_cast<Index>(line[0].size()) - 1, ny = static_cast<Index>(line[1].size()) - 1,
              nz = static_cast<Index>(line[2].size()) - 1;
  LocalMesh m;
  std::map<std::array<Index, 3>, Index> index;
  auto node = [&](Index i, Index j, Index k) {
    auto [it, fresh] = index.try_emplace({i, j, k}, 0);
    if (fresh)
      it->second = m.add(Vec3(line[0][static_cast<std::size_t>(i)], line[1][static_cast<std::size_t>(j)],
                              line[2][static_cast<std::size_t>(k)]));
    return it->second;
  };
  for (Index k = 0; k < nz; ++k)
    for (Index j = 0; j < ny; ++j)
      for (Index i = 0; i < nx; ++i)
        if (!in_cavity(i, j, k))
          m.cell({node(i, j, k), node(i + 1, j, k), node(i + 1, j + 1, k), node(i, j + 1, k), node(i, j, k + 1),
                  node(i + 1, j, k + 1), node(i + 1, j + 1, k + 1), node(i, j + 1, k + 1)});
  return m;
}

// The O-grid of a disc of radius r in the plane: a square core [-a, a]^2, a = r/2, of N x N
// cells, and a ring of N_r cells from the square's boundary to the circle, point k of the 4N
// around at angle -pi/4 + (pi/2) k / N; the ring's nodes lie on the straight lines from the
// boundary point to the circle's. Returns the 2D nodes and quads.
struct Disc {
  std::vector<Eigen::Vector2d> node;
  std::vector<std::array<Index, 4>> quad;
};

Disc o_grid_disc(double r, double h) {
  const Index n = std::max<Index>(1, static_cast<Index>(std::llround(std::numbers::pi * r / (2.0 * h))));
  const double a = 0.5 * r;
  const Index rings = cells_for(r - a, h);
  const auto g = grid_lines(-a, a, n);
  Disc d;
  auto core = [&](Index i, Index j) { return j * (n + 1) + i; };
  for (Index j = 0; j <= n; ++j)
    for (Index i = 0; i <= n; ++i) d.node.emplace_back(g[static_cast<std::size_t>(i)], g[static_cast<std::size_t>(j)]);
  for (Index j = 0; j < n; ++j)
    for (Index i = 0; i < n; ++i) d.quad.push_back({core(i, j), core(i + 1, j), core(i + 1, j + 1), core(i, j + 1)});
  // The square's boundary, counter-clockwise from the corner (a, -a), as core nodes.
  std::vector<Index> boundary;
  for (Index m = 0; m < n; ++m) boundary.push_back(core(n, m));      // x = a, y rising
  for (Index m = 0; m < n; ++m) boundary.push_back(core(n - m, n));  // y = a, x falling
  for (Index m = 0; m < n; ++m) boundary.push_back(core(0, n - m));  // x = -a, y falling
  for (Index m = 0; m < n; ++m) boundary.push_back(core(m, 0));      // y = -a, x rising
  const Index around = 4 * n;
  std::vector<std::vector<Index>> ring(static_cast<std::size_t>(rings) + 1);
  ring[0] = boundary;
  for (Index l = 1; l <= rings; ++l)
    for (Index k = 0; k < around; ++k) {
      const double angle =
          -0.25 * std::numbers::pi + 0.5 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(n);
      const Eigen::Vector2d s = d.node[static_cast<std::size_t>(boundary[static_cast<std::size_t>(k)])];
      const Eigen::Vector2d c(r * std::cos(angle), r * std::sin(angle));
      const double t = static_cast<double>(l) / static_cast<double>(rings);
      d.node.push_back(s + t * (c - s));
      ring[static_cast<std::size_t>(l)].push_back(static_cast<Index>(d.node.size() - 1));
    }
  for (Index l = 0; l < rings; ++l)
    for (Index k = 0; k < around; ++k) {
      const auto k1 = static_cast<std::size_t>((k + 1) % around), k0 = static_cast<std::size_t>(k);
      const auto& in = ring[static_cast<std::size_t>(l)];
      const auto& out = ring[static_cast<std::size_t>(l) + 1];
      d.quad.push_back({in[k0], in[k1], out[k1], out[k0]});
    }
  return d;
}

// An orthonormal frame (e1, e2, axis) with e1 x e2 = axis.
std::array<Vec3, 3> frame_of(const Vec3& axis) {
  const Vec3 helper = std::abs(axis.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 e1 = axis.cross(helper).normalized();
  return {e1, axis.cross(e1), axis};
}

LocalMesh cylinder(const io::ShapeSpec& s, double h) {
  const Vec3 along = s.end - s.start;
  const double length = along.norm();
  const auto [e1, e2, axis] = frame_of(along / length);
  Disc disc = o_grid_disc(s.radius, h);
  // The disc's polygon is smaller than the circle: scale it so that the areas agree.
  double area = 0;
  for (const auto& q : disc.quad) {
    const auto& p0 = disc.node[static_cast<std::size_t>(q[0])];
    const auto& p1 = disc.node[static_cast<std::size_t>(q[1])];
    const auto& p2 = disc.node[static_cast<std::size_t>(q[2])];
    const auto& p3 = disc.node[static_cast<std::size_t>(q[3])];
    const Eigen::Vector2d d1 = p2 - p0, d2 = p3 - p1;
    area += 0.5 * std::abs(d1.x() * d2.y() - d1.y() * d2.x());
  }
  const double scale = std::sqrt(std::numbers::pi * s.radius * s.radius / area);
  const auto layers = grid_lines(0.0, length, cells_for(length, h));
  LocalMesh m;
  const auto per_layer = static_cast<Index>(disc.node.size());
  for (double z : layers)
    for (const auto& p : disc.node) m.add(s.start + scale * (p.x() * e1 + p.y() * e2) + z * axis);
  for (Index l = 0; l + 1 < static_cast<Index>(layers.size()); ++l)
    for (const auto& q : disc.quad) {
      const Index lo = l * per_layer, hi = (l + 1) * per_layer;
      m.cell({lo + q[0], lo + q[1], lo + q[2], lo + q[3], hi + q[0], hi + q[1], hi + q[2], hi + q[3]});
    }
  return m;
}

// The cube-sphere: a cube core [-a, a]^3, a = r/2, of N^3 cells, and on each of its six faces
// a shell of N_r layers out to the sphere, the node above the face point s at layer l on the
// line from s to r s / |s|.
LocalMesh sphere(const io::ShapeSpec& s, double h) {
  const double r = s.radius, a = 0.5 * r;
  const Index n = std::max<Index>(1, static_cast<Index>(std::llround(std::numbers::pi * r / (2.0 * h))));
  const Index layers = cells_for(r - a, h);
  const auto g = grid_lines(-a, a, n);
  LocalMesh m;
  std::map<std::array<Index, 4>, Index> index;  // (i, j, k, layer) -> node
  auto node = [&](Index i, Index j, Index k, Index l) {
    auto [it, fresh] = index.try_emplace({i, j, k, l}, 0);
    if (fresh) {
      const Vec3 p(g[static_cast<std::size_t>(i)], g[static_cast<std::size_t>(j)], g[static_cast<std::size_t>(k)]);
      const double t = static_cast<double>(l) / static_cast<double>(layers);
      it->second = m.add(p + t * (r * p.normalized() - p));
    }
    return it->second;
  };
  auto hex = [&](const std::array<std::array<Index, 4>, 8>& c) {
    std::array<Index, 8> cell{};
    for (std::size_t q = 0; q < 8; ++q) cell[q] = node(c[q][0], c[q][1], c[q][2], c[q][3]);
    m.cell(cell);
  };
  for (Index k = 0; k < n; ++k)
    for (Index j = 0; j < n; ++j)
      for (Index i = 0; i < n; ++i)
        hex({{{i, j, k, 0},
              {i + 1, j, k, 0},
              {i + 1, j + 1, k, 0},
              {i, j + 1, k, 0},
              {i, j, k + 1, 0},
              {i + 1, j, k + 1, 0},
              {i + 1, j + 1, k + 1, 0},
              {i, j + 1, k + 1, 0}}});
  // Each face: the axis it is normal to, and which end of the grid it lies at.
  for (int axis = 0; axis < 3; ++axis)
    for (Index side : {Index{0}, n}) {
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      auto at = [&](Index p, Index q, Index l) {
        std::array<Index, 4> c{};
        c[static_cast<std::size_t>(axis)] = side;
        c[static_cast<std::size_t>(u)] = p;
        c[static_cast<std::size_t>(v)] = q;
        c[3] = l;
        return c;
      };
      for (Index l = 0; l < layers; ++l)
        for (Index q = 0; q < n; ++q)
          for (Index p = 0; p < n; ++p)
            hex({at(p, q, l), at(p + 1, q, l), at(p + 1, q + 1, l), at(p, q + 1, l), at(p, q, l + 1),
                 at(p + 1, q, l + 1), at(p + 1, q + 1, l + 1), at(p, q + 1, l + 1)});
    }
  // Scaled about the centre so that the volume is the sphere's.
  const double scale = std::cbrt(4.0 / 3.0 * std::numbers::pi * r * r * r / m.volume());
  for (Vec3& x : m.node) x = s.center + scale * x;
  return m;
}

}  // namespace

HexMesh mesh_shape(const io::ShapeSpec& shape, double h, int wall_elements, double rho, const std::string& body) {
  if (shape.type == "box") return mesh_box(shape.min, shape.max, shape.transform, h, rho);
  if (shape.type == "hollow_box") return hollow_box(shape, h, wall_elements).finish(shape.transform, rho);
  if (shape.type == "cylinder") return cylinder(shape, h).finish(shape.transform, rho);
  if (shape.type == "sphere") return sphere(shape, h).finish(shape.transform, rho);
  throw InputError(shape.where + ": fem body '" + body + "' is a " + shape.type +
                   "; FEM bodies are meshed as box, hollow_box, cylinder or sphere");
}

MeshQuality check_quality(const HexMesh& mesh, const std::string& body) {
  MeshQuality q;
  for (std::size_t e = 0; e < mesh.hex8.size(); ++e) {
    const fem::HexCoords c = coords_of(mesh.node_position, mesh.hex8[e]);
    const double v = fem::hex8_volume_gauss(c);
    double j_min = std::numeric_limits<double>::infinity();
    for (const auto& n : fem::hex8_natural) j_min = std::min(j_min, fem::hex8_jacobian(c, n[0], n[1], n[2]));
    double longest = 0, shortest = std::numeric_limits<double>::infinity();
    for (const auto& k : fem::hex8_edges) {
      const Vec3 d(c.x[k[1]] - c.x[k[0]], c.y[k[1]] - c.y[k[0]], c.z[k[1]] - c.z[k[0]]);
      longest = std::max(longest, d.norm());
      shortest = std::min(shortest, d.norm());
    }
    const double ratio = j_min / (std::abs(v) / 8.0), aspect = longest / shortest;
    if (!(ratio > 0))
      throw InputError("fem body '" + body + "': element " + std::to_string(e) +
                       " is inverted or degenerate (smallest corner Jacobian " + std::to_string(ratio) +
                       " of its mean); refine the mesh");
    if (!(aspect <= max_aspect_ratio))
      throw InputError("fem body '" + body + "': element " + std::to_string(e) + " has an aspect ratio of " +
                       std::to_string(aspect) + " (longest over shortest edge, at most " +
                       std::to_string(static_cast<int>(max_aspect_ratio)) +
                       "); make the spacing closer to the wall thickness over wall_elements");
    q.min_jacobian_ratio = std::min(q.min_jacobian_ratio, ratio);
    q.max_aspect_ratio = std::max(q.max_aspect_ratio, aspect);
  }
  return q;
}

}  // namespace shard::geometry
