#include "geometry/discretize.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iomanip>
#include <map>
#include <numeric>
#include <set>
#include <sstream>

#include "core/error.hpp"
#include "core/log.hpp"
#include "coupling/interface.hpp"
#include "coupling/scene_key.hpp"
#include "fem/hex8.hpp"
#include "geometry/hexmesh.hpp"
#include "geometry/lattice.hpp"
#include "geometry/shapes.hpp"
#include "materials/calibration.hpp"

namespace shard::geometry {
namespace {

std::string mm(double metres) {
  std::ostringstream s;
  s << std::setprecision(4) << metres * 1e3 << " mm";
  return s.str();
}

// Bodies joined by `joined_with`, as groups of body indices in scene order (union–find).
std::vector<std::vector<std::size_t>> join_groups(const io::Scene& scene) {
  std::vector<std::size_t> parent(scene.bodies.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto root = [&](std::size_t b) {
    while (parent[b] != b) b = parent[b] = parent[parent[b]];
    return b;
  };
  std::map<std::string, std::size_t> index;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) index[scene.bodies[b].name] = b;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b)
    for (const auto& other : scene.bodies[b].joined_with) {
      const auto r1 = root(b), r2 = root(index.at(other));
      if (r1 != r2) parent[std::max(r1, r2)] = std::min(r1, r2);
    }
  std::map<std::size_t, std::vector<std::size_t>> by_root;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) by_root[root(b)].push_back(b);
  std::vector<std::vector<std::size_t>> groups;
  for (auto& [r, members] : by_root) groups.push_back(std::move(members));
  return groups;
}

// What a group occupies, for the overlap check between groups.
struct GroupPoints {
  std::vector<std::size_t> bodies;
  std::vector<Vec3> points;  // particle positions or element centres
  Aabb bounds;
};

// Marks the nodes used by elements of body `only` (every node when only < 0).
std::vector<std::uint8_t> nodes_of_body(const Mesh& mesh, std::int32_t only) {
  std::vector<std::uint8_t> mark(mesh.node_count(), static_cast<std::uint8_t>(only < 0));
  if (only >= 0)
    for (std::size_t e = 0; e < mesh.element_count(); ++e)
      if (mesh.element_body[e] == only)
        for (Index n : mesh.hex8[e]) mark[static_cast<std::size_t>(n)] = 1;
  return mark;
}

// Joined FEM bodies must meet face to face: an exterior face of one body that lies on another
// body of the group (its centre inside that body's solid, boundary included) and is not shared
// by one of its elements is a mismatch of the two meshes there.
void check_joined_meshes(const Mesh& mesh, std::size_t first_element, const std::vector<std::size_t>& group,
                         const io::Scene& scene, const std::vector<std::unique_ptr<Shape>>& shapes) {
  std::map<std::array<Index, 4>, int> count;
  auto key = [&](std::size_t e, int f) {
    std::array<Index, 4> k{};
    for (int c = 0; c < 4; ++c)
      k[static_cast<std::size_t>(c)] = mesh.hex8[e][static_cast<std::size_t>(fem::hex8_faces[f][c])];
    std::sort(k.begin(), k.end());
    return k;
  };
  for (std::size_t e = first_element; e < mesh.element_count(); ++e)
    for (int f = 0; f < 6; ++f) ++count[key(e, f)];
  for (std::size_t e = first_element; e < mesh.element_count(); ++e)
    for (int f = 0; f < 6; ++f) {
      if (count[key(e, f)] != 1) continue;
      Vec3 centre = Vec3::Zero();
      for (int c = 0; c < 4; ++c)
        centre += mesh.node_position[static_cast<std::size_t>(
                      mesh.hex8[e][static_cast<std::size_t>(fem::hex8_faces[f][c])])] /
                  4.0;
      const auto body = static_cast<std::size_t>(mesh.element_body[e]);
      for (std::size_t other : group)
        if (other != body && shapes[other]->contains(centre))
          throw InputError(scene.bodies[body].where + ": fem body '" + scene.bodies[body].name + "' is joined with '" +
                           scene.bodies[other].name + "', but their meshes do not meet node to node at (" +
                           mm(centre.x()) + ", " + mm(centre.y()) + ", " + mm(centre.z()) +
                           "); give them grid lines that match on the faces they share (the same element size "
                           "and edges that are multiples of it)");
    }
}

}  // namespace

Model remesh_fem(const Model& model, double element_size) {
  if (!(element_size > 0)) throw InputError("plate element size must be positive");
  io::Scene scene = io::parse_scene_text(model.scene_text, model.scene_name + " (scene of the model)", ".",
                                         model.scene_parameters);
  std::set<std::string> fem;
  std::vector<io::BodySpec> bodies;
  for (auto& b : scene.bodies)
    if (b.method == Method::fem) {
      b.spacing = element_size;
      fem.insert(b.name);
      bodies.push_back(b);
    }
  if (bodies.empty()) throw InputError("scene '" + scene.name + "' has no FEM body to mesh");
  scene.bodies = bodies;
  auto on_fem = [&](const std::optional<std::string>& body) { return !body || fem.count(*body) > 0; };
  std::erase_if(scene.boundary, [&](const io::BoundarySpec& b) { return !on_fem(b.body); });
  std::erase_if(scene.tracers, [&](const io::TracerSpec& t) { return !on_fem(t.body); });
  scene.coupling.reset();
  // The model's materials stand in for the library: each scene material resolves to the
  // model's material of its name (the scene's overrides, applied again, change nothing).
  materials::Library library;
  library.file = model.scene_name + " (materials of the model)";
  for (auto& m : scene.materials) m.library = m.name;
  for (const auto& m : model.materials) library.entries[m.name] = m;
  Model remeshed = discretize(scene, library);
  remeshed.materials = model.materials;  // with their library names and sources
  remeshed.run = model.run;              // the model's run settings, as the unremeshed plate runs them
  return remeshed;
}

std::size_t model_bytes(const Model& m) {
  auto bytes = [](const auto& v) { return v.capacity() * sizeof(typename std::decay_t<decltype(v)>::value_type); };
  const auto& p = m.particles;
  const auto& b = m.bonds;
  const auto& e = m.mesh;
  const auto& q = m.masspoints;
  return bytes(p.id) + bytes(p.position) + bytes(p.velocity) + bytes(p.force) + bytes(p.radius) + bytes(p.mass) +
         bytes(p.volume) + bytes(p.material) + bytes(p.body) + bytes(b.i) + bytes(b.j) + bytes(b.rest_length) +
         bytes(b.stiffness) + bytes(b.broken) + bytes(e.node_id) + bytes(e.node_position) + bytes(e.node_velocity) +
         bytes(e.node_force) + bytes(e.node_mass) + bytes(e.hex8) + bytes(e.element_material) + bytes(e.element_body) +
         bytes(e.eroded) + bytes(e.plastic_strain) + bytes(e.damage) + bytes(e.stress) + bytes(e.internal_energy) +
         bytes(q.position) + bytes(q.velocity) + bytes(q.mass) + bytes(q.radius) + bytes(q.fragment);
}

Model discretize(const io::Scene& scene, const materials::Library& library, DiscretizeReport* report,
                 double max_bytes) {
  const auto start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  Model model;
  model.scene_text = scene.text;
  model.scene_name = scene.name;
  model.scene_parameters = scene.parameters;
  model.run = scene.run;
  model.materials = materials::resolve(scene.materials, library);

  std::map<std::string, std::int32_t> material_index;
  for (std::size_t m = 0; m < model.materials.size(); ++m)
    material_index[model.materials[m].name] = static_cast<std::int32_t>(m);

  // Bodies, their solids and the thickness check.
  std::vector<std::unique_ptr<Shape>> shapes;
  for (const auto& spec : scene.bodies) {
    auto shape = make_shape(spec.shape);
    const Thickness thin = shape->thinnest();
    // A hollow FEM box's walls are meshed through their thickness on their own (wall_elements).
    const bool own_wall_mesh = spec.method == Method::fem && spec.shape.type == "hollow_box";
    if (thin.value < spec.spacing && !own_wall_mesh)
      throw InputError(spec.where + ": body '" + spec.name + "' is thinner than its spacing along " + thin.direction +
                       " (" + mm(thin.value) + " < " + mm(spec.spacing) + ")");
    Body body;
    body.name = spec.name;
    body.method = spec.method;
    body.material = material_index.at(spec.material);
    body.spacing = spec.spacing;
    body.velocity = spec.velocity;
    body.analytic_volume = shape->volume();
    if (spec.method == Method::dem)
      body.calibration = materials::calibrate(model.materials[static_cast<std::size_t>(body.material)],
                                              materials::parse_lattice(spec.lattice), spec.spacing);
    model.bodies.push_back(std::move(body));
    shapes.push_back(std::move(shape));
  }

  // Counts estimated from the volumes, before anything is allocated for them.
  if (max_bytes > 0) {
    double bytes = 0, largest = 0, largest_count = 0;
    std::size_t largest_body = 0;
    for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
      const auto& spec = scene.bodies[b];
      const double volume = shapes[b]->volume();
      const bool dem = spec.method == Method::dem;
      // A hollow FEM box's elements are spacing^2 in plane and wall / wall_elements through it.
      double element_height = spec.spacing;
      if (spec.method == Method::fem && spec.shape.type == "hollow_box")
        element_height =
            spec.shape.wall /
            (spec.wall_elements > 0 ? spec.wall_elements : std::max(1.0, std::round(spec.shape.wall / spec.spacing)));
      const double count =
          dem ? volume / materials::volume_per_particle(materials::parse_lattice(spec.lattice), spec.spacing)
              : volume / (spec.spacing * spec.spacing * element_height);
      const double need = count * (dem ? planned_bytes_per_particle : planned_bytes_per_element);
      bytes += need;
      if (need > largest) largest = need, largest_count = count, largest_body = b;
    }
    if (bytes > max_bytes) {
      const auto& spec = scene.bodies[largest_body];
      std::ostringstream msg;
      msg.precision(3);
      msg << spec.where << ": the scene would need about " << bytes / 1e9 << " GB to run, more than the " << max_bytes / 1e9
          << " GB allowed; body '" << spec.name << "' alone holds about " << largest_count
          << (spec.method == Method::dem ? " particles" : " elements") << " at spacing " << mm(spec.spacing) << " ("
          << largest / 1e9 << " GB); raise the spacing, or the limit with --max-memory";
      throw InputError(msg.str());
    }
  }

  std::vector<BodyReport> reports(scene.bodies.size());
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    reports[b].name = scene.bodies[b].name;
    reports[b].method = scene.bodies[b].method;
    reports[b].analytic_volume = model.bodies[b].analytic_volume;
    reports[b].analytic_mass =
        model.bodies[b].analytic_volume * model.materials[static_cast<std::size_t>(model.bodies[b].material)].density;
  }

  std::vector<GroupPoints> occupied;
  std::size_t candidates = 0;
  for (const auto& group : join_groups(scene)) {
    const io::BodySpec& first = scene.bodies[group.front()];
    for (std::size_t b : group) {
      const io::BodySpec& spec = scene.bodies[b];
      if (group.size() == 1) continue;
      if (spec.method != first.method || spec.method == Method::masspoints)
        throw InputError(spec.where + ": body '" + spec.name + "' is joined with '" + first.name +
                         "': joined bodies are all dem or all fem");
      if (spec.method == Method::fem) {
        if (spec.velocity != first.velocity)
          throw InputError(spec.where + ": fem body '" + spec.name + "' is joined with '" + first.name +
                           "' and shares its nodes: it must have the same velocity");
        continue;  // fem bodies are meshed each on its own and share the nodes where they touch
      }
      if (spec.lattice != first.lattice || spec.spacing != first.spacing)
        throw InputError(spec.where + ": body '" + spec.name + "' is joined with '" + first.name +
                         "' and must share its lattice and spacing (" + first.lattice + ", " + mm(first.spacing) + ")");
    }
    Activity activity("discretizing body '" + first.name + "' (" + first.where + ")");
    GroupPoints occ;
    occ.bodies = group;
    for (std::size_t b : group) {
      const Aabb box = shapes[b]->bounds();
      occ.bounds.extend(box.min);
      occ.bounds.extend(box.max);
    }

    if (first.method == Method::fem) {
      // Each body meshed on its own; a node of a later body of the group at the position of
      // one of an earlier body's (within a millionth of the smallest element size) is that node.
      Mesh& mesh = model.mesh;
      double smallest = first.spacing;
      for (std::size_t b : group) smallest = std::min(smallest, scene.bodies[b].spacing);
      const double tolerance = 1e-6 * smallest;
      std::map<std::array<std::int64_t, 3>, Index> shared;  // quantized position -> node, this group
      auto key_of = [&](const Vec3& x) {
        return std::array<std::int64_t, 3>{std::llround(x.x() / tolerance), std::llround(x.y() / tolerance),
                                           std::llround(x.z() / tolerance)};
      };
      const std::size_t group_first_element = mesh.element_count();
      for (std::size_t b : group) {
        const io::BodySpec& spec = scene.bodies[b];
        const Material& mat = model.materials[static_cast<std::size_t>(model.bodies[b].material)];
        const HexMesh hex = mesh_shape(spec.shape, spec.spacing, spec.wall_elements, mat.density, spec.name);
        const MeshQuality quality = check_quality(hex, spec.name);
        reports[b].min_jacobian_ratio = quality.min_jacobian_ratio;
        reports[b].max_aspect_ratio = quality.max_aspect_ratio;
        std::vector<Index> node_of(hex.node_position.size());
        for (std::size_t n = 0; n < hex.node_position.size(); ++n) {
          bool fresh = true;
          node_of[n] = static_cast<Index>(mesh.node_count());
          if (group.size() > 1) {  // a body of its own shares no node
            auto [it, inserted] = shared.try_emplace(key_of(hex.node_position[n]), node_of[n]);
            node_of[n] = it->second;
            fresh = inserted;
          }
          if (fresh) {
            mesh.node_id.push_back(static_cast<Index>(mesh.node_id.size()));
            mesh.node_position.push_back(hex.node_position[n]);
            mesh.node_velocity.push_back(spec.velocity);
            mesh.node_force.push_back(Vec3::Zero());
            mesh.node_mass.push_back(0.0);
          }
          mesh.node_mass[static_cast<std::size_t>(node_of[n])] += hex.node_mass[n];
        }
        for (std::size_t e = 0; e < hex.hex8.size(); ++e) {
          std::array<Index, 8> cell{};
          Vec3 centre = Vec3::Zero();
          for (std::size_t k = 0; k < 8; ++k) {
            cell[k] = node_of[static_cast<std::size_t>(hex.hex8[e][k])];
            centre += mesh.node_position[static_cast<std::size_t>(cell[k])] / 8.0;
          }
          occ.points.push_back(centre);
          mesh.hex8.push_back(cell);
          mesh.element_material.push_back(model.bodies[b].material);
          mesh.element_body.push_back(static_cast<std::int32_t>(b));
          mesh.eroded.push_back(0);
          mesh.plastic_strain.push_back(0.0);
          mesh.damage.push_back(0.0);
          mesh.stress.push_back({0, 0, 0, 0, 0, 0});
          mesh.internal_energy.push_back(0.0);
        }
        reports[b].elements = hex.hex8.size();
        reports[b].nodes = hex.node_position.size();
        reports[b].volume = std::accumulate(hex.element_volume.begin(), hex.element_volume.end(), 0.0);
        reports[b].mass = std::accumulate(hex.node_mass.begin(), hex.node_mass.end(), 0.0);
      }
      if (group.size() > 1) check_joined_meshes(mesh, group_first_element, group, scene, shapes);
    } else {
      const auto lattice = materials::parse_lattice(first.lattice);
      std::vector<const Shape*> solids;
      for (std::size_t b : group) solids.push_back(shapes[b].get());
      const bool dem = first.method == Method::dem;
      const LatticeFill fill = fill_lattice(solids, lattice, first.spacing, first.shape.transform.rotation, dem);
      candidates += fill.candidates;
      const double omega = materials::volume_per_particle(lattice, first.spacing);
      const double radius = first.spacing / 2.0;
      for (std::size_t b : group)
        if (std::find(fill.owner.begin(), fill.owner.end(),
                      static_cast<std::int32_t>(std::find(group.begin(), group.end(), b) - group.begin())) ==
            fill.owner.end())
          throw InputError(scene.bodies[b].where + ": body '" + scene.bodies[b].name +
                           "' holds no lattice point at spacing " + mm(first.spacing) + "; reduce the spacing");
      if (dem) {
        Particles& p = model.particles;
        const auto offset = static_cast<Index>(p.size());
        const std::size_t n_total = p.size() + fill.position.size();
        for (auto* v : {&p.position, &p.velocity, &p.force}) v->reserve(n_total);
        for (auto* v : {&p.radius, &p.mass, &p.volume}) v->reserve(n_total);
        p.id.reserve(n_total);
        p.material.reserve(n_total);
        p.body.reserve(n_total);
        Bonds& bonds = model.bonds;
        const std::size_t m_total = bonds.size() + fill.bond_i.size();
        bonds.i.reserve(m_total);
        bonds.j.reserve(m_total);
        bonds.rest_length.reserve(m_total);
        bonds.stiffness.reserve(m_total);
        bonds.broken.reserve(m_total);
        for (std::size_t k = 0; k < fill.position.size(); ++k) {
          const std::size_t b = group[static_cast<std::size_t>(fill.owner[k])];
          const Material& mat = model.materials[static_cast<std::size_t>(model.bodies[b].material)];
          p.id.push_back(static_cast<Index>(p.id.size()));
          p.position.push_back(fill.position[k]);
          p.velocity.push_back(scene.bodies[b].velocity);
          p.force.push_back(Vec3::Zero());
          p.radius.push_back(radius);
          p.mass.push_back(mat.density * omega);
          p.volume.push_back(omega);
          p.material.push_back(model.bodies[b].material);
          p.body.push_back(static_cast<std::int32_t>(b));
          occ.points.push_back(fill.position[k]);
        }
        // Bonds inside a body carry its calibrated k; a bond across two joined bodies is the
        // two half-bonds in series, k = 2 k1 k2 / (k1 + k2).
        for (std::size_t e = 0; e < fill.bond_i.size(); ++e) {
          const auto pi = static_cast<std::size_t>(fill.bond_i[e]), pj = static_cast<std::size_t>(fill.bond_j[e]);
          const double k1 = model.bodies[group[static_cast<std::size_t>(fill.owner[pi])]].calibration->bond_stiffness;
          const double k2 = model.bodies[group[static_cast<std::size_t>(fill.owner[pj])]].calibration->bond_stiffness;
          // sc next-nearest bonds have the same k as nearest ones (docs/dem-calibration.md).
          bonds.i.push_back(fill.bond_i[e] + offset);
          bonds.j.push_back(fill.bond_j[e] + offset);
          bonds.rest_length.push_back(fill.bond_length[e]);
          bonds.stiffness.push_back(k1 == k2 ? k1 : 2 * k1 * k2 / (k1 + k2));
          bonds.broken.push_back(0);
        }
      } else {
        MassPoints& q = model.masspoints;
        for (std::size_t k = 0; k < fill.position.size(); ++k) {
          const std::size_t b = group[static_cast<std::size_t>(fill.owner[k])];
          const Material& mat = model.materials[static_cast<std::size_t>(model.bodies[b].material)];
          q.position.push_back(fill.position[k]);
          q.velocity.push_back(scene.bodies[b].velocity);
          q.mass.push_back(mat.density * omega);
          q.radius.push_back(radius);
          q.fragment.push_back(-1);  // not from a fragment: placed by the scene
          reports[b].particles += 1;
          reports[b].volume += omega;
          reports[b].mass += mat.density * omega;
          occ.points.push_back(fill.position[k]);
        }
      }
    }
    occupied.push_back(std::move(occ));
  }

  // Overlap between groups: any point of one inside a solid of another.
  std::vector<std::uint8_t> inside;
  for (std::size_t a = 0; a < occupied.size(); ++a)
    for (std::size_t c = 0; c < occupied.size(); ++c) {
      if (a == c || !occupied[a].bounds.overlaps(occupied[c].bounds)) continue;
      for (std::size_t b : occupied[a].bodies) {
        const Aabb box = shapes[b]->bounds();
        std::vector<Vec3> near;
        for (const Vec3& p : occupied[c].points)
          if ((p.array() >= box.min.array()).all() && (p.array() <= box.max.array()).all()) near.push_back(p);
        if (near.empty()) continue;
        inside.resize(near.size());
        shapes[b]->classify(near.data(), near.size(), inside.data());
        const auto count = std::count(inside.begin(), inside.end(), std::uint8_t{1});
        if (count > 0) {
          const auto& other = scene.bodies[occupied[c].bodies.front()];
          throw InputError(
              scene.bodies[b].where + ": bodies '" + scene.bodies[b].name + "' and '" +
              (occupied[c].bodies.size() == 1 ? other.name : other.name + "' (and the bodies joined to it)") +
              "' overlap (" + std::to_string(count) + " of the latter's particles or element centres lie " +
              "inside the former); move them apart or join them with joined_with");
        }
      }
    }

  // FEM–DEM coupling interfaces (docs/coupling.md): before the boundary sets, which then
  // hold the tied and virtual particles too.
  if (scene.coupling) {
    coupling::parse_coupling_key(*scene.coupling, model);
    coupling::build_interfaces(model);
  }

  // Boundary sets.
  std::map<std::string, std::int32_t> body_index;
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) body_index[scene.bodies[b].name] = static_cast<std::int32_t>(b);
  for (const auto& spec : scene.boundary) {
    const auto region = make_shape(spec.region);
    BoundaryCondition bc;
    bc.name = spec.name;
    bc.velocity = spec.velocity;
    const std::int32_t only = spec.body ? body_index.at(*spec.body) : -1;
    const Particles& p = model.particles;
    inside.resize(p.size());
    region->classify(p.position.data(), p.size(), inside.data());
    for (std::size_t k = 0; k < p.size(); ++k)
      if (inside[k] && (only < 0 || p.body[k] == only)) bc.particles.push_back(static_cast<Index>(k));
    // A node belongs to the body of any element using it.
    const Mesh& mesh = model.mesh;
    const std::vector<std::uint8_t> node_in_body = nodes_of_body(mesh, only);
    inside.resize(mesh.node_count());
    region->classify(mesh.node_position.data(), mesh.node_count(), inside.data());
    for (std::size_t n = 0; n < mesh.node_count(); ++n)
      if (inside[n] && node_in_body[n]) bc.nodes.push_back(static_cast<Index>(n));
    if (bc.particles.empty() && bc.nodes.empty())
      throw InputError(spec.where + ": boundary '" + spec.name + "' selects no particle or node" +
                       (spec.body ? " of body '" + *spec.body + "'" : std::string()));
    model.boundary.push_back(std::move(bc));
  }

  // Tracers: the nearest particle or node.
  for (const auto& spec : scene.tracers) {
    Tracer t;
    t.name = spec.name;
    t.requested_position = spec.position;
    const std::int32_t only = spec.body ? body_index.at(*spec.body) : -1;
    double best = std::numeric_limits<double>::infinity();
    const Particles& p = model.particles;
    for (std::size_t k = 0; k < p.size(); ++k) {
      if (only >= 0 && p.body[k] != only) continue;
      const double d = (p.position[k] - spec.position).squaredNorm();
      if (d < best) {
        best = d;
        t.target = Tracer::Target::particle;
        t.index = static_cast<Index>(k);
      }
    }
    const Mesh& mesh = model.mesh;
    const std::vector<std::uint8_t> node_in_body = nodes_of_body(mesh, only);
    for (std::size_t n = 0; n < mesh.node_count(); ++n) {
      if (!node_in_body[n]) continue;
      const double d = (mesh.node_position[n] - spec.position).squaredNorm();
      if (d < best) {
        best = d;
        t.target = Tracer::Target::node;
        t.index = static_cast<Index>(n);
      }
    }
    if (!std::isfinite(best))
      throw InputError(spec.where + ": tracer '" + spec.name + "' has no particle or node to attach to");
    model.tracers.push_back(std::move(t));
  }

  // The arrays grew by appending; give back the slack before the model is handed on.
  for (auto* v : {&model.particles.position, &model.particles.velocity, &model.particles.force,
                  &model.mesh.node_position, &model.mesh.node_velocity, &model.mesh.node_force})
    v->shrink_to_fit();
  model.particles.id.shrink_to_fit();
  model.particles.radius.shrink_to_fit();
  model.particles.mass.shrink_to_fit();
  model.particles.volume.shrink_to_fit();
  model.particles.material.shrink_to_fit();
  model.particles.body.shrink_to_fit();
  model.bonds.i.shrink_to_fit();
  model.bonds.j.shrink_to_fit();
  model.bonds.rest_length.shrink_to_fit();
  model.bonds.stiffness.shrink_to_fit();
  model.bonds.broken.shrink_to_fit();

  if (report) {
    // Count the DEM bodies from the final model: the coupling interfaces may re-seed a body
    // or hand particles tributary masses.
    for (std::size_t b = 0; b < reports.size(); ++b)
      if (reports[b].method == Method::dem) reports[b].particles = 0, reports[b].volume = 0, reports[b].mass = 0;
    const Particles& p = model.particles;
    for (std::size_t k = 0; k < p.size(); ++k) {
      BodyReport& r = reports[static_cast<std::size_t>(p.body[k])];
      r.particles += 1;
      r.volume += p.volume[k];
      r.mass += p.mass[k];
    }
    std::vector<int> coordination(p.size(), 0);
    for (std::size_t e = 0; e < model.bonds.size(); ++e) {
      ++coordination[static_cast<std::size_t>(model.bonds.i[e])];
      ++coordination[static_cast<std::size_t>(model.bonds.j[e])];
    }
    std::size_t interior = 0;
    for (std::size_t k = 0; k < p.size(); ++k) {
      const auto lattice = materials::parse_lattice(scene.bodies[static_cast<std::size_t>(p.body[k])].lattice);
      interior += coordination[k] == coordination_number(lattice) ? 1 : 0;
    }
    report->bodies = std::move(reports);
    report->bonds = model.bonds.size();
    report->interior_particles = interior;
    report->lattice_candidates = candidates;
    report->model_bytes = model_bytes(model);
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report->cpu_seconds = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  }
  return model;
}

std::string format_report(const DiscretizeReport& r) {
  std::ostringstream s;
  s << std::left << std::setw(16) << "body" << std::setw(11) << "method" << std::right << std::setw(11) << "particles"
    << std::setw(10) << "elements" << std::setw(14) << "V analytic" << std::setw(14) << "V discrete" << std::setw(13)
    << "m analytic" << std::setw(13) << "m discrete" << std::setw(9) << "error"
    << "\n";
  std::size_t particles = 0, elements = 0;
  double analytic_mass = 0, mass = 0;
  for (const auto& b : r.bodies) {
    const char* method = b.method == Method::dem ? "dem" : b.method == Method::fem ? "fem" : "masspoints";
    s << std::left << std::setw(16) << b.name << std::setw(11) << method << std::right << std::setw(11) << b.particles
      << std::setw(10) << b.elements << std::scientific << std::setprecision(4) << std::setw(14) << b.analytic_volume
      << std::setw(14) << b.volume << std::setw(13) << b.analytic_mass << std::setw(13) << b.mass << std::fixed
      << std::setprecision(2) << std::setw(8) << 100.0 * (b.mass - b.analytic_mass) / b.analytic_mass << "%\n";
    particles += b.particles;
    elements += b.elements;
    analytic_mass += b.analytic_mass;
    mass += b.mass;
  }
  s << std::defaultfloat << std::setprecision(3);
  for (const auto& b : r.bodies)
    if (b.method == Method::fem)
      s << "mesh of '" << b.name << "': smallest corner Jacobian " << b.min_jacobian_ratio
        << " of the element's mean, largest aspect ratio " << b.max_aspect_ratio << "\n";
  s << std::setprecision(6);
  s << "total: " << particles << " particles, " << r.bonds << " bonds (" << r.interior_particles
    << " particles fully bonded), " << elements << " elements; mass " << mass << " kg (analytic " << analytic_mass
    << " kg)\n";
  s << "memory: " << log::format_bytes(static_cast<double>(r.model_bytes)) << "; " << std::setprecision(3) << r.seconds
    << " s wall, " << r.cpu_seconds << " s CPU";
  if (r.cpu_seconds > 0 && particles > 0)
    s << " (" << std::setprecision(3) << static_cast<double>(particles) / r.cpu_seconds / 1e6
      << " million particles per CPU second)";
  s << "\n";
  return s.str();
}

}  // namespace shard::geometry
