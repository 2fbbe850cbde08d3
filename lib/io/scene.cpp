#include "io/scene.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.hpp"

namespace shard::io {
namespace {

using yaml::Node;

std::string where_of(const Node& n) {
  return n.file() + (n.line() > 0 ? ":" + std::to_string(n.line()) : std::string()) + ": " + n.path();
}

// Names become HDF5 group names and file names: keep them plain (letters, digits, '_', '-',
// '.'), and not '.' or '..', which HDF5 and file systems take for the current or parent group.
void check_name(const std::string& name, const Node& n) {
  if (name.empty()) n.fail("a name must not be empty");
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      n.fail("name '" + name + "' may only contain letters, digits, '_', '-' and '.'");
  if (name.find_first_not_of('.') == std::string::npos) n.fail("name '" + name + "' needs a letter or a digit");
}

std::string parse_name(const Node& n) {
  const auto name = n.as_string();
  check_name(name, n);
  return name;
}

double positive_length(const Node& parent, const std::string& key) {
  Node n = parent.at(key);
  const double value = n.as_quantity(dim::length);
  if (!(value > 0)) n.fail("must be positive, got " + n.as_string());
  return value;
}

Eigen::Matrix3d parse_rotation(const Node& n) {
  // One rotation {axis, angle} or a list of them, applied in list order.
  if (n.is_sequence()) {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    for (std::size_t k = 0; k < n.size(); ++k) r = parse_rotation(n[k]) * r;
    return r;
  }
  n.expect_map({"axis", "angle"});
  const Node axis_node = n.at("axis");
  const Vec3 axis = axis_node.as_vec3(dim::none);
  if (!(axis.norm() > 0)) axis_node.fail("the rotation axis must not be zero");
  const double angle = n.at("angle").as_number();  // "30 deg" or radians
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

TransformSpec parse_transform(const Node& n) {
  n.expect_map({"rotation", "translation"});
  TransformSpec t;
  if (auto r = n.find("rotation")) t.rotation = parse_rotation(*r);
  if (auto tr = n.find("translation")) t.translation = tr->as_vec3(dim::length);
  return t;
}

ShapeSpec parse_shape(const Node& n, const std::filesystem::path& base_dir) {
  if (!n.is_map()) n.fail("expected a shape such as {type: box, min: [...], max: [...]}");
  ShapeSpec s;
  s.where = where_of(n);
  const Node type_node = n.at("type");
  s.type = type_node.as_string();
  if (s.type == "box" || s.type == "hollow_box") {
    if (s.type == "box")
      n.expect_map({"type", "min", "max", "transform"});
    else
      n.expect_map({"type", "min", "max", "wall", "transform"});
    s.min = n.at("min").as_vec3(dim::length);
    s.max = n.at("max").as_vec3(dim::length);
    static const char* axis[] = {"x", "y", "z"};
    for (int k = 0; k < 3; ++k)
      if (!(s.max[k] > s.min[k]))
        n.at("max").fail(std::string("must exceed min along ") + axis[k] + " (zero or negative size)");
    if (s.type == "hollow_box") {
      s.wall = positive_length(n, "wall");
      const double smallest = (s.max - s.min).minCoeff();
      if (!(2 * s.wall < smallest)) n.at("wall").fail("twice the wall must be less than the smallest outer size");
    }
  } else if (s.type == "sphere") {
    n.expect_map({"type", "center", "radius", "transform"});
    s.center = n.at("center").as_vec3(dim::length);
    s.radius = positive_length(n, "radius");
  } else if (s.type == "cylinder" || s.type == "cone") {
    if (s.type == "cylinder")
      n.expect_map({"type", "start", "end", "radius", "transform"});
    else
      n.expect_map({"type", "start", "end", "radius_start", "radius_end", "transform"});
    s.start = n.at("start").as_vec3(dim::length);
    s.end = n.at("end").as_vec3(dim::length);
    if (!((s.end - s.start).norm() > 0)) n.at("end").fail("start and end must differ (zero length)");
    if (s.type == "cylinder") {
      s.radius = positive_length(n, "radius");
    } else {
      s.radius_start = n.at("radius_start").as_quantity(dim::length);
      s.radius_end = n.at("radius_end").as_quantity(dim::length);
      if (s.radius_start < 0) n.at("radius_start").fail("must not be negative");
      if (s.radius_end < 0) n.at("radius_end").fail("must not be negative");
      if (!(s.radius_start > 0 || s.radius_end > 0)) n.fail("at least one of the cone's radii must be positive");
    }
  } else if (s.type == "mesh") {
    n.expect_map({"type", "file", "unit", "transform"});
    const Node file = n.at("file");
    s.file = file.as_string();
    if (s.file.is_relative()) s.file = base_dir / s.file;
    if (!std::filesystem::is_regular_file(s.file)) file.fail("no such file: " + s.file.string());
    auto ext = s.file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext != ".stl" && ext != ".off" && ext != ".obj") file.fail("a mesh must be an .stl, .off or .obj file");
    if (auto unit = n.find("unit")) {
      s.file_unit = unit->as_quantity(dim::length);
      if (!(s.file_unit > 0)) unit->fail("must be positive");
    }
  } else {
    type_node.fail("unknown shape type '" + s.type + "' (box, sphere, cylinder, cone, hollow_box, mesh)");
  }
  if (auto t = n.find("transform")) s.transform = parse_transform(*t);
  return s;
}

std::vector<std::string> parse_name_list(const Node& n) {
  std::vector<std::string> out;
  if (n.is_scalar()) {
    out.push_back(parse_name(n));
  } else {
    n.expect_sequence();
    for (std::size_t k = 0; k < n.size(); ++k) out.push_back(parse_name(n[k]));
  }
  return out;
}

BodySpec parse_body(const Node& n, const std::filesystem::path& base_dir) {
  n.expect_map(
      {"name", "method", "material", "shape", "spacing", "lattice", "velocity", "joined_with", "wall_elements"});
  BodySpec b;
  b.where = where_of(n);
  b.name = parse_name(n.at("name"));
  const std::string method = n.string_or("method", "dem");
  if (method == "dem")
    b.method = Method::dem;
  else if (method == "fem")
    b.method = Method::fem;
  else if (method == "masspoints")
    b.method = Method::masspoints;
  else
    n.at("method").fail("unknown method '" + method + "' (dem, fem, masspoints)");
  b.material = n.at("material").as_string();
  b.shape = parse_shape(n.at("shape"), base_dir);
  b.spacing = positive_length(n, "spacing");
  if (auto lattice = n.find("lattice")) {
    if (b.method == Method::fem) lattice->fail("a lattice applies to dem and masspoints bodies only");
    b.lattice = lattice->as_string();
    if (b.lattice != "fcc" && b.lattice != "sc") lattice->fail("unknown lattice '" + b.lattice + "' (fcc, sc)");
  }
  if (auto v = n.find("velocity")) b.velocity = v->as_vec3(dim::speed);
  if (auto j = n.find("joined_with")) b.joined_with = parse_name_list(*j);
  if (auto w = n.find("wall_elements")) {
    if (b.method != Method::fem || b.shape.type != "hollow_box")
      w->fail("applies to fem bodies of shape hollow_box only");
    const std::int64_t count = w->as_integer();
    if (count < 1 || count > 64) w->fail("must be a whole number from 1 to 64");
    b.wall_elements = static_cast<int>(count);
  }
  return b;
}

RunSettings parse_run(const Node& n) {
  n.expect_map({"t_end", "dt_safety", "output_every", "probe_every", "dt", "hourglass", "hourglass_coefficient",
                "masspoint_damping", "impact_heating"});
  RunSettings r;
  r.t_end = n.quantity_or("t_end", dim::time, 0.0);
  if (r.t_end < 0) n.at("t_end").fail("must not be negative");
  r.dt_safety = n.quantity_or("dt_safety", dim::none, r.dt_safety);
  if (!(r.dt_safety > 0 && r.dt_safety <= 1)) n.at("dt_safety").fail("must lie in (0, 1]");
  r.output_every = n.quantity_or("output_every", dim::time, 0.0);
  if (r.output_every < 0) n.at("output_every").fail("must not be negative");
  r.probe_every = n.quantity_or("probe_every", dim::time, 0.0);
  if (r.probe_every < 0) n.at("probe_every").fail("must not be negative");
  if (auto dt = n.find("dt")) {
    r.dt = dt->as_quantity(dim::time);
    if (!(*r.dt > 0)) dt->fail("must be positive");
  }
  if (auto hg = n.find("hourglass")) {
    r.hourglass = hg->as_string();
    if (r.hourglass != "stiffness" && r.hourglass != "viscous")
      hg->fail("unknown hourglass form '" + r.hourglass + "' (stiffness, viscous)");
  }
  if (auto q = n.find("hourglass_coefficient")) {
    r.hourglass_coefficient = q->as_quantity(dim::none);
    if (!(*r.hourglass_coefficient > 0)) q->fail("must be positive");
  }
  r.masspoint_damping = n.quantity_or("masspoint_damping", dim::none, r.masspoint_damping);
  if (!(r.masspoint_damping >= 0)) n.at("masspoint_damping").fail("must not be negative");
  if (auto h = n.find("impact_heating")) {
    if (h->is_scalar() && h->as_string() == "shock_partition") {
      r.impact_heating.reset();
    } else {
      r.impact_heating = h->as_quantity(dim::none);
      if (!(*r.impact_heating >= 0 && *r.impact_heating <= 1)) h->fail("must lie in [0, 1] or be shock_partition");
    }
  }
  return r;
}

template <class T>
void require_unique(const std::vector<T>& items, const char* what) {
  std::set<std::string> seen;
  for (const auto& item : items)
    if (!seen.insert(item.name).second)
      throw InputError(item.where + ": " + what + " name '" + item.name + "' is used twice");
}

}  // namespace

Scene parse_scene_text(const std::string& text, const std::string& file_name, const std::filesystem::path& base_dir,
                       const std::map<std::string, std::string>& overrides) {
  Node root = Node::load_text(text, file_name);
  if (!root.is_map()) root.fail("a scene is a map with keys version, materials, bodies, ...");
  root.expect_map({"version", "name", "description", "parameters", "materials", "bodies", "boundary", "tracers",
                   "effects", "run", "coupling"});

  Scene scene;
  scene.file = file_name;
  scene.text = text;

  const Node version = root.at("version");
  if (version.as_integer() != scene_version)
    version.fail("unsupported scene version " + version.as_string() + " (this shard reads version 1)");

  // Parameters first: every later scalar may refer to them.
  if (auto params = root.find("parameters")) {
    if (!params->is_map()) params->fail("expected a map NAME: value");
    for (const auto& key : params->keys()) {
      const Node value = params->at(key);
      if (!value.is_scalar()) value.fail("a parameter is a single value such as '0.25 mm'");
      root.context().parameters[key] = value.raw().Scalar();
    }
  }
  for (const auto& [key, value] : overrides) {
    if (!root.context().parameters.count(key)) {
      std::string known;
      for (const auto& [k, v] : root.context().parameters) known += (known.empty() ? "" : ", ") + k;
      throw InputError(file_name + ": --set " + key + ": the scene has no parameter '" + key + "'" +
                       (known.empty() ? std::string() : " (it has: " + known + ")"));
    }
    root.context().parameters[key] = value;
  }
  scene.parameters = root.context().parameters;

  scene.name = root.string_or("name", std::filesystem::path(file_name).stem().string());
  if (root.has("description")) (void)root.at("description").as_string();

  const Node materials = root.at("materials");
  if (!materials.is_map() || materials.size() == 0) materials.fail("expected a map of one or more materials");
  for (const auto& key : materials.keys()) {
    Node entry = materials.at(key);
    if (!entry.is_map()) entry.fail("expected {library: NAME, ...overrides}");
    check_name(key, entry);
    scene.materials.push_back(MaterialSpec{key, entry.at("library").as_string(), entry});
  }

  const Node bodies = root.at("bodies");
  bodies.expect_sequence();
  if (bodies.size() == 0) bodies.fail("a scene needs at least one body");
  for (std::size_t k = 0; k < bodies.size(); ++k) scene.bodies.push_back(parse_body(bodies[k], base_dir));
  require_unique(scene.bodies, "body");

  auto body_exists = [&](const std::string& name) {
    return std::any_of(scene.bodies.begin(), scene.bodies.end(), [&](const BodySpec& b) { return b.name == name; });
  };
  for (std::size_t k = 0; k < bodies.size(); ++k) {
    const auto& b = scene.bodies[k];
    const bool known = std::any_of(scene.materials.begin(), scene.materials.end(),
                                   [&](const MaterialSpec& m) { return m.name == b.material; });
    if (!known) bodies[k].at("material").fail("unknown material '" + b.material + "' (not in the scene's materials)");
    for (const auto& other : b.joined_with) {
      if (!body_exists(other)) bodies[k].at("joined_with").fail("unknown body '" + other + "'");
      if (other == b.name) bodies[k].at("joined_with").fail("a body cannot be joined with itself");
    }
  }

  if (auto boundary = root.find("boundary")) {
    boundary->expect_sequence();
    for (std::size_t k = 0; k < boundary->size(); ++k) {
      const Node n = (*boundary)[k];
      n.expect_map({"name", "body", "region", "velocity"});
      BoundarySpec bc;
      bc.where = where_of(n);
      bc.name = n.has("name") ? parse_name(n.at("name")) : "boundary_" + std::to_string(k);
      if (auto body = n.find("body")) {
        bc.body = body->as_string();
        if (!body_exists(*bc.body)) body->fail("unknown body '" + *bc.body + "'");
      }
      bc.region = parse_shape(n.at("region"), base_dir);
      bc.velocity = n.at("velocity").as_vec3(dim::speed, true);
      scene.boundary.push_back(std::move(bc));
    }
    require_unique(scene.boundary, "boundary");
  }

  if (auto tracers = root.find("tracers")) {
    tracers->expect_sequence();
    for (std::size_t k = 0; k < tracers->size(); ++k) {
      const Node n = (*tracers)[k];
      n.expect_map({"name", "position", "body"});
      TracerSpec t;
      t.where = where_of(n);
      t.name = parse_name(n.at("name"));
      t.position = n.at("position").as_vec3(dim::length);
      if (auto body = n.find("body")) {
        t.body = body->as_string();
        if (!body_exists(*t.body)) body->fail("unknown body '" + *t.body + "'");
      }
      scene.tracers.push_back(std::move(t));
    }
    require_unique(scene.tracers, "tracer");
  }

  if (auto run = root.find("run")) scene.run = parse_run(*run);
  if (auto coupling = root.find("coupling")) scene.coupling = *coupling;  // checked when the bodies exist

  if (auto effects = root.find("effects")) {
    if (effects->is_scalar()) {
      if (effects->as_string() != "auto")
        effects->fail("expected 'auto', a list of effect names or {auto: true, add, remove}");
    } else if (effects->is_map()) {
      // The inferred set, adjusted: {auto: true, add: [...], remove: [...]}.
      effects->expect_map({"auto", "add", "remove"});
      const auto& inferred = effects->at("auto");
      if (!inferred.as_bool()) inferred.fail("must be true (an explicit set is a list of effect names)");
      auto names = [&](const char* key, std::vector<std::string>& out) {
        if (auto list = effects->find(key)) {
          list->expect_sequence();
          for (std::size_t k = 0; k < list->size(); ++k) out.push_back((*list)[k].as_string());
        }
      };
      names("add", scene.run.effects_add);
      names("remove", scene.run.effects_remove);
    } else {
      effects->expect_sequence();
      for (std::size_t k = 0; k < effects->size(); ++k) scene.run.effects.push_back((*effects)[k].as_string());
      if (scene.run.effects.empty()) effects->fail("an explicit effect list must not be empty (use 'auto')");
    }
  }
  return scene;
}

Scene parse_scene_file(const std::filesystem::path& file, const std::map<std::string, std::string>& overrides) {
  std::ifstream in(file);
  if (!std::filesystem::is_regular_file(file) || !in)
    throw InputError(file.string() + ": cannot open the scene file (does it exist?)");
  std::stringstream text;
  text << in.rdbuf();
  if (text.str().find('\0') != std::string::npos)
    throw InputError(file.string() + ": not a scene (binary data, not YAML text; a model file?)");
  const auto base = file.has_parent_path() ? file.parent_path() : std::filesystem::path(".");
  return parse_scene_text(text.str(), file.string(), base, overrides);
}

}  // namespace shard::io
