#include "fem/masspoint_contact.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "fem/hex8.hpp"
#include "fem/inference.hpp"

namespace shard::fem {

// The share of an impact's heat that stays in the wall. In the shock of two half-spaces the
// pressure P is the same on either side and each material's specific internal energy rises by
// half its particle velocity squared (Rankine–Hugoniot), so the target is heated at the rate
// P u_t / 2 and the impactor at P u_p / 2, u_t + u_p = v: the target's share is u_t / v =
// Z_p / (Z_p + Z_t) with the acoustic impedances Z = rho c = sqrt(rho K) (1/2 for like materials).
double MasspointContact::heating_share(const Model& model, std::size_t point, std::size_t element) const {
  if (model.run.impact_heating) return *model.run.impact_heating;
  const auto& wall = solid_->materials[static_cast<std::size_t>(model.mesh.element_material[element])];
  const double z_t = std::sqrt(wall.density * wall.bulk_modulus);
  double z_p = point_impedance_[static_cast<std::size_t>(model.particles.material[point])];
  if (!(z_p > 0)) z_p = z_t;
  return z_p / (z_p + z_t);
}

MasspointContact::MasspointContact(Model& model)
    : solid_(attach_solid(model)), surface_(model.mesh), damping_ratio_(model.run.masspoint_damping) {
  for (const auto& m : model.materials)
    point_impedance_.push_back(m.youngs_modulus > 0 && m.density > 0 ? std::sqrt(m.density * m.bulk_modulus()) : 0.0);
  for (const auto& interface : model.coupling.interfaces) coupled_.push_back({interface.dem_body, interface.fem_body});
  std::sort(coupled_.begin(), coupled_.end());
  select_points(model);
  mesh_lo_ = Vec3::Constant(std::numeric_limits<double>::infinity());
  mesh_hi_ = -mesh_lo_;
  for (const Vec3& x : model.mesh.node_position) {
    mesh_lo_ = mesh_lo_.cwiseMin(x);
    mesh_hi_ = mesh_hi_.cwiseMax(x);
  }
  rebuild_surface(model);
}

void MasspointContact::select_points(const Model& model) {
  const auto& p = model.particles;
  const auto& c = model.coupling;
  std::vector<std::uint8_t> tied(p.size(), 0);
  for (Index i : c.hybrid_particle) tied[static_cast<std::size_t>(i)] = 1;
  for (const SlavedParticles* slaved : {&c.support, &c.virtuals})
    for (Index i : slaved->particle) tied[static_cast<std::size_t>(i)] = 1;
  points_.clear();
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Method method = model.bodies[static_cast<std::size_t>(p.body[i])].method;
    if (method == Method::masspoints || (method == Method::dem && !tied[i])) points_.push_back(i);
  }
  node_seen_.assign(model.mesh.node_count(), -1);
  point_seen_.assign(p.size(), -1);
  selected_particles_ = p.size();
  selected_revision_ = c.revision;
}

bool MasspointContact::blocked(const Model& model, std::size_t point, std::size_t element) const {
  const std::array<std::int32_t, 2> key{model.particles.body[point], model.mesh.element_body[element]};
  return std::binary_search(coupled_.begin(), coupled_.end(), key);
}

void MasspointContact::rebuild_surface(const Model& model) {
  surface_.rebuild(model.mesh);
  surface_version_ = solid_->topology_version;
}

void MasspointContact::add_forces(Model& model) {
  // Particles appended, ties changed, elements converted (conversion marks them eroded without
  // the solid): the points and the surface again.
  if (model.particles.size() != selected_particles_ || model.coupling.revision != selected_revision_) {
    select_points(model);
    rebuild_surface(model);
  }
  if (surface_version_ != solid_->topology_version) rebuild_surface(model);
  std::swap(previous_pushes_, pushes_);
  std::swap(previous_pair_dashpots_, pair_dashpots_);
  find_contacts(model);
  // The work of a half kick by a force f that takes a velocity from v to v' is exactly
  // dt/2 f . (v + v') / 2, whatever dt does from step to step. Here, between the two kicks
  // of a step, the previous forces have acted from the step's start and the present ones
  // are about to act from these (half-step) velocities.
  step_power_.clear();
  append_power(model, previous_pushes_, previous_pair_dashpots_, step_power_);
  append_power(model, pushes_, pair_dashpots_, step_power_);
  if (!evaluated_) {
    // The first evaluation: at the start of the run or of a restart, at full-step velocities.
    start_power_.clear();
    append_power(model, pushes_, pair_dashpots_, start_power_);
    accounted_energy_ = pair_energy_;
    evaluated_ = true;
  }
}

void MasspointContact::append_power(const Model& model, const std::vector<Push>& pushes,
                                    const std::vector<PairDashpot>& pairs, Power& out) const {
  for (const auto& push : pushes)
    if (push.node ? books_node(push.index) : books(push.index)) {
      const Vec3& v = push.node ? model.mesh.node_velocity[push.index] : model.particles.velocity[push.index];
      out.penalty.push_back((push.force - push.dashpot).dot(v));
      out.dashpot.push_back(push.dashpot.dot(v));
    }
  // A pair's dashpot power on the relative motion of its point and the face's closest point:
  // summed over the pairs, the dashpot terms above.
  for (const auto& pd : pairs) {
    Vec3 relative = model.particles.velocity[pd.point];
    for (int v = 0; v < 3; ++v) relative -= pd.weight[v] * model.mesh.node_velocity[pd.node[v]];
    out.heating.emplace_back(pd.element, pd.share * pd.force.dot(relative));
  }
}

// released += -(work of the penalty forces) - (change of the stored energy), term by term;
// impact += -(work of the dashpot forces). The work of the step is dt/4 times the power of
// the previous forces at the step's start and half-step velocities and of the present ones
// at the half-step and end velocities (the two half kicks, exactly).
// The heat: the same work per pair, its share into the face's element (not into one that eroded
// in the step: its energy has been booked). Every rank that holds the element and evaluates the
// pair's point heats its copy alike; the element's booker moves the heat from impact into the
// element's energy (it holds a node of the element, so it evaluates every point on its faces).
void MasspointContact::book_released(Model& model, double dt) {
  for (const Power* power : {&start_power_, &step_power_}) {
    for (double w : power->penalty) released_.add(-0.25 * dt * w);
    for (double w : power->dashpot) impact_.add(-0.25 * dt * w);
    for (const auto& [e, w] : power->heating) {
      const double heat = -0.25 * dt * w;
      if (model.mesh.eroded[e] || heat == 0) continue;
      model.mesh.internal_energy[e] += heat;
      if (solid_->books(e)) {
        impact_.add(-heat);
        heat_.add(heat);
      }
    }
  }
  for (double e : accounted_energy_) released_.add(e);
  for (double e : pair_energy_) released_.add(-e);
  accounted_energy_ = pair_energy_;
}

bool MasspointContact::after_step(Model& model, double dt) {
  // Energy conservation of the contact over the step: work of its forces W = -(E1 - E0)
  // for a conservative penalty; what is not, left the surface with a jump of the contact set.
  // The present forces at the step's end velocities close the step and open the next.
  Power end;
  append_power(model, pushes_, pair_dashpots_, end);
  step_power_.append(end);
  book_released(model, dt);
  start_power_ = std::move(end);
  step_power_.clear();
  if (surface_version_ == solid_->topology_version) return false;
  // Elements eroded in this step (erosion runs before this effect): the contact forces the
  // next half kick applies are those of the new surface, and the energy of the pairs whose
  // face went is released now. (So the state after a step, which a checkpoint holds, is a
  // function of the positions and the eroded set: a restart evaluates the same surface.)
  // The forces go back to their values before this effect's pushes, so the new ones add to
  // the same bits as in an evaluation on the new surface.
  auto& p = model.particles;
  auto& mesh = model.mesh;
  if (model.coupling.empty()) {
    for (const auto& b : before_) (b.node ? mesh.node_force[b.index] : p.force[b.index]) = b.force;
  } else {
    // Coupling forces were added after these pushes: take the pushes off instead.
    for (const auto& push : pushes_) (push.node ? mesh.node_force[push.index] : p.force[push.index]) -= push.force;
  }
  rebuild_surface(model);
  find_contacts(model);
  book_released(model, 0.0);  // the energy of the pairs that went or came with the surface
  start_power_.clear();
  append_power(model, pushes_, pair_dashpots_, start_power_);
  return false;
}

void MasspointContact::find_contacts(Model& model) {
  const auto& faces = surface_.faces();
  auto& mesh = model.mesh;
  auto& p = model.particles;
  pair_energy_.clear();
  contacts_ = 0;
  pair_dt_ = std::numeric_limits<double>::infinity();
  pushes_.clear();
  before_.clear();
  pair_dashpots_.clear();
  ++evaluation_;
  // The pairs of the previous evaluation (sorted), and those of this one.
  std::vector<std::array<std::int64_t, 2>> previous_pair;
  std::vector<double> previous_offset, previous_dashpot;
  previous_pair.swap(mesh.contact_pair);
  previous_offset.swap(mesh.contact_offset);
  previous_dashpot.swap(mesh.contact_dashpot);
  const bool restoring = !evaluated_ && previous_dashpot.size() == previous_pair.size();
  mesh.contact_pair.clear();
  mesh.contact_offset.clear();
  mesh.contact_dashpot.clear();
  auto record_pair = [&](const std::array<std::int64_t, 2>& key, double offset, double dashpot) {
    mesh.contact_pair.push_back(key);
    mesh.contact_offset.push_back(offset);
    mesh.contact_dashpot.push_back(dashpot);
  };
  previous_depth_.swap(depth_);
  depth_.assign(p.size(), 0.0);

  // Each face's centroid and radius (centroid to farthest corner), the largest radius and the
  // bounding box of the live surface.
  mesh_lo_ = Vec3::Constant(std::numeric_limits<double>::infinity());
  mesh_hi_ = -mesh_lo_;
  face_radius_ = 0;
  face_centroid_.resize(faces.size());
  face_extent_.assign(faces.size(), 0.0);
  for (std::size_t k = 0; k < faces.size(); ++k) {
    Vec3 c = Vec3::Zero();
    for (Index n : faces[k].node) c += mesh.node_position[static_cast<std::size_t>(n)];
    c *= 0.25;
    face_centroid_[k] = c;
    for (Index n : faces[k].node) {
      const Vec3& x = mesh.node_position[static_cast<std::size_t>(n)];
      face_extent_[k] = std::max(face_extent_[k], (x - c).norm());
      mesh_lo_ = mesh_lo_.cwiseMin(x);
      mesh_hi_ = mesh_hi_.cwiseMax(x);
    }
    face_radius_ = std::max(face_radius_, face_extent_[k]);
  }
  if (points_.empty() || faces.empty()) return;
  // The mass points that can touch the surface, and the region they span.
  double r_max = 0;
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  std::vector<std::size_t> near;
  for (std::size_t i : points_) {
    const Vec3& x = p.position[i];
    double r = p.radius[i];
    if (!evaluates(i) || (x.array() + r < mesh_lo_.array()).any() || (x.array() - r > mesh_hi_.array()).any())
      continue;
    near.push_back(i);
    r_max = std::max(r_max, r);
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  if (near.empty()) return;
  const double reach = r_max + face_radius_;
  lo.array() -= reach;
  hi.array() += reach;
  centroid_.clear();
  near_face_.clear();
  for (std::size_t k = 0; k < faces.size(); ++k) {
    const Vec3& c = face_centroid_[k];
    if ((c.array() < lo.array()).any() || (c.array() > hi.array()).any()) continue;
    centroid_.push_back(c);
    near_face_.push_back(k);
  }
  if (centroid_.empty()) return;
  grid_.build(centroid_, reach);

  // A node's or point's force before the first push of this evaluation.
  auto push_to = [&](std::size_t index, bool node, const Vec3& f, const Vec3& f_dashpot) {
    auto& seen = node ? node_seen_[index] : point_seen_[index];
    Vec3& target = node ? mesh.node_force[index] : p.force[index];
    if (seen != evaluation_) {
      before_.push_back({index, node, target});
      seen = evaluation_;
    }
    target += f;
    pushes_.push_back({index, node, f, f_dashpot});
  };
  // The stable step of one point's pairs: the row of the point and of each node over this
  // point's pairs (row_dt). Pairs of other points on the same node are not summed: the debris
  // points of a cloud are lighter than the nodes they share, so their own rows bound them.
  std::array<double, 2> point_row{0, 0};                    // sum of k and c over the point's pairs
  std::vector<std::pair<Index, std::array<double, 2>>> node_rows;  // w k and w c per pair and node
  auto bound_point_and_its_nodes = [&](double m) {
    pair_dt_ = std::min(pair_dt_, contact_row_dt(m, point_row[0], point_row[1]));
    std::sort(node_rows.begin(), node_rows.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t a = 0; a < node_rows.size();) {
      std::array<double, 2> sum{0, 0};
      std::size_t b = a;
      for (; b < node_rows.size() && node_rows[b].first == node_rows[a].first; ++b) {
        sum[0] += node_rows[b].second[0];
        sum[1] += node_rows[b].second[1];
      }
      const double m_node = mesh.node_mass[static_cast<std::size_t>(node_rows[a].first)];
      if (sum[0] > 0) pair_dt_ = std::min(pair_dt_, contact_row_dt(m_node, sum[0], sum[1]));
      a = b;
    }
  };
  for (std::size_t i : near) {
    const Vec3 x = p.position[i];
    const double r = p.radius[i];
    const bool booked = books(i);
    Vec3 force_on_point = Vec3::Zero(), dashpot_on_point = Vec3::Zero();
    point_row = {0, 0};
    node_rows.clear();
    // The faces near the point in surface order (the grid's order depends on its extent):
    // those whose centroid is closer than r + the largest face radius (no other can reach it).
    candidates_.clear();
    const double reach_point = r + face_radius_;
    grid_.for_each_near_position(x, [&](std::int32_t slot, const Vec3& centroid) {
      if ((centroid - x).squaredNorm() < reach_point * reach_point)
        candidates_.push_back(near_face_[static_cast<std::size_t>(slot)]);
    });
    std::sort(candidates_.begin(), candidates_.end());
    for (std::size_t candidate : candidates_) {
      const SurfaceFace& face = faces[candidate];
      const Vec3* corner[4];
      for (int c = 0; c < 4; ++c) corner[c] = &mesh.node_position[static_cast<std::size_t>(face.node[c])];
      // The two triangles (0 1 2) and (0 2 3); the one that penetrates deeper acts.
      double best_depth = 0;
      int best_tri = -1;
      std::array<double, 3> best_w{};
      Vec3 best_normal = Vec3::Zero();
      static constexpr int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
      for (int t = 0; t < 2; ++t) {
        const Vec3& a = *corner[tri[t][0]];
        const Vec3& b = *corner[tri[t][1]];
        const Vec3& c = *corner[tri[t][2]];
        Vec3 n = (b - a).cross(c - a);
        double nn = n.norm();
        if (!(nn > 0)) continue;
        n /= nn;
        auto w = closest_on_triangle(x, a, b, c);
        Vec3 q = w[0] * a + w[1] * b + w[2] * c;
        Vec3 gap = x - q;
        double d = gap.dot(n);
        // The sphere acts only if its surface reaches the closest point (a centre more than
        // r behind the face has passed through: it keeps flying).
        double dist = gap.norm();
        if (dist >= r) continue;
        // Over the triangle (closest point inside it) the push is along the outward normal by
        // r - d, in front of the plane and behind it. Beside it the sphere touches an edge or
        // corner: the push is by r - |gap| along the line from the closest point, on either
        // side of the plane (a centre beside the triangle and behind its plane is in a hole or
        // past the plate's edge, not in the material), so the depth does not jump when the
        // centre crosses the plane there.
        const bool over = w[0] > 0 && w[1] > 0 && w[2] > 0;
        double depth = over ? r - d : r - dist;
        if (depth > best_depth) {
          best_depth = depth;
          best_tri = t;
          best_w = w;
          best_normal = (over || !(dist > 0)) ? n : Vec3(gap / dist);
        }
      }
      if (best_tri < 0 || blocked(model, i, face.element)) continue;
      const std::array<std::int64_t, 2> key{static_cast<std::int64_t>(i), static_cast<std::int64_t>(face.slot)};
      auto it = std::lower_bound(previous_pair.begin(), previous_pair.end(), key);
      const bool known = it != previous_pair.end() && *it == key;
      const auto known_at = static_cast<std::size_t>(it - previous_pair.begin());
      double offset = 0;
      if (face.uncovered) {
        // Offset of the pair: when first seen (erosion exposed the face under the sphere), the
        // part of its penetration beyond the depth the sphere had at the previous evaluation,
        // so the sphere goes on pushing the new face as hard as it pushed the old one; then
        // never more than the present depth.
        const double before = previous_depth_.size() == p.size() ? previous_depth_[i] : 0.0;
        offset = known ? std::min(previous_offset[known_at], best_depth) : std::max(0.0, best_depth - before);
      }
      best_depth -= offset;
      if (!(best_depth > 0)) {
        if (face.uncovered) record_pair(key, offset, 0.0);
        continue;
      }
      depth_[i] = std::max(depth_[i], best_depth);
      const double k = face_stiffness(*solid_, mesh, face.element);
      // The normal dashpot on the approach speed relative to the face's closest point (its
      // velocity and mass interpolated by the barycentric weights), never pulling the point in.
      // The first evaluation of a restarted run takes the pair's dashpot of the saved state:
      // it was evaluated at the half-step velocity, which the saved state no longer has.
      Vec3 face_velocity = Vec3::Zero();
      double inverse_face_mass = 0;
      for (int v = 0; v < 3; ++v) {
        const auto n = static_cast<std::size_t>(face.node[tri[best_tri][v]]);
        face_velocity += best_w[v] * mesh.node_velocity[n];
        inverse_face_mass += best_w[v] * best_w[v] / mesh.node_mass[n];
      }
      const double reduced_mass = 1.0 / (1.0 / p.mass[i] + inverse_face_mass);
      const double approach = -(p.velocity[i] - face_velocity).dot(best_normal);
      const double elastic = k * best_depth;
      const double c = 2.0 * damping_ratio_ * std::sqrt(k * reduced_mass);
      const double dashpot = restoring && known ? previous_dashpot[known_at] : std::max(-elastic, c * approach);
      record_pair(key, offset, dashpot);
      const Vec3 f = (elastic + dashpot) * best_normal;
      const Vec3 f_dashpot = dashpot * best_normal;
      force_on_point += f;
      dashpot_on_point += f_dashpot;
      for (int v = 0; v < 3; ++v)
        push_to(static_cast<std::size_t>(face.node[tri[best_tri][v]]), true, -best_w[v] * f, -best_w[v] * f_dashpot);
      if (const double share = heating_share(model, i, face.element); dashpot != 0 && share > 0) {
        PairDashpot pd{face.element, i, {}, best_w, f_dashpot, share};
        for (int v = 0; v < 3; ++v) pd.node[v] = static_cast<std::size_t>(face.node[tri[best_tri][v]]);
        pair_dashpots_.push_back(pd);
      }
      if (booked) {
        const double e = 0.5 * k * best_depth * best_depth;
        pair_energy_.push_back(e);
        ++contacts_;
        point_row[0] += k;
        point_row[1] += c;
        for (int v = 0; v < 3; ++v)
          node_rows.push_back({face.node[tri[best_tri][v]], {best_w[v] * k, best_w[v] * c}});
      }
    }
    if (booked && point_row[0] > 0) bound_point_and_its_nodes(p.mass[i]);
    if (force_on_point.squaredNorm() > 0 || dashpot_on_point.squaredNorm() > 0)
      push_to(i, false, force_on_point, dashpot_on_point);
  }
  // Sorted by (particle, face) for the next evaluation's look-up.
  std::vector<std::size_t> order(mesh.contact_pair.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return mesh.contact_pair[a] < mesh.contact_pair[b]; });
  std::vector<std::array<std::int64_t, 2>> pairs(order.size());
  std::vector<double> offsets(order.size()), dashpots(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    pairs[k] = mesh.contact_pair[order[k]];
    offsets[k] = mesh.contact_offset[order[k]];
    dashpots[k] = mesh.contact_dashpot[order[k]];
  }
  mesh.contact_pair = std::move(pairs);
  mesh.contact_offset = std::move(offsets);
  mesh.contact_dashpot = std::move(dashpots);
}

double MasspointContact::stable_dt(const Model& model) const {
  const auto& faces = surface_.faces();
  double dt = pair_dt_;
  const auto& p = model.particles;
  const auto& mesh = model.mesh;
  if (faces.empty() || face_centroid_.size() != faces.size()) return dt;  // no evaluation yet
  // Kinematic bound for the booked mass points that could reach a face within two of its
  // element's reference time steps: first those within reach of the surface's bounding box,
  // then face by face.
  double tau_max = 0;
  for (const auto& f : faces) tau_max = std::max(tau_max, mesh.reference_dt[f.element]);
  std::vector<std::size_t> moving;
  double reach_max = 0;
  for (std::size_t i : points_) {
    if (!books(i)) continue;
    const Vec3& x = p.position[i];
    const double speed = p.velocity[i].norm();
    if (!(speed > 0)) continue;
    const double reach = p.radius[i] + 2.0 * speed * tau_max + face_radius_;
    if ((x.array() + reach < mesh_lo_.array()).any() || (x.array() - reach > mesh_hi_.array()).any()) continue;
    moving.push_back(i);
    reach_max = std::max(reach_max, reach);
  }
  if (moving.empty()) return dt;
  // The centroids and radii of the last evaluation (at these positions).
  dem::NeighbourGrid grid;
  grid.build(face_centroid_, reach_max);
  for (std::size_t i : moving) {
    const Vec3& x = p.position[i];
    const double speed = p.velocity[i].norm();
    // A point in contact reaches its face (and its pairs bound the step); the others look for
    // one, and the pair it would make bounds the step before it touches: a point that entered a
    // face by more than about v / w in one step would be thrown back faster than it came.
    const bool in_contact = i < depth_.size() && depth_[i] > 0;
    bool reaches = in_contact;
    grid.for_each_near(x, [&](std::int32_t k) {
      if (in_contact) return;
      const auto face = static_cast<std::size_t>(k);
      if (blocked(model, i, faces[face].element)) return;
      const double reach = p.radius[i] + 2.0 * speed * mesh.reference_dt[faces[face].element] + face_extent_[face];
      if ((face_centroid_[face] - x).squaredNorm() > reach * reach) return;
      reaches = true;
      double m = p.mass[i];
      for (Index n : faces[face].node) m = std::min(m, mesh.node_mass[static_cast<std::size_t>(n)]);
      const double k_face = face_stiffness(*solid_, mesh, faces[face].element);
      dt = std::min(dt, contact_row_dt(m, k_face, 2.0 * damping_ratio_ * std::sqrt(k_face * m)));
    });
    if (reaches) dt = std::min(dt, 0.25 * p.radius[i] / speed);
  }
  return dt;
}

void MasspointContact::report(const Model&, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const {
  ExactSum stored;
  for (double e : pair_energy_) stored.add(e);
  terms.push_back({"masspoint_contact", stored.value(), EnergyTerm::Kind::stored, stored});
  terms.push_back({"masspoint_contact_released", released_.value(), EnergyTerm::Kind::dissipated, released_});
  terms.push_back({"masspoint_impact", impact_.value(), EnergyTerm::Kind::dissipated, impact_});
  counters.push_back({"masspoint_contacts", static_cast<double>(contacts_)});
  counters.push_back({"impact_heat", heat_.value(), heat_});
}

void MasspointContact::restore(const std::vector<EnergyTerm>& terms, const std::vector<Counter>& counters) {
  for (const auto& t : terms)
    if (t.name == "masspoint_contact_released") released_ = t.exact ? *t.exact : ExactSum(t.value);
    else if (t.name == "masspoint_impact") impact_ = t.exact ? *t.exact : ExactSum(t.value);
  for (const auto& c : counters)
    if (c.name == "impact_heat") heat_ = c.exact ? *c.exact : ExactSum(c.value);
}

}  // namespace shard::fem
