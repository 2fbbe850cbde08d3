#include "fragments/catalogue.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>

#include "core/error.hpp"
#include "fragments/components.hpp"
#include "fragments/shape.hpp"

namespace shard::fragments {
namespace {

// Finite positions and velocities of one kind of member: the columns `prefix` + position,
// velocity ("/particles/", "/mesh/node_").
void check_motion(const std::string& source, const std::string& prefix, const std::vector<Vec3>& position,
                  const std::vector<Vec3>& velocity) {
  for (std::size_t k = 0; k < position.size(); ++k) {
    if (!position[k].allFinite())
      throw InputError(source + ": dataset '" + prefix + "position' row " + std::to_string(k) + " is not finite");
    if (!velocity[k].allFinite())
      throw InputError(source + ": dataset '" + prefix + "velocity' row " + std::to_string(k) + " is not finite");
  }
}

// Every particle needs a positive mass and a radius >= 0.
void check_particles(const std::string& source, const Particles& p) {
  for (std::size_t k = 0; k < p.size(); ++k) {
    if (!(p.mass[k] > 0) || !std::isfinite(p.mass[k]))
      throw InputError(source + ": dataset '/particles/mass' row " + std::to_string(k) + " is " +
                       std::to_string(p.mass[k]) + "; every particle needs a positive mass");
    if (!(p.radius[k] >= 0))
      throw InputError(source + ": dataset '/particles/radius' row " + std::to_string(k) + " is negative");
  }
  check_motion(source, "/particles/", p.position, p.velocity);
}

// A node's mass may be zero (moved to particles by a hybrid pair or a conversion), never
// negative.
void check_nodes(const std::string& source, const Mesh& mesh) {
  for (std::size_t k = 0; k < mesh.node_count(); ++k)
    if (!(mesh.node_mass[k] >= 0) || !std::isfinite(mesh.node_mass[k]))
      throw InputError(source + ": dataset '/mesh/node_mass' row " + std::to_string(k) + " is " +
                       std::to_string(mesh.node_mass[k]) + "; a node's mass must be finite and not negative");
  check_motion(source, "/mesh/node_", mesh.node_position, mesh.node_velocity);
}

// Index of the largest entry (first on ties) among `touched` slots of `weight`.
std::int32_t dominant(const std::vector<double>& weight, const std::vector<std::int32_t>& touched) {
  std::int32_t best = touched.front();
  for (std::int32_t k : touched)
    if (weight[k] > weight[best] || (weight[k] == weight[best] && k < best)) best = k;
  return best;
}

template <class T>
std::vector<T> permute(const std::vector<T>& v, const std::vector<std::size_t>& order) {
  std::vector<T> out(v.size());
  for (std::size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  return out;
}

}  // namespace

Catalogue extract(const Model& model, const Options& options, const std::string& source) {
  const Particles& p = model.particles;
  const Mesh& mesh = model.mesh;
  const std::size_t n = p.size(), nodes = options.mesh ? mesh.node_count() : 0;
  check_particles(source, p);
  if (options.mesh) check_nodes(source, mesh);
  Activity activity("cataloguing the fragments of " + source);
  Labels labels = label_components(model, options.mesh);
  const std::size_t f_count = labels.count;
  const auto label = [&](std::size_t v) { return v < n ? labels.particle_fragment[v] : labels.node_fragment[v - n]; };

  // Members of each fragment in CSR form (counting sort: linear), particles k and nodes n + k;
  // nodes labelled -1 belong to none.
  std::vector<std::size_t> offset(f_count + 1, 0);
  for (std::size_t v = 0; v < n + nodes; ++v)
    if (label(v) >= 0) ++offset[static_cast<std::size_t>(label(v)) + 1];
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<std::size_t> members(offset.back());
  {
    std::vector<std::size_t> cursor(offset.begin(), offset.end() - 1);
    for (std::size_t v = 0; v < n + nodes; ++v)
      if (label(v) >= 0) members[cursor[static_cast<std::size_t>(label(v))]++] = v;
  }
  // A node's body and material: those of the first intact element using it, else of the first
  // element using it.
  std::vector<std::int32_t> node_body(nodes, -1), node_material(nodes, -1);
  const std::size_t elements = options.mesh ? mesh.element_count() : 0;
  for (bool intact_only : {true, false})
    for (std::size_t e = 0; e < elements; ++e) {
      if (intact_only && !intact_element(model, e)) continue;
      for (Index a : mesh.hex8[e])
        if (node_body[static_cast<std::size_t>(a)] < 0) {
          node_body[static_cast<std::size_t>(a)] = mesh.element_body[e];
          node_material[static_cast<std::size_t>(a)] = mesh.element_material[e];
        }
    }

  Catalogue c;
  c.min_particles = options.min_particles;
  for (auto* column : {&c.n_particles, &c.n_nodes, &c.n_elements}) column->assign(f_count, 0);
  c.mass.resize(f_count);
  c.center.resize(f_count);
  c.velocity.resize(f_count);
  c.delta_v.resize(f_count);
  c.lc.resize(f_count);
  c.extents.resize(f_count);
  c.lc_mass.resize(f_count);
  c.area.resize(f_count);
  c.area_to_mass.resize(f_count);
  c.body.resize(f_count);
  c.material.resize(f_count);
  c.resolved.resize(f_count);
  for (std::size_t e = 0; e < elements; ++e)
    if (const Index f = labels.node_fragment[mesh.hex8[e][0]]; intact_element(model, e) && f >= 0)
      ++c.n_elements[static_cast<std::size_t>(f)];

  std::vector<double> body_mass(std::max<std::size_t>(model.bodies.size(), 1), 0.0);
  std::vector<double> material_mass(std::max<std::size_t>(model.materials.size(), 1), 0.0);
  std::vector<std::int32_t> bodies_seen, materials_seen;
  std::vector<Vec3> centres;
  for (std::size_t f = 0; f < f_count; ++f) {
    const std::size_t begin = offset[f], end = offset[f + 1];
    double mass = 0, radius_sum = 0;
    Vec3 first_moment = Vec3::Zero(), momentum = Vec3::Zero(), parent_momentum = Vec3::Zero();
    centres.clear();
    bodies_seen.clear();
    materials_seen.clear();
    for (std::size_t m = begin; m < end; ++m) {
      const std::size_t v = members[m];
      const bool particle = v < n;
      const std::size_t k = particle ? v : v - n;
      const double mk = particle ? p.mass[k] : mesh.node_mass[k];
      const Vec3& x = particle ? p.position[k] : mesh.node_position[k];
      mass += mk;
      first_moment += mk * x;
      momentum += mk * (particle ? p.velocity[k] : mesh.node_velocity[k]);
      if (particle) {
        radius_sum += p.radius[k];
        ++c.n_particles[f];
      } else {
        ++c.n_nodes[f];
      }
      centres.push_back(x);
      const std::int32_t b = particle ? p.body[k] : node_body[k], mat = particle ? p.material[k] : node_material[k];
      if (b >= 0) {
        if (body_mass[b] == 0) bodies_seen.push_back(b);
        body_mass[b] += mk;
        // Before the impact every particle and node moves with its body's initial velocity,
        // so this sums the momentum the fragment's members had then.
        if (!model.bodies.empty()) parent_momentum += mk * model.bodies[b].velocity;
      }
      if (mat >= 0) {
        if (material_mass[mat] == 0) materials_seen.push_back(mat);
        material_mass[mat] += mk;
      }
    }
    // Particles are balls of their mean radius; nodes are the corners of the mesh's solid.
    const double radius = c.n_particles[f] > 0 ? radius_sum / static_cast<double>(c.n_particles[f]) : 0.0;
    ShapeMeasures shape = measure_shape(centres, radius);
    c.mass[f] = mass;
    c.center[f] = first_moment / mass;
    c.velocity[f] = momentum / mass;
    c.delta_v[f] = ((momentum - parent_momentum) / mass).norm();
    c.lc[f] = shape.lc;
    c.extents[f] = shape.extents;
    c.lc_mass[f] = lc_from_mass(mass);
    c.area[f] = shape.area;
    c.area_to_mass[f] = shape.area / mass;
    c.body[f] = bodies_seen.empty() ? -1 : dominant(body_mass, bodies_seen);
    c.material[f] = materials_seen.empty() ? -1 : dominant(material_mass, materials_seen);
    // An element does not break inside: a piece holding one is resolved down to the element size.
    c.resolved[f] = c.n_particles[f] >= options.min_particles || c.n_elements[f] > 0 ? 1 : 0;
    if (c.n_elements[f] == 0 && c.n_nodes[f] > 0)
      for (std::size_t m = begin; m < end; ++m)
        if (members[m] >= n) c.eroded_node_mass += mesh.node_mass[members[m] - n];
    if (!shape.exact_diameter) ++c.approximate_diameters;
    for (std::int32_t b : bodies_seen) body_mass[b] = 0;
    for (std::int32_t mat : materials_seen) material_mass[mat] = 0;
  }

  // Order by decreasing mass; labels already follow the smallest member.
  std::vector<std::size_t> order(f_count);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.mass[a] > c.mass[b]; });
  std::vector<Index> new_label(f_count);
  for (std::size_t k = 0; k < f_count; ++k) new_label[order[k]] = static_cast<Index>(k);
  c.particle_fragment.resize(n);
  for (std::size_t k = 0; k < n; ++k) c.particle_fragment[k] = new_label[labels.particle_fragment[k]];
  c.node_fragment.assign(mesh.node_count(), -1);
  for (std::size_t k = 0; k < nodes; ++k)
    if (labels.node_fragment[k] >= 0) c.node_fragment[k] = new_label[labels.node_fragment[k]];
  c.n_particles = permute(c.n_particles, order);
  c.n_nodes = permute(c.n_nodes, order);
  c.n_elements = permute(c.n_elements, order);
  c.mass = permute(c.mass, order);
  c.center = permute(c.center, order);
  c.velocity = permute(c.velocity, order);
  c.delta_v = permute(c.delta_v, order);
  c.lc = permute(c.lc, order);
  c.extents = permute(c.extents, order);
  c.lc_mass = permute(c.lc_mass, order);
  c.area = permute(c.area, order);
  c.area_to_mass = permute(c.area_to_mass, order);
  c.body = permute(c.body, order);
  c.material = permute(c.material, order);
  c.resolved = permute(c.resolved, order);

  double diameter_sum = 0;
  for (double r : p.radius) diameter_sum += 2.0 * r;
  c.resolution_lc = n > 0 ? options.resolution_diameters * diameter_sum / static_cast<double>(n) : 0.0;
  return c;
}

MassPoints debris_cloud(const Model& model, const Catalogue& catalogue) {
  const Particles& p = model.particles;
  MassPoints cloud;
  cloud.position = p.position;
  cloud.velocity = p.velocity;
  cloud.mass = p.mass;
  cloud.radius = p.radius;
  cloud.fragment = catalogue.particle_fragment;
  return cloud;
}

MassPoints whole_fragment_cloud(const Model& model, const Catalogue& catalogue) {
  const Particles& p = model.particles;
  const double pi = std::acos(-1.0);
  std::vector<double> volume(catalogue.size(), 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) volume[static_cast<std::size_t>(catalogue.particle_fragment[i])] += p.volume[i];
  MassPoints cloud;
  auto add = [&](const Vec3& x, const Vec3& v, double m, double r, Index fragment) {
    cloud.position.push_back(x);
    cloud.velocity.push_back(v);
    cloud.mass.push_back(m);
    cloud.radius.push_back(r);
    cloud.fragment.push_back(fragment);
  };
  for (std::size_t k = 0; k < catalogue.size(); ++k)
    if (catalogue.resolved[k])
      add(catalogue.center[k], catalogue.velocity[k], catalogue.mass[k], std::cbrt(3.0 * volume[k] / (4.0 * pi)),
          static_cast<Index>(k));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Index k = catalogue.particle_fragment[i];
    if (!catalogue.resolved[static_cast<std::size_t>(k)]) add(p.position[i], p.velocity[i], p.mass[i], p.radius[i], k);
  }
  return cloud;
}

void write_catalogue(h5::File& file, const Catalogue& c) {
  file.write("/fragments/particle_fragment", c.particle_fragment);
  file.write("/fragments/node_fragment", c.node_fragment);
  file.write("/fragments/n_particles", c.n_particles);
  file.write("/fragments/n_nodes", c.n_nodes);
  file.write("/fragments/n_elements", c.n_elements);
  file.write("/fragments/mass", c.mass);
  file.write("/fragments/center", c.center);
  file.write("/fragments/velocity", c.velocity);
  file.write("/fragments/delta_v", c.delta_v);
  file.write("/fragments/lc", c.lc);
  file.write("/fragments/extents", c.extents);
  file.write("/fragments/lc_mass", c.lc_mass);
  file.write("/fragments/area", c.area);
  file.write("/fragments/area_to_mass", c.area_to_mass);
  file.write("/fragments/body", c.body);
  file.write("/fragments/material", c.material);
  file.write("/fragments/resolved", c.resolved);
  file.set_attr("/fragments", "count", static_cast<std::int64_t>(c.size()));
  file.set_attr("/fragments", "min_particles", c.min_particles);
  file.set_attr("/fragments", "resolution_lc", c.resolution_lc);
  file.set_attr("/fragments", "approximate_diameters", c.approximate_diameters);
  file.set_attr("/fragments", "eroded_node_mass", c.eroded_node_mass);
}

Catalogue read_catalogue(const h5::File& file) {
  Catalogue c;
  const std::string where = file.path().string();
  if (!file.exists("/fragments"))
    throw InputError(where + ": missing group '/fragments' (not an output of shard-fragments?)");
  c.n_particles = file.read<std::int64_t>("/fragments/n_particles");
  const std::size_t f = c.n_particles.size();
  auto column = [&](const std::string& path, auto& out) {
    out = file.read<typename std::decay_t<decltype(out)>::value_type>(path);
    if (out.size() != f)
      throw InputError(where + ": dataset '" + path + "' has " + std::to_string(out.size()) + " rows, expected " +
                       std::to_string(f) + " (one per fragment)");
  };
  column("/fragments/mass", c.mass);
  column("/fragments/center", c.center);
  column("/fragments/velocity", c.velocity);
  column("/fragments/delta_v", c.delta_v);
  column("/fragments/lc", c.lc);
  column("/fragments/extents", c.extents);
  column("/fragments/lc_mass", c.lc_mass);
  column("/fragments/area", c.area);
  column("/fragments/area_to_mass", c.area_to_mass);
  column("/fragments/body", c.body);
  column("/fragments/material", c.material);
  column("/fragments/resolved", c.resolved);
  // Catalogues written before FEM pieces were fragments hold particles only.
  if (file.exists("/fragments/n_elements")) {
    column("/fragments/n_nodes", c.n_nodes);
    column("/fragments/n_elements", c.n_elements);
    c.node_fragment = file.read<Index>("/fragments/node_fragment");
    c.eroded_node_mass = file.attr_double("/fragments", "eroded_node_mass");
  } else {
    c.n_nodes.assign(f, 0);
    c.n_elements.assign(f, 0);
  }
  // What the statistics divide by or take logarithms of must be positive and finite.
  auto positive = [&](const std::string& path, const std::vector<double>& v) {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!(v[k] > 0) || !std::isfinite(v[k])) {
        std::ostringstream msg;
        msg << where << ": dataset '" << path << "' row " << k << " is " << v[k] << " (must be positive and finite)";
        throw InputError(msg.str());
      }
  };
  positive("/fragments/mass", c.mass);
  positive("/fragments/lc", c.lc);
  positive("/fragments/area", c.area);
  positive("/fragments/area_to_mass", c.area_to_mass);
  c.particle_fragment = file.read<Index>("/fragments/particle_fragment");
  if (file.exists("/particles/position") && file.rows("/particles/position") != c.particle_fragment.size())
    throw InputError(where + ": dataset '/fragments/particle_fragment' has " +
                     std::to_string(c.particle_fragment.size()) + " rows, '/particles/position' " +
                     std::to_string(file.rows("/particles/position")));
  for (std::size_t k = 0; k < c.particle_fragment.size(); ++k)
    if (c.particle_fragment[k] < 0 || static_cast<std::size_t>(c.particle_fragment[k]) >= f)
      throw InputError(where + ": dataset '/fragments/particle_fragment' row " + std::to_string(k) +
                       " names fragment " + std::to_string(c.particle_fragment[k]) + " of " + std::to_string(f));
  if (file.exists("/fragments/n_elements") && file.exists("/mesh/node_position") &&
      file.rows("/mesh/node_position") != c.node_fragment.size())
    throw InputError(where + ": dataset '/fragments/node_fragment' has " + std::to_string(c.node_fragment.size()) +
                     " rows, '/mesh/node_position' " + std::to_string(file.rows("/mesh/node_position")));
  for (std::size_t k = 0; k < c.node_fragment.size(); ++k)
    if (c.node_fragment[k] < -1 || c.node_fragment[k] >= static_cast<Index>(f))
      throw InputError(where + ": dataset '/fragments/node_fragment' row " + std::to_string(k) + " names fragment " +
                       std::to_string(c.node_fragment[k]) + " of " + std::to_string(f));
  c.min_particles = file.attr_int("/fragments", "min_particles");
  c.resolution_lc = file.attr_double("/fragments", "resolution_lc");
  c.approximate_diameters = file.attr_int("/fragments", "approximate_diameters");
  return c;
}

void write_csv(const std::filesystem::path& path, const Model& model, const Catalogue& c) {
  std::ofstream out(path);
  if (!out) throw RuntimeFailure(path.string() + ": cannot open for writing");
  out.precision(10);
  out << "fragment,n_particles,mass_kg,center_x_m,center_y_m,center_z_m,velocity_x_m_s,velocity_y_m_s,"
         "velocity_z_m_s,delta_v_m_s,lc_m,x_m,y_m,z_m,lc_mass_m,area_m2,area_to_mass_m2_kg,body,material,resolved,n_"
         "nodes,"
         "n_elements\n";
  auto name = [](const auto& table, std::int32_t k) {
    return k >= 0 && static_cast<std::size_t>(k) < table.size() ? table[k].name : std::to_string(k);
  };
  for (std::size_t f = 0; f < c.size(); ++f) {
    out << f << ',' << c.n_particles[f] << ',' << c.mass[f] << ',' << c.center[f].x() << ',' << c.center[f].y() << ','
        << c.center[f].z() << ',' << c.velocity[f].x() << ',' << c.velocity[f].y() << ',' << c.velocity[f].z() << ','
        << c.delta_v[f] << ',' << c.lc[f] << ',' << c.extents[f].x() << ',' << c.extents[f].y() << ','
        << c.extents[f].z() << ',' << c.lc_mass[f] << ',' << c.area[f] << ',' << c.area_to_mass[f] << ','
        << name(model.bodies, c.body[f]) << ',' << name(model.materials, c.material[f]) << ','
        << static_cast<int>(c.resolved[f]) << ',' << c.n_nodes[f] << ',' << c.n_elements[f] << '\n';
  }
  if (!out) throw RuntimeFailure(path.string() + ": write failed");
}

}  // namespace shard::fragments
