#include "fem/surface.hpp"

#include <algorithm>
#include <cmath>

#include "fem/hex8.hpp"

namespace shard::fem {

ExteriorSurface::ExteriorSurface(const Mesh& mesh) {
  struct Entry {
    std::array<Index, 4> key;  // the face's nodes, sorted
    std::uint32_t slot;        // element * 6 + local face
  };
  std::vector<Entry> all(mesh.element_count() * 6);
  for (std::size_t e = 0; e < mesh.element_count(); ++e)
    for (int f = 0; f < 6; ++f) {
      auto& entry = all[e * 6 + static_cast<std::size_t>(f)];
      for (int k = 0; k < 4; ++k) entry.key[k] = mesh.hex8[e][hex8_faces[f][k]];
      std::sort(entry.key.begin(), entry.key.end());
      entry.slot = static_cast<std::uint32_t>(e * 6 + static_cast<std::size_t>(f));
    }
  std::sort(all.begin(), all.end(),
            [](const Entry& a, const Entry& b) { return a.key != b.key ? a.key < b.key : a.slot < b.slot; });
  face_slot_.resize(all.size());
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (i == 0 || all[i].key != all[i - 1].key) group_start_.push_back(static_cast<std::uint32_t>(i));
    face_slot_[i] = all[i].slot;
  }
  group_start_.push_back(static_cast<std::uint32_t>(all.size()));
  rebuild(mesh);
}

void ExteriorSurface::rebuild(const Mesh& mesh) {
  faces_.clear();
  for (std::size_t g = 0; g + 1 < group_start_.size(); ++g) {
    std::uint32_t live = 0, slot = 0;
    for (std::uint32_t i = group_start_[g]; i < group_start_[g + 1]; ++i)
      if (!mesh.eroded[face_slot_[i] / 6]) {
        ++live;
        slot = face_slot_[i];
      }
    if (live != 1) continue;
    SurfaceFace face;
    face.element = slot / 6;
    face.slot = slot;
    face.uncovered = group_start_[g + 1] - group_start_[g] > 1;
    for (int k = 0; k < 4; ++k) face.node[k] = mesh.hex8[face.element][hex8_faces[slot % 6][k]];
    faces_.push_back(face);
  }
}

std::array<double, 3> closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 ab = b - a, ac = c - a, ap = p - a;
  double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  Vec3 bp = p - b;
  double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  Vec3 cp = p - c;
  double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  double denom = 1.0 / (va + vb + vc);
  double v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

double face_stiffness(const Solid& solid, const Mesh& mesh, std::size_t element) {
  const auto& mat = solid.materials[static_cast<std::size_t>(mesh.element_material[element])];
  return contact_penalty_scale * mat.bulk_modulus * std::cbrt(solid.reference_volume[element]);
}

double contact_row_dt(double m, double stiffness, double damping) {
  const double w = std::sqrt(2.0 * stiffness / m), z = damping / (2.0 * std::sqrt(stiffness * m));
  return 2.0 / w * (std::sqrt(1 + z * z) - z);
}

}  // namespace shard::fem
