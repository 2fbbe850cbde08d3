#include "io/model_io.hpp"

#include <chrono>
#include <cmath>
#include <ctime>
#include <sstream>

#include "core/error.hpp"
#include "core/log.hpp"

namespace shard::io {
namespace {

// One table per record type names each attribute once, for writing and reading alike.
template <class T> struct Field {
  const char* name;
  double T::*member;
};

const std::vector<Field<Material>> material_fields = {
    {"density", &Material::density},
    {"youngs_modulus", &Material::youngs_modulus},
    {"poisson_ratio", &Material::poisson_ratio},
    {"specific_heat", &Material::specific_heat},
};
const std::vector<std::pair<const char*, std::optional<double> Material::*>> material_options = {
    {"failure_stretch", &Material::failure_stretch},
    {"erosion_strain", &Material::erosion_strain},
    {"conversion_strain", &Material::conversion_strain},
};
const std::vector<Field<JohnsonCook>> johnson_cook_fields = {
    {"A", &JohnsonCook::A}, {"B", &JohnsonCook::B}, {"n", &JohnsonCook::n}, {"C", &JohnsonCook::C},
    {"m", &JohnsonCook::m}, {"reference_strain_rate", &JohnsonCook::reference_strain_rate},
    {"melt_temperature", &JohnsonCook::melt_temperature}, {"room_temperature", &JohnsonCook::room_temperature},
};
const std::vector<Field<JohnsonCookFailure>> johnson_cook_failure_fields = {{"D1", &JohnsonCookFailure::D1},
                                                                            {"D2", &JohnsonCookFailure::D2},
                                                                            {"D3", &JohnsonCookFailure::D3},
                                                                            {"D4", &JohnsonCookFailure::D4},
                                                                            {"D5", &JohnsonCookFailure::D5}};
const std::vector<Field<MieGruneisen>> mie_gruneisen_fields = {
    {"c0", &MieGruneisen::c0}, {"s", &MieGruneisen::s}, {"gamma0", &MieGruneisen::gamma0}};
const std::vector<Field<DemCalibration>> calibration_fields = {
    {"spacing", &DemCalibration::spacing}, {"bond_stiffness", &DemCalibration::bond_stiffness},
    {"wave_speed", &DemCalibration::wave_speed}, {"youngs_modulus", &DemCalibration::youngs_modulus},
    {"poisson_ratio", &DemCalibration::poisson_ratio}};

template <class T>
void write_fields(h5::File& f, const std::string& obj, const std::string& prefix, const T& record,
                  const std::vector<Field<T>>& fields) {
  for (const auto& field : fields) f.set_attr(obj, prefix + field.name, record.*field.member);
}

template <class T>
void read_fields(const h5::File& f, const std::string& obj, const std::string& prefix, T& record,
                 const std::vector<Field<T>>& fields) {
  for (const auto& field : fields) record.*field.member = f.attr_double(obj, prefix + field.name);
}

const char* method_name(Method m) {
  switch (m) {
    case Method::dem: return "dem";
    case Method::fem: return "fem";
    case Method::masspoints: return "masspoints";
  }
  return "dem";
}

Method parse_method(const h5::File& f, const std::string& obj, const std::string& name) {
  if (name == "dem") return Method::dem;
  if (name == "fem") return Method::fem;
  if (name == "masspoints") return Method::masspoints;
  throw InputError(f.path().string() + ": " + obj + "@method: unknown method '" + name + "'");
}

std::vector<double> as_vector(const Vec3& v) { return {v.x(), v.y(), v.z()}; }

Vec3 read_vec3_attr(const h5::File& f, const std::string& obj, const std::string& name) {
  auto values = f.attr_doubles(obj, name);
  if (values.size() != 3) throw InputError(f.path().string() + ": " + obj + "@" + name + " must hold 3 numbers");
  return {values[0], values[1], values[2]};
}

std::string utc_now() {
  std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buffer;
}

void write_materials(h5::File& f, const Model& model) {
  for (const auto& m : model.materials) {
    std::string obj = "/materials/" + m.name;
    f.create_group(obj);
    f.set_attr(obj, "library", m.library);
    f.set_attr(obj, "source", m.source);
    write_fields(f, obj, "", m, material_fields);
    for (const auto& [name, member] : material_options)
      if (m.*member) f.set_attr(obj, name, *(m.*member));
    if (m.johnson_cook) write_fields(f, obj, "johnson_cook.", *m.johnson_cook, johnson_cook_fields);
    if (m.johnson_cook_failure)
      write_fields(f, obj, "johnson_cook_failure.", *m.johnson_cook_failure, johnson_cook_failure_fields);
    if (m.mie_gruneisen) write_fields(f, obj, "mie_gruneisen.", *m.mie_gruneisen, mie_gruneisen_fields);
  }
  std::vector<std::string> order;
  for (const auto& m : model.materials) order.push_back(m.name);
  f.create_group("/materials");
  f.set_attr("/materials", "order", order);  // material index -> name
}

void read_materials(const h5::File& f, Model& model) {
  if (!f.exists("/materials")) return;
  for (const auto& name : f.attr_strings("/materials", "order")) {
    std::string obj = "/materials/" + name;
    Material m;
    m.name = name;
    m.library = f.attr_string(obj, "library");
    m.source = f.attr_string(obj, "source");
    read_fields(f, obj, "", m, material_fields);
    for (const auto& [key, member] : material_options)
      if (f.has_attr(obj, key)) m.*member = f.attr_double(obj, key);
    if (f.has_attr(obj, "johnson_cook.A")) read_fields(f, obj, "johnson_cook.", m.johnson_cook.emplace(), johnson_cook_fields);
    if (f.has_attr(obj, "johnson_cook_failure.D1"))
      read_fields(f, obj, "johnson_cook_failure.", m.johnson_cook_failure.emplace(), johnson_cook_failure_fields);
    if (f.has_attr(obj, "mie_gruneisen.c0"))
      read_fields(f, obj, "mie_gruneisen.", m.mie_gruneisen.emplace(), mie_gruneisen_fields);
    model.materials.push_back(std::move(m));
  }
}

void write_bodies(h5::File& f, const Model& model) {
  std::vector<std::string> order;
  for (const auto& b : model.bodies) {
    std::string obj = "/bodies/" + b.name;
    f.create_group(obj);
    order.push_back(b.name);
    f.set_attr(obj, "method", std::string(method_name(b.method)));
    f.set_attr(obj, "material", static_cast<std::int64_t>(b.material));
    f.set_attr(obj, "spacing", b.spacing);
    f.set_attr(obj, "velocity", as_vector(b.velocity));
    f.set_attr(obj, "analytic_volume", b.analytic_volume);
    if (b.calibration) {
      f.set_attr(obj, "calibration.lattice", b.calibration->lattice);
      write_fields(f, obj, "calibration.", *b.calibration, calibration_fields);
    }
  }
  f.create_group("/bodies");
  f.set_attr("/bodies", "order", order);
}

void read_bodies(const h5::File& f, Model& model) {
  if (!f.exists("/bodies")) return;
  for (const auto& name : f.attr_strings("/bodies", "order")) {
    std::string obj = "/bodies/" + name;
    Body b;
    b.name = name;
    b.method = parse_method(f, obj, f.attr_string(obj, "method"));
    b.material = static_cast<std::int32_t>(f.attr_int(obj, "material"));
    if (b.material < 0 || static_cast<std::size_t>(b.material) >= model.materials.size())
      throw InputError(f.path().string() + ": " + obj + "@material " + std::to_string(b.material) + " out of range");
    b.spacing = f.attr_double(obj, "spacing");
    b.velocity = read_vec3_attr(f, obj, "velocity");
    b.analytic_volume = f.attr_double(obj, "analytic_volume");
    if (f.has_attr(obj, "calibration.lattice")) {
      auto& c = b.calibration.emplace();
      c.lattice = f.attr_string(obj, "calibration.lattice");
      read_fields(f, obj, "calibration.", c, calibration_fields);
    }
    model.bodies.push_back(std::move(b));
  }
}

void write_config(h5::File& f, const Model& model) {
  f.create_group("/config");
  f.set_attr("/config", "t_end", model.run.t_end);
  f.set_attr("/config", "dt_safety", model.run.dt_safety);
  f.set_attr("/config", "output_every", model.run.output_every);
  f.set_attr("/config", "probe_every", model.run.probe_every);
  if (model.run.dt) f.set_attr("/config", "dt", *model.run.dt);
  f.set_attr("/config", "effects", model.run.effects);
  if (!model.run.effects_add.empty()) f.set_attr("/config", "effects_add", model.run.effects_add);
  if (!model.run.effects_remove.empty()) f.set_attr("/config", "effects_remove", model.run.effects_remove);
  f.set_attr("/config", "hourglass", model.run.hourglass);
  std::vector<std::string> parameters;
  for (const auto& [name, value] : model.scene_parameters) parameters.push_back(name + "=" + value);
  f.set_attr("/config", "parameters", parameters);
  if (model.run.hourglass_coefficient) f.set_attr("/config", "hourglass_coefficient", *model.run.hourglass_coefficient);
  f.set_attr("/config", "masspoint_damping", model.run.masspoint_damping);
  std::string heating = "shock_partition";
  if (model.run.impact_heating) {
    std::ostringstream share;  // every bit of it
    share.precision(17);
    share << *model.run.impact_heating;
    heating = share.str();
  }
  f.set_attr("/config", "impact_heating", heating);
}

// A value as the messages print it: six significant digits, "nan" and "inf" as such.
std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// A number attribute that must satisfy `valid` (stated as `requirement` in the refusal).
double checked_attr(const h5::File& f, const std::string& obj, const std::string& name, bool (*valid)(double),
                    const char* requirement) {
  const double value = f.attr_double(obj, name);
  if (!valid(value))
    throw InputError(f.path().string() + ": attribute '" + obj + "@" + name + "' is " + number(value) + " (must be " +
                     requirement + ")");
  return value;
}
bool finite(double v) { return std::isfinite(v); }
bool positive_finite(double v) { return std::isfinite(v) && v > 0; }
bool non_negative_finite(double v) { return std::isfinite(v) && v >= 0; }

// The run settings as the scene reader checks them (io/scene.cpp, parse_run), except that a
// dt_safety above 1, beyond the stability limit of the explicit scheme, is only warned about:
// it makes a run unstable on purpose (the tests of exit 3), and is never written by a scene.
void read_config(const h5::File& f, Model& model) {
  if (!f.exists("/config")) return;
  model.run.t_end = checked_attr(f, "/config", "t_end", non_negative_finite, "finite and not negative");
  model.run.dt_safety = checked_attr(f, "/config", "dt_safety", positive_finite, "positive and finite");
  if (model.run.dt_safety > 1)
    log::warning(f.path().string() + ": attribute '/config@dt_safety' is " + number(model.run.dt_safety) +
                 ", above 1 (a scene's limit): steps beyond the stability limit, the run will become unstable");
  model.run.output_every = checked_attr(f, "/config", "output_every", non_negative_finite, "finite and not negative");
  if (f.has_attr("/config", "probe_every"))
    model.run.probe_every = checked_attr(f, "/config", "probe_every", non_negative_finite, "finite and not negative");
  if (f.has_attr("/config", "dt")) model.run.dt = checked_attr(f, "/config", "dt", positive_finite, "positive and finite");
  model.run.effects = f.attr_strings("/config", "effects");
  if (f.has_attr("/config", "effects_add")) model.run.effects_add = f.attr_strings("/config", "effects_add");
  if (f.has_attr("/config", "effects_remove")) model.run.effects_remove = f.attr_strings("/config", "effects_remove");
  if (f.has_attr("/config", "parameters"))
    for (const auto& entry : f.attr_strings("/config", "parameters")) {
      const auto eq = entry.find('=');
      if (eq != std::string::npos) model.scene_parameters[entry.substr(0, eq)] = entry.substr(eq + 1);
    }
  // A file without the key runs the default form, as a scene without it (the viscous one).
  if (f.has_attr("/config", "hourglass")) model.run.hourglass = f.attr_string("/config", "hourglass");
  if (f.has_attr("/config", "hourglass_coefficient"))
    model.run.hourglass_coefficient = f.attr_double("/config", "hourglass_coefficient");
  if (f.has_attr("/config", "masspoint_damping"))
    model.run.masspoint_damping =
        checked_attr(f, "/config", "masspoint_damping", non_negative_finite, "finite and not negative");
  // A file without the key heats nothing, as a scene without it.
  if (f.has_attr("/config", "impact_heating")) {
    const std::string heating = f.attr_string("/config", "impact_heating");
    if (heating == "shock_partition") {
      model.run.impact_heating.reset();
    } else {
      char* end = nullptr;
      const double share = std::strtod(heating.c_str(), &end);
      if (end == heating.c_str() || *end != '\0' || !(share >= 0 && share <= 1))
        throw InputError(f.path().string() + ": /config attribute 'impact_heating' is '" + heating +
                         "' (a share in [0, 1] or shock_partition)");
      model.run.impact_heating = share;
    }
  }
}

template <class T> void require_rows(const h5::File& f, const std::string& path, const std::vector<T>& v, std::size_t n) {
  if (v.size() != n)
    throw InputError(f.path().string() + ": dataset '" + path + "' has " + std::to_string(v.size()) +
                     " rows, expected " + std::to_string(n));
}

template <class T> void read_column(const h5::File& f, const std::string& path, std::vector<T>& out, std::size_t n) {
  out = f.read<T>(path);
  require_rows(f, path, out, n);
}

void check_index_range(const h5::File& f, const std::string& path, const std::vector<Index>& values, std::size_t n) {
  for (std::size_t k = 0; k < values.size(); ++k)
    if (values[k] < 0 || static_cast<std::size_t>(values[k]) >= n)
      throw InputError(f.path().string() + ": dataset '" + path + "' row " + std::to_string(k) + " holds index " +
                       std::to_string(values[k]) + ", outside [0, " + std::to_string(n) + ")");
}

// Masses, radii, volumes, stiffnesses and rest lengths must be positive and finite (a zero or
// negative one would make the stable step vanish and a run step forever); node masses may be
// zero (nodes of no element) but not negative; positions and velocities must be finite.
void check_positive(const h5::File& f, const std::string& path, const std::vector<double>& v, bool zero_allowed = false) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]) || v[k] < 0 || (v[k] == 0 && !zero_allowed))
      throw InputError(f.path().string() + ": dataset '" + path + "' row " + std::to_string(k) + " is " + number(v[k]) +
                       (zero_allowed ? " (must be finite and not negative)" : " (must be positive and finite)"));
}

void check_finite(const h5::File& f, const std::string& path, const std::vector<Vec3>& v) {
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!v[k].allFinite())
      throw InputError(f.path().string() + ": dataset '" + path + "' row " + std::to_string(k) + " is (" +
                       number(v[k].x()) + ", " + number(v[k].y()) + ", " + number(v[k].z()) + ") (must be finite)");
}

void write_particles(h5::File& f, const Particles& p) {
  f.write("/particles/id", p.id);
  f.write("/particles/position", p.position);
  f.write("/particles/velocity", p.velocity);
  f.write("/particles/radius", p.radius);
  f.write("/particles/mass", p.mass);
  f.write("/particles/volume", p.volume);
  f.write("/particles/material", p.material);
  f.write("/particles/body", p.body);
}

void read_particles(const h5::File& f, Particles& p) {
  if (!f.exists("/particles")) return;
  std::size_t n = f.rows("/particles/position");
  p.resize(n);
  read_column(f, "/particles/id", p.id, n);
  read_column(f, "/particles/position", p.position, n);
  read_column(f, "/particles/velocity", p.velocity, n);
  read_column(f, "/particles/radius", p.radius, n);
  read_column(f, "/particles/mass", p.mass, n);
  read_column(f, "/particles/volume", p.volume, n);
  read_column(f, "/particles/material", p.material, n);
  read_column(f, "/particles/body", p.body, n);
  check_finite(f, "/particles/position", p.position);
  check_finite(f, "/particles/velocity", p.velocity);
  check_positive(f, "/particles/radius", p.radius);
  check_positive(f, "/particles/mass", p.mass);
  check_positive(f, "/particles/volume", p.volume);
}

void write_bonds(h5::File& f, const Bonds& b) {
  f.write("/bonds/i", b.i);
  f.write("/bonds/j", b.j);
  f.write("/bonds/rest_length", b.rest_length);
  f.write("/bonds/stiffness", b.stiffness);
  f.write("/bonds/broken", b.broken);
}

void read_bonds(const h5::File& f, Bonds& b, std::size_t particles) {
  if (!f.exists("/bonds")) return;
  std::size_t m = f.rows("/bonds/i");
  read_column(f, "/bonds/i", b.i, m);
  read_column(f, "/bonds/j", b.j, m);
  read_column(f, "/bonds/rest_length", b.rest_length, m);
  read_column(f, "/bonds/stiffness", b.stiffness, m);
  read_column(f, "/bonds/broken", b.broken, m);
  check_index_range(f, "/bonds/i", b.i, particles);
  check_index_range(f, "/bonds/j", b.j, particles);
  check_positive(f, "/bonds/rest_length", b.rest_length);
  check_positive(f, "/bonds/stiffness", b.stiffness);
}

void write_mesh(h5::File& f, const Mesh& m) {
  f.write("/mesh/node_id", m.node_id);
  f.write("/mesh/node_position", m.node_position);
  f.write("/mesh/node_velocity", m.node_velocity);
  f.write("/mesh/node_mass", m.node_mass);
  f.write("/mesh/hex8", m.hex8);
  f.write("/mesh/element_material", m.element_material);
  f.write("/mesh/element_body", m.element_body);
  f.write("/mesh/eroded", m.eroded);
  f.write("/mesh/plastic_strain", m.plastic_strain);
  f.write("/mesh/damage", m.damage);
  f.write("/mesh/stress", m.stress);
  f.write("/mesh/internal_energy", m.internal_energy);
  // The FEM solid's reference state and last stable step, so that a restart continues exactly.
  if (!m.reference_volume.empty()) f.write("/mesh/reference_volume", m.reference_volume);
  if (!m.reference_dt.empty()) f.write("/mesh/reference_dt", m.reference_dt);
  if (m.stable_dt > 0) f.set_attr("/mesh", "stable_dt", m.stable_dt);
  if (!m.hourglass_force.empty()) {
    f.write("/mesh/hourglass_force", m.hourglass_force);
    f.write("/mesh/hourglass_energy", m.hourglass_energy);
  }
  if (!m.contact_pair.empty()) {
    f.write("/mesh/contact_pair", m.contact_pair);
    f.write("/mesh/contact_offset", m.contact_offset);
    f.write("/mesh/contact_dashpot", m.contact_dashpot);
  }
  if (!m.node_contact_pair.empty()) {
    f.write("/mesh/node_contact_pair", m.node_contact_pair);
    f.write("/mesh/node_contact_offset", m.node_contact_offset);
  }
}

void read_mesh(const h5::File& f, Mesh& m) {
  if (!f.exists("/mesh")) return;
  std::size_t nn = f.rows("/mesh/node_position");
  std::size_t ne = f.rows("/mesh/hex8");
  m.resize_nodes(nn);
  m.resize_elements(ne);
  read_column(f, "/mesh/node_id", m.node_id, nn);
  read_column(f, "/mesh/node_position", m.node_position, nn);
  read_column(f, "/mesh/node_velocity", m.node_velocity, nn);
  read_column(f, "/mesh/node_mass", m.node_mass, nn);
  read_column(f, "/mesh/hex8", m.hex8, ne);
  read_column(f, "/mesh/element_material", m.element_material, ne);
  read_column(f, "/mesh/element_body", m.element_body, ne);
  read_column(f, "/mesh/eroded", m.eroded, ne);
  read_column(f, "/mesh/plastic_strain", m.plastic_strain, ne);
  if (f.exists("/mesh/damage")) {  // absent in a file written before the damage model: zeros
    read_column(f, "/mesh/damage", m.damage, ne);
    check_positive(f, "/mesh/damage", m.damage, true);
  }
  read_column(f, "/mesh/stress", m.stress, ne);
  read_column(f, "/mesh/internal_energy", m.internal_energy, ne);
  check_finite(f, "/mesh/node_position", m.node_position);
  check_finite(f, "/mesh/node_velocity", m.node_velocity);
  check_positive(f, "/mesh/node_mass", m.node_mass, true);
  auto read_positive = [&](const std::string& path, std::vector<double>& column) {
    if (!f.exists(path)) return;
    read_column(f, path, column, ne);
    check_positive(f, path, column);
  };
  read_positive("/mesh/reference_volume", m.reference_volume);
  read_positive("/mesh/reference_dt", m.reference_dt);
  if (f.exists("/mesh/hourglass_force")) {
    read_column(f, "/mesh/hourglass_force", m.hourglass_force, ne);
    read_column(f, "/mesh/hourglass_energy", m.hourglass_energy, ne);
  }
  if (f.exists("/mesh/contact_pair")) {
    std::size_t np = f.rows("/mesh/contact_pair");
    read_column(f, "/mesh/contact_pair", m.contact_pair, np);
    read_column(f, "/mesh/contact_offset", m.contact_offset, np);
    if (f.exists("/mesh/contact_dashpot")) read_column(f, "/mesh/contact_dashpot", m.contact_dashpot, np);
    for (std::size_t k = 0; k < np; ++k)
      if (m.contact_pair[k][0] < 0 || m.contact_pair[k][1] < 0 ||
          static_cast<std::size_t>(m.contact_pair[k][1]) >= 6 * ne || !(m.contact_offset[k] >= 0))
        throw InputError(f.path().string() + ": dataset '/mesh/contact_pair' row " + std::to_string(k) +
                         " names no face of the mesh or has a negative '/mesh/contact_offset'");
  }
  if (f.exists("/mesh/node_contact_pair")) {
    std::size_t np = f.rows("/mesh/node_contact_pair");
    read_column(f, "/mesh/node_contact_pair", m.node_contact_pair, np);
    read_column(f, "/mesh/node_contact_offset", m.node_contact_offset, np);
    for (std::size_t k = 0; k < np; ++k)
      if (m.node_contact_pair[k][0] < 0 || static_cast<std::size_t>(m.node_contact_pair[k][0]) >= nn ||
          m.node_contact_pair[k][1] < 0 || static_cast<std::size_t>(m.node_contact_pair[k][1]) >= 6 * ne ||
          !(m.node_contact_offset[k] >= 0))
        throw InputError(f.path().string() + ": dataset '/mesh/node_contact_pair' row " + std::to_string(k) +
                         " names no node or face of the mesh or has a negative '/mesh/node_contact_offset'");
    m.sort_node_contact_pairs();  // the effect looks pairs up by (node, face)
  }
  if (f.has_attr("/mesh", "stable_dt"))
    m.stable_dt = checked_attr(f, "/mesh", "stable_dt", positive_finite, "positive and finite");
  for (std::size_t e = 0; e < ne; ++e)
    for (Index node : m.hex8[e])
      if (node < 0 || static_cast<std::size_t>(node) >= nn)
        throw InputError(f.path().string() + ": dataset '/mesh/hex8' element " + std::to_string(e) +
                         " names node " + std::to_string(node) + ", outside [0, " + std::to_string(nn) + ")");
}

void write_masspoints(h5::File& f, const MassPoints& p) {
  f.write("/masspoints/position", p.position);
  f.write("/masspoints/velocity", p.velocity);
  f.write("/masspoints/mass", p.mass);
  f.write("/masspoints/radius", p.radius);
  f.write("/masspoints/fragment", p.fragment);
}

void read_masspoints(const h5::File& f, MassPoints& p) {
  if (!f.exists("/masspoints")) return;
  std::size_t n = f.rows("/masspoints/position");
  p.resize(n);
  read_column(f, "/masspoints/position", p.position, n);
  read_column(f, "/masspoints/velocity", p.velocity, n);
  read_column(f, "/masspoints/mass", p.mass, n);
  read_column(f, "/masspoints/radius", p.radius, n);
  read_column(f, "/masspoints/fragment", p.fragment, n);
  check_finite(f, "/masspoints/position", p.position);
  check_finite(f, "/masspoints/velocity", p.velocity);
  check_positive(f, "/masspoints/mass", p.mass);
  check_positive(f, "/masspoints/radius", p.radius);
}

void write_boundary(h5::File& f, const Model& model) {
  std::vector<std::string> order;
  for (const auto& bc : model.boundary) {
    std::string obj = "/boundary/" + bc.name;
    order.push_back(bc.name);
    f.write(obj + "/particles", bc.particles);
    f.write(obj + "/nodes", bc.nodes);
    f.set_attr(obj, "velocity", as_vector(bc.velocity));  // NaN: component free
  }
  f.create_group("/boundary");
  f.set_attr("/boundary", "order", order);
}

void read_boundary(const h5::File& f, Model& model) {
  if (!f.exists("/boundary")) return;
  for (const auto& name : f.attr_strings("/boundary", "order")) {
    std::string obj = "/boundary/" + name;
    BoundaryCondition bc;
    bc.name = name;
    bc.particles = f.read<Index>(obj + "/particles");
    bc.nodes = f.read<Index>(obj + "/nodes");
    check_index_range(f, obj + "/particles", bc.particles, model.particles.size());
    check_index_range(f, obj + "/nodes", bc.nodes, model.mesh.node_count());
    bc.velocity = read_vec3_attr(f, obj, "velocity");
    model.boundary.push_back(std::move(bc));
  }
}

// Tracer targets live as attributes of /tracers/<name>; runners add the time series
// (time, position, velocity) as datasets in the same group.
void write_tracers(h5::File& f, const Model& model) {
  std::vector<std::string> order;
  for (const auto& t : model.tracers) {
    std::string obj = "/tracers/" + t.name;
    order.push_back(t.name);
    f.create_group(obj);
    f.set_attr(obj, "target", std::string(t.target == Tracer::Target::particle ? "particle" : "node"));
    f.set_attr(obj, "index", static_cast<std::int64_t>(t.index));
    f.set_attr(obj, "requested_position", as_vector(t.requested_position));
  }
  f.create_group("/tracers");
  f.set_attr("/tracers", "order", order);
}

void read_tracers(const h5::File& f, Model& model) {
  if (!f.exists("/tracers")) return;
  for (const auto& name : f.attr_strings("/tracers", "order")) {
    std::string obj = "/tracers/" + name;
    Tracer t;
    t.name = name;
    auto target = f.attr_string(obj, "target");
    if (target != "particle" && target != "node")
      throw InputError(f.path().string() + ": " + obj + "@target must be 'particle' or 'node'");
    t.target = target == "particle" ? Tracer::Target::particle : Tracer::Target::node;
    t.index = f.attr_int(obj, "index");
    std::size_t n = t.target == Tracer::Target::particle ? model.particles.size() : model.mesh.node_count();
    if (t.index < 0 || static_cast<std::size_t>(t.index) >= n)
      throw InputError(f.path().string() + ": " + obj + "@index " + std::to_string(t.index) + " out of range");
    t.requested_position = read_vec3_attr(f, obj, "requested_position");
    model.tracers.push_back(std::move(t));
  }
}

// /coupling (docs/file-format.md): interfaces as subgroups with attributes, slaved particles
// and hybrid pairs as columns, the conversion state per element.
const char* variant_name(CouplingVariant v) {
  switch (v) {
    case CouplingVariant::a: return "a";
    case CouplingVariant::b: return "b";
    case CouplingVariant::c: return "c";
  }
  return "a";
}

void write_slaved(h5::File& f, const std::string& group, const SlavedParticles& s) {
  f.write(group + "/particle", s.particle);
  f.write(group + "/element", s.element);
  f.write(group + "/xi", s.xi);
  f.write(group + "/interface", s.interface);
}

void read_slaved(const h5::File& f, const std::string& group, SlavedParticles& s, const Model& model) {
  if (!f.exists(group)) return;
  std::size_t n = f.rows(group + "/particle");
  read_column(f, group + "/particle", s.particle, n);
  read_column(f, group + "/element", s.element, n);
  read_column(f, group + "/xi", s.xi, n);
  read_column(f, group + "/interface", s.interface, n);
  check_index_range(f, group + "/particle", s.particle, model.particles.size());
  check_index_range(f, group + "/element", s.element, model.mesh.element_count());
  for (std::size_t k = 0; k < n; ++k)
    for (double x : s.xi[k])
      if (!(std::abs(x) <= 1.0 + 1e-9))
        throw InputError(f.path().string() + ": dataset '" + group + "/xi' row " + std::to_string(k) +
                         " lies outside the element ([-1, 1]^3)");
}

void write_coupling(h5::File& f, const Coupling& c) {
  std::vector<std::string> order;
  for (const auto& i : c.interfaces) {
    std::string obj = "/coupling/interfaces/" + i.name;
    order.push_back(i.name);
    f.create_group(obj);
    f.set_attr(obj, "fem_body", static_cast<std::int64_t>(i.fem_body));
    f.set_attr(obj, "dem_body", static_cast<std::int64_t>(i.dem_body));
    f.set_attr(obj, "variant", std::string(variant_name(i.variant)));
    f.set_attr(obj, "overlap", i.overlap);
    f.set_attr(obj, "conversion", static_cast<std::int64_t>(i.conversion ? 1 : 0));
    f.set_attr(obj, "conversion_min", as_vector(i.conversion_min));
    f.set_attr(obj, "conversion_max", as_vector(i.conversion_max));
    f.set_attr(obj, "conversion_seeds", static_cast<std::int64_t>(i.conversion_seeds));
  }
  f.create_group("/coupling/interfaces");
  f.set_attr("/coupling/interfaces", "order", order);
  f.write("/coupling/hybrid/particle", c.hybrid_particle);
  f.write("/coupling/hybrid/node", c.hybrid_node);
  f.write("/coupling/hybrid/interface", c.hybrid_interface);
  write_slaved(f, "/coupling/support", c.support);
  write_slaved(f, "/coupling/virtual", c.virtuals);
  if (!c.node_reference.empty()) f.write("/coupling/node_reference", c.node_reference);
  if (!c.converted.empty()) f.write("/coupling/converted", c.converted);
}

void read_coupling(const h5::File& f, Model& model) {
  if (!f.exists("/coupling")) return;
  auto& c = model.coupling;
  for (const auto& name : f.attr_strings("/coupling/interfaces", "order")) {
    std::string obj = "/coupling/interfaces/" + name;
    CouplingInterface i;
    i.name = name;
    i.fem_body = static_cast<std::int32_t>(f.attr_int(obj, "fem_body"));
    i.dem_body = static_cast<std::int32_t>(f.attr_int(obj, "dem_body"));
    for (auto body : {i.fem_body, i.dem_body})
      if (body < 0 || static_cast<std::size_t>(body) >= model.bodies.size())
        throw InputError(f.path().string() + ": " + obj + " names body " + std::to_string(body) + ", out of range");
    auto variant = f.attr_string(obj, "variant");
    if (variant == "a") i.variant = CouplingVariant::a;
    else if (variant == "b") i.variant = CouplingVariant::b;
    else if (variant == "c") i.variant = CouplingVariant::c;
    else throw InputError(f.path().string() + ": " + obj + "@variant must be a, b or c, not '" + variant + "'");
    i.overlap = f.attr_double(obj, "overlap");
    i.conversion = f.attr_int(obj, "conversion") != 0;
    i.conversion_min = read_vec3_attr(f, obj, "conversion_min");
    i.conversion_max = read_vec3_attr(f, obj, "conversion_max");
    i.conversion_seeds = static_cast<std::int32_t>(f.attr_int(obj, "conversion_seeds"));
    c.interfaces.push_back(std::move(i));
  }
  std::size_t n = f.rows("/coupling/hybrid/particle");
  read_column(f, "/coupling/hybrid/particle", c.hybrid_particle, n);
  read_column(f, "/coupling/hybrid/node", c.hybrid_node, n);
  read_column(f, "/coupling/hybrid/interface", c.hybrid_interface, n);
  check_index_range(f, "/coupling/hybrid/particle", c.hybrid_particle, model.particles.size());
  check_index_range(f, "/coupling/hybrid/node", c.hybrid_node, model.mesh.node_count());
  read_slaved(f, "/coupling/support", c.support, model);
  read_slaved(f, "/coupling/virtual", c.virtuals, model);
  if (f.exists("/coupling/node_reference"))
    read_column(f, "/coupling/node_reference", c.node_reference, model.mesh.node_count());
  if (f.exists("/coupling/converted")) read_column(f, "/coupling/converted", c.converted, model.mesh.element_count());
  auto interfaces = static_cast<std::int32_t>(c.interfaces.size());
  for (const auto* column : {&c.hybrid_interface, &c.support.interface, &c.virtuals.interface})
    for (auto k : *column)
      if (k < 0 || k >= interfaces)
        throw InputError(f.path().string() + ": /coupling names interface " + std::to_string(k) + ", out of range");
}

std::string& recorded_command() {
  static std::string command;
  return command;
}

}  // namespace

void set_command(std::string command) { recorded_command() = std::move(command); }

void write_header(h5::File& file, const Provenance& provenance, const std::string& scene_text) {
  file.set_attr("/", "format", std::string("shard"));
  file.set_attr("/", "format_version", format_version);
  file.set_attr("/", "stage", provenance.stage);
  file.set_attr("/", "tool", provenance.tool);
  file.set_attr("/", "tool_version", std::string(tool_version));
  file.set_attr("/", "created_utc", utc_now());
  file.set_attr("/", "scene", scene_text);
  std::vector<std::string> parents;
  for (const auto& p : provenance.parents) parents.push_back(p.string() + " " + h5::sha256_file(p));
  file.set_attr("/", "parents", parents);
  if (!recorded_command().empty()) file.set_attr("/", "command", recorded_command());
}

std::string check_header(const h5::File& file) {
  if (!file.has_attr("/", "format") || file.attr_string("/", "format") != "shard")
    throw InputError(file.path().string() + ": not a shard file (root attribute 'format' is not \"shard\")");
  auto version = file.attr_int("/", "format_version");
  if (version != format_version)
    throw InputError(file.path().string() + ": format_version " + std::to_string(version) + ", this shard reads " +
                     std::to_string(format_version));
  return file.attr_string("/", "stage");
}

h5::File open_shard_file(const std::filesystem::path& path) {
  auto file = h5::File::open_read(path);
  check_header(file);
  return file;
}

void write_model(h5::File& f, const Model& model) {
  f.set_attr("/", "scene_name", model.scene_name);
  f.set_attr("/", "time", model.time);
  f.set_attr("/", "step", static_cast<std::int64_t>(model.step));
  write_config(f, model);
  write_materials(f, model);
  write_bodies(f, model);
  if (model.particles.size() > 0) write_particles(f, model.particles);
  if (model.bonds.size() > 0) write_bonds(f, model.bonds);
  if (model.mesh.node_count() > 0) write_mesh(f, model.mesh);
  if (model.masspoints.size() > 0) write_masspoints(f, model.masspoints);
  write_boundary(f, model);
  write_tracers(f, model);
  if (!model.coupling.empty()) write_coupling(f, model.coupling);
}

Model read_model(const h5::File& f) {
  Activity activity("reading the model in " + f.path().string());
  check_header(f);
  Model model;
  model.scene_text = f.attr_string("/", "scene");
  if (f.has_attr("/", "scene_name")) model.scene_name = f.attr_string("/", "scene_name");
  if (f.has_attr("/", "time")) model.time = checked_attr(f, "/", "time", finite, "finite");
  if (f.has_attr("/", "step")) model.step = f.attr_int("/", "step");
  read_config(f, model);
  read_materials(f, model);
  read_bodies(f, model);
  read_particles(f, model.particles);
  read_bonds(f, model.bonds, model.particles.size());
  read_mesh(f, model.mesh);
  read_masspoints(f, model.masspoints);
  read_boundary(f, model);
  read_tracers(f, model);
  read_coupling(f, model);
  auto in_range = [&](const std::vector<std::int32_t>& v, std::size_t n, const char* path) {
    for (std::size_t k = 0; k < v.size(); ++k)
      if (v[k] < 0 || static_cast<std::size_t>(v[k]) >= n)
        throw InputError(f.path().string() + ": dataset '" + path + "' row " + std::to_string(k) + " out of range");
  };
  in_range(model.particles.material, model.materials.size(), "/particles/material");
  in_range(model.particles.body, model.bodies.size(), "/particles/body");
  in_range(model.mesh.element_material, model.materials.size(), "/mesh/element_material");
  in_range(model.mesh.element_body, model.bodies.size(), "/mesh/element_body");
  return model;
}

std::vector<std::string> recorded_effects(const h5::File& file) {
  if (!file.exists("/run") || !file.has_attr("/run", "effects")) return {};
  return file.attr_strings("/run", "effects");
}

}  // namespace shard::io
