#include "fragments/census.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>

#include "core/error.hpp"
#include "fragments/components.hpp"
#include "fragments/shape.hpp"

namespace shard::fragments {

Census::Census(std::vector<double> lc) : lc_(std::move(lc)), count_(lc_.size()) {
  for (std::size_t k = 0; k < lc_.size(); ++k)
    if (!(lc_[k] > 0) || !std::isfinite(lc_[k]) || (k > 0 && !(lc_[k] > lc_[k - 1])))
      throw InputError("--census: the sizes must be positive, finite and increasing");
}

// The fragments are labelled and measured as shard-fragments does (components.hpp,
// measure_shape over the members in member order), but only those that can reach the
// smallest size are measured: L_c = (x + y + z)/3 + 2 R_mean with y, z <= x, and x (the
// largest chord of the centres) at most the diagonal of their box, so a fragment whose
// diagonal + 2 R_max is below the smallest size cannot count (most of a cloud's fragments
// are one or two particles).
void Census::sample(const Model& model, bool mesh_members) {
  const Particles& p = model.particles;
  const Mesh& mesh = model.mesh;
  const std::size_t n = p.size(), nodes = mesh_members ? mesh.node_count() : 0;
  Labels labels = label_components(model, mesh_members);
  const std::size_t f_count = labels.count;
  const auto label = [&](std::size_t v) { return v < n ? labels.particle_fragment[v] : labels.node_fragment[v - n]; };
  const auto position = [&](std::size_t v) -> const Vec3& { return v < n ? p.position[v] : mesh.node_position[v - n]; };
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> mass(f_count, 0.0);
  std::vector<Vec3> lo(f_count, Vec3::Constant(inf)), hi(f_count, Vec3::Constant(-inf));
  double radius_max = 0;
  for (std::size_t v = 0; v < n + nodes; ++v) {
    if (label(v) < 0) continue;
    const auto f = static_cast<std::size_t>(label(v));
    mass[f] += v < n ? p.mass[v] : mesh.node_mass[v - n];
    lo[f] = lo[f].cwiseMin(position(v));
    hi[f] = hi[f].cwiseMax(position(v));
    if (v < n) radius_max = std::max(radius_max, p.radius[v]);
  }
  // The members of the fragments that may count, in member order.
  std::vector<std::int64_t> slot(f_count, -1);
  std::vector<std::size_t> offset{0};
  for (std::size_t f = 0; f < f_count; ++f)
    if ((hi[f] - lo[f]).norm() + 2.0 * radius_max >= lc_.front()) {
      slot[f] = static_cast<std::int64_t>(offset.size() - 1);
      offset.push_back(0);
    }
  for (std::size_t v = 0; v < n + nodes; ++v)
    if (label(v) >= 0)
      if (auto s = slot[static_cast<std::size_t>(label(v))]; s >= 0) ++offset[static_cast<std::size_t>(s) + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<std::size_t> members(offset.back()), cursor(offset.begin(), offset.end() - 1);
  for (std::size_t v = 0; v < n + nodes; ++v)
    if (label(v) >= 0)
      if (auto s = slot[static_cast<std::size_t>(label(v))]; s >= 0) members[cursor[static_cast<std::size_t>(s)]++] = v;
  std::vector<std::int64_t> counts(lc_.size(), 0);
  std::vector<Vec3> centres;
  for (std::size_t s = 0; s + 1 < offset.size(); ++s) {
    centres.clear();
    double radius_sum = 0;
    std::size_t particles = 0;
    for (std::size_t m = offset[s]; m < offset[s + 1]; ++m) {
      const std::size_t v = members[m];
      centres.push_back(position(v));
      if (v < n) {
        radius_sum += p.radius[v];
        ++particles;
      }
    }
    double lc = measure_shape(centres, particles > 0 ? radius_sum / static_cast<double>(particles) : 0.0).lc;
    for (std::size_t k = 0; k < lc_.size(); ++k) counts[k] += lc >= lc_[k] ? 1 : 0;
  }
  time_.push_back(model.time);
  for (std::size_t k = 0; k < lc_.size(); ++k) count_[k].push_back(counts[k]);
  fragments_.push_back(static_cast<std::int64_t>(f_count));
  largest_mass_.push_back(f_count > 0 ? *std::max_element(mass.begin(), mass.end()) : 0.0);
  const auto& broken = model.bonds.broken;
  double n_broken = static_cast<double>(std::count(broken.begin(), broken.end(), std::uint8_t{1}));
  broken_fraction_.push_back(broken.empty() ? 0.0 : n_broken / static_cast<double>(broken.size()));
}

// "n_lc_ge_2mm" for 2e-3 m: the size in millimetres with up to six significant digits.
std::string Census::column(double lc) {
  char mm[32];
  std::snprintf(mm, sizeof mm, "%.6g", lc * 1e3);
  return std::string("n_lc_ge_") + mm + "mm";
}

void Census::write(h5::File& file) const {
  if (empty()) return;
  file.create_group("/census");
  std::vector<std::string> columns;
  for (double l : lc_) columns.push_back(column(l));
  file.set_attr("/census", "columns", columns);
  file.write("/census/lc", lc_);
  file.write("/census/time", time_);
  for (std::size_t k = 0; k < lc_.size(); ++k) file.write("/census/" + columns[k], count_[k]);
  file.write("/census/fragments", fragments_);
  file.write("/census/broken_bond_fraction", broken_fraction_);
  file.write("/census/largest_fragment_mass", largest_mass_);
}

Census Census::read(const h5::File& file) {
  if (!file.exists("/census")) return {};
  Census c(file.read<double>("/census/lc"));
  c.time_ = file.read<double>("/census/time");
  for (std::size_t k = 0; k < c.lc_.size(); ++k) c.count_[k] = file.read<std::int64_t>("/census/" + column(c.lc_[k]));
  c.fragments_ = file.read<std::int64_t>("/census/fragments");
  c.broken_fraction_ = file.read<double>("/census/broken_bond_fraction");
  c.largest_mass_ = file.read<double>("/census/largest_fragment_mass");
  auto agrees = [&](std::size_t n) { return n == c.time_.size(); };
  bool ok = agrees(c.fragments_.size()) && agrees(c.broken_fraction_.size()) && agrees(c.largest_mass_.size());
  for (const auto& col : c.count_) ok = ok && agrees(col.size());
  if (!ok) throw InputError(file.path().string() + ": the datasets of /census have different numbers of rows");
  return c;
}

}  // namespace shard::fragments
