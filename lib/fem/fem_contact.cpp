#include "fem/fem_contact.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace shard::fem {

namespace {

// Barycentric weights of p (in the plane of the triangle) on triangle (a, b, c).
std::array<double, 3> barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e0 = b - a, e1 = c - a, e2 = p - a;
  const double d00 = e0.dot(e0), d01 = e0.dot(e1), d11 = e1.dot(e1), d20 = e2.dot(e0), d21 = e2.dot(e1);
  const double inverse = 1.0 / (d00 * d11 - d01 * d01);
  const double v = (d11 * d20 - d01 * d21) * inverse, w = (d00 * d21 - d01 * d20) * inverse;
  return {1 - v - w, v, w};
}

constexpr int triangle[2][3] = {{0, 1, 2}, {0, 2, 3}};

// Depths below this fraction of g_max count as in the plane; barycentric weights above minus
// this, as on the triangle (see find_contacts).
constexpr double plane_tolerance = 1e-6, edge_tolerance = 0.02;

// The share of g_max a node may move relative to a face in one step (the kinematic bound), and
// so the depth a pair can begin with through the face's front.
constexpr double step_depth_share = 0.25;

}  // namespace

template <class F>
void FemContact::for_each_face_in_reach(const Model& model, std::size_t s, const Vec3& x, F&& f) const {
  const auto& faces = surface_.faces();
  const auto own_first = node_bodies_.begin() + body_start_[s], own_last = node_bodies_.begin() + body_start_[s + 1];
  grid_.for_each_near_position(x, [&](std::int32_t k, const Vec3& c) {
    const auto face = static_cast<std::size_t>(k);
    const double reach = extent_[face] + depth_limit_[face];
    if ((c - x).squaredNorm() < reach * reach &&
        !std::binary_search(own_first, own_last, model.mesh.element_body[faces[face].element]))
      f(face);
  });
}

FemContact::FemContact(Model& model) : solid_(attach_solid(model)), surface_(model.mesh) { rebuild_surface(model); }

void FemContact::rebuild_surface(const Model& model) {
  const auto& mesh = model.mesh;
  surface_.rebuild(mesh);
  surface_version_ = solid_->topology_version;
  const auto& faces = surface_.faces();
  // The surface nodes and the bodies of their faces.
  std::vector<std::pair<std::size_t, std::int32_t>> node_body;
  for (const auto& face : faces)
    for (Index n : face.node) node_body.emplace_back(static_cast<std::size_t>(n), mesh.element_body[face.element]);
  std::sort(node_body.begin(), node_body.end());
  node_body.erase(std::unique(node_body.begin(), node_body.end()), node_body.end());
  surface_node_.clear();
  body_start_.clear();
  node_bodies_.clear();
  for (std::size_t k = 0; k < node_body.size(); ++k) {
    if (k == 0 || node_body[k].first != node_body[k - 1].first) {
      surface_node_.push_back(node_body[k].first);
      body_start_.push_back(static_cast<std::uint32_t>(node_bodies_.size()));
    }
    node_bodies_.push_back(node_body[k].second);
  }
  body_start_.push_back(static_cast<std::uint32_t>(node_bodies_.size()));
  face_slot_.resize(faces.size());
  for (std::size_t k = 0; k < faces.size(); ++k)
    for (int v = 0; v < 4; ++v)
      face_slot_[k][v] = static_cast<std::uint32_t>(
          std::lower_bound(surface_node_.begin(), surface_node_.end(), static_cast<std::size_t>(faces[k].node[v])) -
          surface_node_.begin());
}

void FemContact::add_forces(Model& model) {
  if (surface_version_ != solid_->topology_version) rebuild_surface(model);
  std::swap(previous_pairs_, pairs_);
  find_contacts(model);
  // Between the two kicks of a step: the previous forces have acted from the step's start and
  // the present ones are about to act from these (half-step) velocities.
  step_power_.clear();
  append_power(model, previous_pairs_, step_power_);
  append_power(model, pairs_, step_power_);
  if (!evaluated_) {  // the start of a run or of a restart, at full-step velocities
    start_power_.clear();
    append_power(model, pairs_, start_power_);
    accounted_energy_ = pair_energy_;
    evaluated_ = true;
  }
}

void FemContact::find_contacts(Model& model) {
  auto& mesh = model.mesh;
  const auto& faces = surface_.faces();
  pairs_.clear();
  pair_energy_.clear();
  std::vector<std::array<std::int64_t, 2>> previous_key;
  std::vector<double> previous_offset;
  previous_key.swap(mesh.node_contact_pair);
  previous_offset.swap(mesh.node_contact_offset);
  auto pushed_depth = [&](std::size_t node) { return node < pushed_depth_.size() ? pushed_depth_[node] : 0.0; };
  pair_dt_ = std::numeric_limits<double>::infinity();
  // Per face at the present positions (so that nothing depends on when the surface was last
  // rebuilt, which differs between ranks): centroid, extent, area vector and g_max = V0 / (2 A);
  // and each surface node's outward normal, the sum of its faces' area vectors.
  const auto& position = mesh.node_position;
  centroid_.resize(faces.size());
  extent_.assign(faces.size(), 0.0);
  depth_limit_.resize(faces.size());
  node_normal_.assign(surface_node_.size(), Vec3::Zero());
  reach_ = 0;
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const auto& f = faces[k].node;
    Vec3 c = Vec3::Zero();
    for (Index n : f) c += position[static_cast<std::size_t>(n)];
    centroid_[k] = 0.25 * c;
    for (Index n : f) extent_[k] = std::max(extent_[k], (position[static_cast<std::size_t>(n)] - centroid_[k]).norm());
    const Vec3 area =
        0.5 * (position[static_cast<std::size_t>(f[2])] - position[static_cast<std::size_t>(f[0])])
                  .cross(position[static_cast<std::size_t>(f[3])] - position[static_cast<std::size_t>(f[1])]);
    const double a = area.norm();
    depth_limit_[k] = a > 0 ? 0.5 * solid_->reference_volume[faces[k].element] / a : 0.0;
    reach_ = std::max(reach_, extent_[k] + depth_limit_[k]);
    for (std::uint32_t s : face_slot_[k]) node_normal_[s] += area;
  }
  if (faces.empty()) return;
  grid_.build(centroid_, reach_);
  // The nodes within reach of another body's faces (their bounding box widened by the reach);
  // the others have no candidate and are skipped here and in the time-step bound.
  std::vector<Vec3> lo(model.bodies.size(), Vec3::Constant(std::numeric_limits<double>::infinity()));
  std::vector<Vec3> hi(model.bodies.size(), -lo.front());
  for (const auto& face : faces)
    for (Index n : face.node) {
      const auto b = static_cast<std::size_t>(mesh.element_body[face.element]);
      lo[b] = lo[b].cwiseMin(position[static_cast<std::size_t>(n)]);
      hi[b] = hi[b].cwiseMax(position[static_cast<std::size_t>(n)]);
    }
  near_other_.assign(surface_node_.size(), 0);
  for (std::size_t s = 0; s < surface_node_.size(); ++s) {
    const Vec3& x = position[surface_node_[s]];
    for (std::size_t b = 0; b < lo.size() && !near_other_[s]; ++b)
      near_other_[s] = (x.array() >= lo[b].array() - reach_).all() && (x.array() <= hi[b].array() + reach_).all() &&
                       !std::binary_search(node_bodies_.begin() + body_start_[s],
                                           node_bodies_.begin() + body_start_[s + 1], static_cast<std::int32_t>(b));
  }
  for (std::size_t s = 0; s < surface_node_.size(); ++s) {
    if (!near_other_[s]) continue;
    const std::size_t n = surface_node_[s];
    const Vec3 x = mesh.node_position[n];
    candidates_.clear();
    for_each_face_in_reach(model, s, x, [&](std::size_t face) { candidates_.push_back(face); });
    if (candidates_.empty()) continue;
    std::sort(candidates_.begin(), candidates_.end());
    Pair best{};
    best.depth = std::numeric_limits<double>::infinity();
    double best_inside = -std::numeric_limits<double>::infinity();
    for (std::size_t face : candidates_) {
      const auto& f = faces[face];
      const auto& h = mesh.hex8[f.element];
      if (std::find(h.begin(), h.end(), static_cast<Index>(n)) != h.end()) continue;
      // The face's triangle that holds the node's projection best.
      Pair pair{};
      double pair_inside = -std::numeric_limits<double>::infinity();
      for (const auto& t : triangle) {
        std::array<std::size_t, 3> corner;
        for (int v = 0; v < 3; ++v) corner[v] = static_cast<std::size_t>(f.node[t[v]]);
        const Vec3 &a = mesh.node_position[corner[0]], &b = mesh.node_position[corner[1]],
                   &c = mesh.node_position[corner[2]];
        Vec3 normal = (b - a).cross(c - a);
        const double length = normal.norm();
        if (!(length > 0)) continue;
        normal /= length;
        // Only a face that the node's own surface faces: at the edge of a body whose side is
        // flush with the other's, a node may lie a rounding error behind the other's side face,
        // which it slides along and never enters.
        if (!(node_normal_[s].dot(normal) < 0)) continue;
        const double depth = -(x - a).dot(normal);
        if (!(depth > 0 && depth <= depth_limit_[face])) continue;
        // Inside the triangle, or beyond its edges by less than edge_tolerance of its height: a
        // node on the rim of a face flush with the rim of the other body's (two aligned bars)
        // leaves it by the wobble of its element's hourglass modes, and would come and go.
        const auto w = barycentric(x + depth * normal, a, b, c);
        const double inside = std::min({w[0], w[1], w[2]});
        if (inside >= -edge_tolerance && inside > pair_inside) {
          pair = {n, face, corner, w, normal, face_stiffness(*solid_, mesh, f.element), depth};
          pair_inside = inside;
        }
      }
      if (!std::isfinite(pair_inside)) continue;
      {
        // Where the node was not behind the face at the previous evaluation and is now deeper
        // than it could have come through the face's front in one step (a quarter of g_max,
        // the kinematic bound) and than it pushed before, it came from the side, from another
        // face, or the face was uncovered by erosion under it: the part of the depth beyond
        // that is not pushed back (the offset, never more than the present depth), so the node
        // goes on pushing as hard as before and the new pair injects no energy.
        const std::array<std::int64_t, 2> key{static_cast<std::int64_t>(n), static_cast<std::int64_t>(f.slot)};
        const auto it = std::lower_bound(previous_key.begin(), previous_key.end(), key);
        const double entry = f.uncovered ? 0.0 : step_depth_share * depth_limit_[face];
        const double offset =
            it != previous_key.end() && *it == key
                ? std::min(previous_offset[static_cast<std::size_t>(it - previous_key.begin())], pair.depth)
                : std::max(0.0, pair.depth - std::max(pushed_depth(n), entry));
        mesh.node_contact_pair.push_back(key);
        mesh.node_contact_offset.push_back(offset);
        pair.depth -= offset;
      }
      // A node in the plane of a face (its body's side flush with the other's: the edge nodes
      // of two aligned bars) is not behind it; rounding must not make it so, or it would stay
      // paired with that face at no depth while it enters the one it hits. Of the others the
      // shallowest acts; of faces at the same depth (coplanar neighbours), the one that holds
      // the projection best.
      const double same = plane_tolerance * depth_limit_[face];
      if (!(pair.depth > same)) continue;
      if (pair.depth < best.depth - same || (pair.depth <= best.depth + same && pair_inside > best_inside)) {
        best = pair;
        best_inside = pair_inside;
      }
    }
    if (!std::isfinite(best.depth)) continue;
    best.force *= best.stiffness * best.depth;  // held the normal: now k g along it
    pairs_.push_back(best);
  }
  pushed_depth_.assign(mesh.node_count(), 0.0);
  for (const auto& pair : pairs_) pushed_depth_[pair.node] = pair.depth;
  // The pairs sorted by (node, face) for the next evaluation's look-up.
  mesh.sort_node_contact_pairs();
  // The forces (each touched node's force before the pushes kept, so that a rebuild after
  // erosion gives the bits of a fresh evaluation on the new surface, as a restart makes), and
  // the stiffness rows of the booked pairs for the step (each node's sum over the pairs it takes
  // part in: k as the node behind the face, w_i k as a corner).
  before_.clear();
  ++evaluation_;
  node_seen_.resize(mesh.node_count(), -1);
  auto push = [&](std::size_t node, const Vec3& f) {
    if (node_seen_[node] != evaluation_) {
      before_.emplace_back(node, mesh.node_force[node]);
      node_seen_[node] = evaluation_;
    }
    mesh.node_force[node] += f;
  };
  std::vector<std::pair<std::size_t, double>> rows;
  for (const auto& pair : pairs_) {
    push(pair.node, pair.force);
    for (int v = 0; v < 3; ++v) push(pair.corner[v], -pair.weight[v] * pair.force);
    if (!books_node(pair.node)) continue;
    pair_energy_.push_back(0.5 * pair.stiffness * pair.depth * pair.depth);
    rows.emplace_back(pair.node, pair.stiffness);
    for (int v = 0; v < 3; ++v) rows.emplace_back(pair.corner[v], pair.weight[v] * pair.stiffness);
  }
  std::sort(rows.begin(), rows.end());
  for (std::size_t a = 0; a < rows.size();) {
    double stiffness = 0;
    std::size_t b = a;
    for (; b < rows.size() && rows[b].first == rows[a].first; ++b) stiffness += rows[b].second;
    if (stiffness > 0) pair_dt_ = std::min(pair_dt_, contact_row_dt(mesh.node_mass[rows[a].first], stiffness, 0.0));
    a = b;
  }
}

void FemContact::append_power(const Model& model, const std::vector<Pair>& pairs, std::vector<double>& out) const {
  const auto& v = model.mesh.node_velocity;
  for (const auto& pair : pairs) {
    if (books_node(pair.node)) out.push_back(pair.force.dot(v[pair.node]));
    for (int c = 0; c < 3; ++c)
      if (books_node(pair.corner[c])) out.push_back(-pair.weight[c] * pair.force.dot(v[pair.corner[c]]));
  }
}

// released += -(work of the contact forces) - (change of the stored energy), term by term;
// the work of the step is dt/4 times the power of the previous forces at the step's start and
// half-step velocities and of the present ones at the half-step and end velocities.
void FemContact::book_released(double dt) {
  for (const auto* power : {&start_power_, &step_power_})
    for (double w : *power) released_.add(-0.25 * dt * w);
  for (double e : accounted_energy_) released_.add(e);
  for (double e : pair_energy_) released_.add(-e);
  accounted_energy_ = pair_energy_;
}

bool FemContact::after_step(Model& model, double dt) {
  std::vector<double> end;
  append_power(model, pairs_, end);
  step_power_.insert(step_power_.end(), end.begin(), end.end());
  book_released(dt);
  start_power_ = std::move(end);
  step_power_.clear();
  if (surface_version_ == solid_->topology_version) return false;
  // Elements eroded in this step (erosion runs before this effect): the next half kick applies
  // the forces of the new surface, and the pairs whose face went release their energy now.
  // The forces go back to their values before this effect's pushes (with coupling, whose forces
  // came after them, the pushes are taken off instead).
  if (model.coupling.empty()) {
    for (const auto& [node, force] : before_) model.mesh.node_force[node] = force;
  } else {
    for (const auto& pair : pairs_) {
      model.mesh.node_force[pair.node] -= pair.force;
      for (int v = 0; v < 3; ++v) model.mesh.node_force[pair.corner[v]] += pair.weight[v] * pair.force;
    }
  }
  rebuild_surface(model);
  find_contacts(model);
  book_released(0.0);
  start_power_.clear();
  append_power(model, pairs_, start_power_);
  return false;
}

double FemContact::stable_dt(const Model& model) const {
  double dt = pair_dt_;
  const auto& mesh = model.mesh;
  const auto& faces = surface_.faces();
  if (faces.empty() || centroid_.size() != faces.size() || near_other_.size() != surface_node_.size())
    return dt;  // no evaluation yet
  // For a node within reach of another body's face (at the last evaluation's centroids): the
  // rows of the pair it would make, before it makes it (a node that entered a face by more
  // than about v / w in one step would be thrown back faster than it came), taken at 2 k on
  // the lightest of the node and the face's corners (the node may be both behind a face and
  // a corner of the other side's pairs); and the kinematic bound, at most g_max / 4 relative
  // to the face's centroid per step.
  for (std::size_t s = 0; s < surface_node_.size(); ++s) {
    const std::size_t n = surface_node_[s];
    if (!near_other_[s] || !books_node(n)) continue;
    for_each_face_in_reach(model, s, mesh.node_position[n], [&](std::size_t face) {
      Vec3 face_velocity = Vec3::Zero();
      double m = mesh.node_mass[n];
      for (Index corner : faces[face].node) {
        face_velocity += 0.25 * mesh.node_velocity[static_cast<std::size_t>(corner)];
        m = std::min(m, mesh.node_mass[static_cast<std::size_t>(corner)]);
      }
      dt = std::min(dt, contact_row_dt(m, 2.0 * face_stiffness(*solid_, mesh, faces[face].element), 0.0));
      const double speed = (mesh.node_velocity[n] - face_velocity).norm();
      if (speed > 0) dt = std::min(dt, step_depth_share * depth_limit_[face] / speed);
    });
  }
  return dt;
}

void FemContact::report(const Model&, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const {
  ExactSum stored;
  for (double e : pair_energy_) stored.add(e);
  terms.push_back({"fem_contact", stored.value(), EnergyTerm::Kind::stored, stored});
  terms.push_back({"fem_contact_released", released_.value(), EnergyTerm::Kind::dissipated, released_});
  counters.push_back({"fem_contacts", static_cast<double>(pair_energy_.size())});
}

void FemContact::restore(const std::vector<EnergyTerm>& terms, const std::vector<Counter>&) {
  for (const auto& t : terms)
    if (t.name == "fem_contact_released") released_ = t.exact ? *t.exact : ExactSum(t.value);
}

}  // namespace shard::fem
