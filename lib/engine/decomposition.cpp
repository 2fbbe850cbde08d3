#include "engine/decomposition.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "core/state_columns.hpp"
#include "core/timer.hpp"
#include "dem/approach_bound.hpp"

namespace shard {

namespace {

constexpr Index none = -1;

Vec3 vec_at(const std::vector<double>& in, std::size_t k) { return {in[3 * k], in[3 * k + 1], in[3 * k + 2]}; }

// The global index and the state columns (core/state_columns.hpp) of each owned
// local item.
void pack_owned_items(const Model& local, Entity entity, const std::vector<std::size_t>& owned,
                      const std::vector<Index>& to_global, std::vector<std::int64_t>& index,
                      std::vector<double>& state) {
  index.reserve(index.size() + owned.size());
  state.reserve(state.size() + state_width(entity) * owned.size());
  for (std::size_t l : owned) {
    index.push_back(to_global[l]);
    pack_state(local, entity, l, state);
  }
}

// The inverse, into the global model.
void unpack_items(Model& global, Entity entity, const std::vector<std::int64_t>& index,
                  const std::vector<double>& state) {
  const std::size_t width = state_width(entity);
  for (std::size_t k = 0; k < index.size(); ++k)
    unpack_state(global, entity, static_cast<std::size_t>(index[k]), state.data() + width * k);
}

// to[k] = from[rows[k]]: a column of the local model from the global one.
template <class T>
void take_rows(std::vector<T>& to, const std::vector<T>& from, const std::vector<Index>& rows) {
  to.resize(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) to[k] = from[static_cast<std::size_t>(rows[k])];
}

// Calls f(particle, node) for every node a tied particle follows: a hybrid's node, the eight
// nodes of the element of a support or virtual particle (a superset of the nodes it has a
// weight on).
template <class F>
void for_each_tie(const Model& model, F f) {
  const auto& c = model.coupling;
  for (std::size_t k = 0; k < c.hybrid_particle.size(); ++k) f(c.hybrid_particle[k], c.hybrid_node[k]);
  for (const SlavedParticles* set : {&c.support, &c.virtuals})
    for (std::size_t k = 0; k < set->size(); ++k)
      for (Index a : model.mesh.hex8[static_cast<std::size_t>(set->element[k])]) f(set->particle[k], a);
}

}  // namespace

Decomposition::Decomposition(const MpiContext& mpi, Model& global, EffectFactory factory, DecompositionOptions options)
    : mpi_(mpi), global_(global), factory_(std::move(factory)), options_(options) {
  const auto& p = global_.particles;
  const auto& mesh = global_.mesh;
  const bool has_mesh = mesh.node_count() > 0;
  auto is_masspoint = [&](std::int32_t b) {
    return global_.bodies[static_cast<std::size_t>(b)].method == Method::masspoints;
  };
  const bool only_masspoints = std::all_of(p.body.begin(), p.body.end(), is_masspoint);
  coupled_ = has_mesh && (!global_.coupling.empty() || !only_masspoints || global_.bonds.size() > 0);
  debris_ = has_mesh && !coupled_;
  // FEM bodies that meet each other's faces need a spatial halo of elements; the global
  // simulation's effects say whether they do (checked against the local effects in partition()).
  if (options_.global_simulation)
    for (const auto& e : options_.global_simulation->effects()) fem_contact_ |= has_mesh && e->name() == "fem_contact";
  double h = 0;  // the largest FEM element size
  for (const auto& b : global_.bodies)
    if (b.method == Method::fem) h = std::max(h, b.spacing);
  if (global_.masspoints.size() > 0 || (coupled_ && std::any_of(p.body.begin(), p.body.end(), is_masspoint)))
    throw InputError("the MPI domain decomposition runs DEM particles, FEM meshes with debris mass points, or coupled "
                     "FEM-DEM models without mass points; this model has mass points beside DEM particles or FEM "
                     "debris (run it on one rank)");
  double r_max = 0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  if (debris_) {
    // Mass points are held by every rank. A rank evaluates the contacts of the points within
    // the window W = R + margin / 2 + s of its slab (R = r_max + 1.5 h, a point's radius plus
    // the extent of a face from its node; s = v_max L0/c0, the most a point travels in a
    // step): every point that touches a face of an owned node, and was within W at the
    // evaluation before. Its local mesh holds every element with a node within
    // H = 2 R + 2 s + margin of the slab, so that each evaluated point has all the faces it can
    // touch, and each owned point all the faces the contact's time-step criterion looks at
    // (r + 2 s + a face's radius), with no false exterior face (those lie beyond H) in reach;
    // the margin is what the nodes may move before a repartition (docs/parallel.md).
    // Node-to-face contact between FEM bodies (fem_contact) reaches as far, a node's faces
    // within a face's extent and half an element's depth of it (below 1.5 h), with v_max over
    // the nodes.
    double v_max = 0, tau_max = 0;
    for (const auto& v : p.velocity) v_max = std::max(v_max, v.norm());
    if (fem_contact_)
      for (const auto& v : mesh.node_velocity) v_max = std::max(v_max, v.norm());
    for (double tau : mesh.reference_dt) tau_max = std::max(tau_max, tau);
    margin_ = options_.margin > 0 ? options_.margin : 4.0 * h;
    const double reach = r_max + 1.5 * h, travel = v_max * tau_max;
    halo_ = p.size() > 0 || fem_contact_ ? 2.0 * reach + 2.0 * travel + margin_ : 0.0;
    window_ = reach + 0.5 * margin_ + travel;
  } else {
    // Contact acts below R_i + R_j <= 2 R_max, and its kinematic time-step bound looks at the
    // particles of the cells around each owned one, within 2 h = 8 R_max of it
    // (dem/approach_bound.hpp); between partitions two particles close at most one margin.
    margin_ = options_.margin > 0 ? options_.margin : 8.0 * r_max;
    halo_ = 2.0 * dem::ApproachBound::cell_in_radii * r_max + margin_;
  }
  if (options_.global_simulation)
    for (const auto& e : options_.global_simulation->effects()) changes_whole_model_ |= e->changes_whole_model();
  const auto& axis_particles = debris_ ? std::vector<Vec3>{} : p.position;
  axis_ = slab_axis(axis_particles, mesh.node_position);
  // A wider margin where ghosts are cheap: of 8, 16 and 32 radii the widest whose halos hold
  // at most a tenth of the items (the ghosts of a rank, on average, a tenth of its slab). A
  // migration (an all-gather and every local effect built again, the work of several steps)
  // comes about every margin / (v_max dt) steps, so a thin structure cut across its walls (the
  // satellite: 3 % ghosts at 8 radii, 7 % at 32) migrates a quarter as often, while a compact
  // block (23 % at 8 radii) keeps 8 (docs/parallel.md).
  if (!debris_ && options_.margin <= 0 && mpi_.size() > 1) {
    const double cells = 2.0 * dem::ApproachBound::cell_in_radii * r_max;
    const double items = static_cast<double>(axis_particles.size() + mesh.node_count());
    for (double radii : {16.0, 32.0})
      if (static_cast<double>(near_cuts(axis_particles, mesh.node_position, axis_, cells + radii * r_max)) <=
          0.1 * items) {
        margin_ = radii * r_max;
        halo_ = cells + margin_;
      }
  }
  // A coupled model whose FEM bodies meet each other's faces: the local mesh also holds every
  // element within that reach (as with mass points above) of the complete items' slab, and the
  // migration watches the complete nodes too.
  if (coupled_ && fem_contact_) halo_ = std::max(halo_, 2.0 * 1.5 * h + margin_);
  partition();
}

// The items within `halo` of the equal-count cuts along `axis` (the ghosts to hold and
// exchange), counted once per cut.
std::size_t Decomposition::near_cuts(const std::vector<Vec3>& particles, const std::vector<Vec3>& nodes, int axis,
                                     double halo) const {
  const auto ranks = static_cast<std::size_t>(mpi_.size());
  const std::size_t count = particles.size() + nodes.size();
  if (count == 0) return 0;
  std::vector<double> c(count);
  for (std::size_t k = 0; k < particles.size(); ++k) c[k] = particles[k][axis];
  for (std::size_t k = 0; k < nodes.size(); ++k) c[particles.size() + k] = nodes[k][axis];
  std::sort(c.begin(), c.end());
  std::size_t near = 0;
  for (std::size_t r = 1; r < ranks; ++r) {
    const double cut = c[r * count / ranks];
    near += static_cast<std::size_t>(std::upper_bound(c.begin(), c.end(), cut + halo) -
                                     std::lower_bound(c.begin(), c.end(), cut - halo));
  }
  return near;
}

// The axis of the slabs: the one whose equal-count cuts have the fewest items within the halo
// of a cut, ties to the longest extent. For a uniform block that is its longest axis; a model
// with a thin dense layer (a DEM layer on an FEM block, a plate) is cut across the layer rather
// than through it. (A mesh alone has no spatial halo: then the nodes on the cut planes rank the
// axes.)
int Decomposition::slab_axis(const std::vector<Vec3>& particles, const std::vector<Vec3>& nodes) const {
  if (particles.size() + nodes.size() == 0) return 0;
  int best = 0;
  std::size_t best_ghosts = 0;
  double best_extent = 0;
  for (int axis = 0; axis < 3; ++axis) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const auto* set : {&particles, &nodes})
      for (const auto& x : *set) {
        lo = std::min(lo, x[axis]);
        hi = std::max(hi, x[axis]);
      }
    const double extent = hi - lo;
    const std::size_t ghosts = near_cuts(particles, nodes, axis, halo_);
    if (axis == 0 || ghosts < best_ghosts || (ghosts == best_ghosts && extent > best_extent)) {
      best = axis;
      best_ghosts = ghosts;
      best_extent = extent;
    }
  }
  return best;
}

void Decomposition::partition() {
  const auto& gp = global_.particles;
  const auto& gm = global_.mesh;
  const std::size_t n = gp.size(), nodes = gm.node_count();
  const auto ranks = static_cast<std::size_t>(mpi_.size());
  const int me = mpi_.rank();
  const auto& gb = global_.bonds;

  // Slabs of equal count along the axis: of the nodes of a mesh with mass points, of the
  // particles of a DEM model, of particles and nodes together in a coupled one (ties broken
  // by index, particles first, so every rank computes the same cut from the same global
  // state). cut_[r] is where slab r begins.
  std::vector<double> coordinate;
  if (!debris_)
    for (const auto& x : gp.position) coordinate.push_back(x[axis_]);
  const std::size_t first_node = coordinate.size();
  for (const auto& x : gm.node_position) coordinate.push_back(x[axis_]);
  std::vector<std::size_t> order(coordinate.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return coordinate[a] < coordinate[b] || (coordinate[a] == coordinate[b] && a < b);
  });
  owner_.assign(n, 0);
  node_owner_.assign(nodes, 0);
  cut_.assign(ranks, std::numeric_limits<double>::infinity());
  if (ranks > 0) cut_[0] = -std::numeric_limits<double>::infinity();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t k = 0; k < order.size(); ++k) {
    auto r = static_cast<int>(k * ranks / order.size());
    const std::size_t item = order[k];
    (item < first_node ? owner_[item] : node_owner_[item - first_node]) = r;
    const double c = coordinate[item];
    if (r > 0 && cut_[static_cast<std::size_t>(r)] == std::numeric_limits<double>::infinity())
      cut_[static_cast<std::size_t>(r)] = c;
    if (r == me) {
      lo = std::min(lo, c);
      hi = std::max(hi, c);
    }
  }
  slab_lo_ = lo;
  slab_hi_ = hi;
  if (debris_) assign_points(gp.position);

  // The particles and nodes whose forces must be complete here: the owned ones and, in a
  // coupled model, the nodes an owned tied particle follows and every particle tied to those
  // nodes (docs/parallel.md, "Coupled models").
  std::vector<std::uint8_t> complete(n, 0), complete_node(nodes, 0);
  for (std::size_t i = 0; i < n; ++i) complete[i] = owner_[i] == me ? 1 : 0;
  for (std::size_t a = 0; a < nodes; ++a) complete_node[a] = node_owner_[a] == me ? 1 : 0;
  if (coupled_) {
    for_each_tie(global_, [&](Index i, Index a) {
      if (owner_[static_cast<std::size_t>(i)] == me) complete_node[static_cast<std::size_t>(a)] = 1;
    });
    for_each_tie(global_, [&](Index i, Index a) {
      if (complete_node[static_cast<std::size_t>(a)]) complete[static_cast<std::size_t>(i)] = 1;
    });
  }
  // Contact partners: every particle within the halo of the complete ones' range on the axis.
  double reach_lo = std::numeric_limits<double>::infinity(), reach_hi = -reach_lo;
  for (std::size_t i = 0; i < n; ++i)
    if (complete[i]) {
      reach_lo = std::min(reach_lo, gp.position[i][axis_]);
      reach_hi = std::max(reach_hi, gp.position[i][axis_]);
    }

  // Local set: complete, bond partners of complete, everything within the halo, the smallest
  // and the largest particle (the contact's time-step bound and cells are global).
  std::vector<std::uint8_t> local(n, 0);
  std::size_t smallest = 0, largest = 0;
  for (std::size_t i = 0; i < n; ++i) {
    double c = gp.position[i][axis_];
    if (debris_ || complete[i] || (c >= reach_lo - halo_ && c <= reach_hi + halo_)) local[i] = 1;
    if (gp.radius[i] < gp.radius[smallest]) smallest = i;
    if (gp.radius[i] > gp.radius[largest]) largest = i;
  }
  if (n > 0) local[smallest] = local[largest] = 1;
  for (std::size_t b = 0; b < gb.size(); ++b) {
    auto i = static_cast<std::size_t>(gb.i[b]), j = static_cast<std::size_t>(gb.j[b]);
    if (complete[i] || complete[j]) local[i] = local[j] = 1;
  }
  // The bond partners of those (a second ring), so that every particle that acts on an
  // owned one has all its bonds: contact derives a particle's stiffness from its bonds when
  // the body has no calibration.
  for (std::size_t b = 0; b < gb.size(); ++b) {
    auto i = static_cast<std::size_t>(gb.i[b]), j = static_cast<std::size_t>(gb.j[b]);
    if (local[i] == 1 && !local[j]) local[j] = 2;
    if (local[j] == 1 && !local[i]) local[i] = 2;
  }
  // Every bond between local particles, ghost pairs included: contact must see a bonded
  // pair of ghosts as bonded, or its stiffness enters the ghost's time-step bound.
  std::vector<std::size_t> local_bonds;
  for (std::size_t b = 0; b < gb.size(); ++b)
    if (local[static_cast<std::size_t>(gb.i[b])] && local[static_cast<std::size_t>(gb.j[b])]) local_bonds.push_back(b);
  std::vector<Index> global_to_local(n, none);
  local_to_global_.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (local[i]) {
      global_to_local[i] = static_cast<Index>(local_to_global_.size());
      local_to_global_.push_back(static_cast<Index>(i));
    }

  // The local model: shared tables copied, particles and bonds in global order.
  auto model = std::make_unique<Model>();
  model->scene_name = global_.scene_name;
  model->run = global_.run;
  model->materials = global_.materials;
  model->bodies = global_.bodies;
  model->time = global_.time;
  model->step = global_.step;
  auto& lp = model->particles;
  const auto& rows = local_to_global_;
  lp.resize(rows.size());
  take_rows(lp.id, gp.id, rows);
  take_rows(lp.position, gp.position, rows);
  take_rows(lp.velocity, gp.velocity, rows);
  take_rows(lp.radius, gp.radius, rows);
  take_rows(lp.mass, gp.mass, rows);
  take_rows(lp.volume, gp.volume, rows);
  take_rows(lp.material, gp.material, rows);
  take_rows(lp.body, gp.body, rows);
  mark_owned(local_to_global_, owner_, owned_, owned_flag_);
  auto& lb = model->bonds;
  lb.resize(local_bonds.size());
  bond_to_global_.assign(local_bonds.begin(), local_bonds.end());
  for (std::size_t k = 0; k < local_bonds.size(); ++k) {
    std::size_t b = local_bonds[k];
    lb.i[k] = global_to_local[static_cast<std::size_t>(gb.i[b])];
    lb.j[k] = global_to_local[static_cast<std::size_t>(gb.j[b])];
    lb.rest_length[k] = gb.rest_length[b];
    lb.stiffness[k] = gb.stiffness[b];
    lb.broken[k] = gb.broken[b];
  }
  const std::vector<Index> node_to_local = partition_mesh(*model, complete_node, global_to_local);
  // Prescribed velocities on owned particles and nodes only, so that the boundary work is
  // summed once.
  for (const auto& bc : global_.boundary) {
    BoundaryCondition local_bc = bc;
    local_bc.particles.clear();
    local_bc.nodes.clear();
    for (Index g : bc.particles)
      if (owner_[static_cast<std::size_t>(g)] == me) local_bc.particles.push_back(global_to_local[static_cast<std::size_t>(g)]);
    for (Index g : bc.nodes)
      if (node_owner_[static_cast<std::size_t>(g)] == me) local_bc.nodes.push_back(node_to_local[static_cast<std::size_t>(g)]);
    model->boundary.push_back(std::move(local_bc));
  }

  // Halo plan: ask each owner for the ghosts it owns; the answers are the send lists.
  std::vector<std::vector<std::int64_t>> request(ranks);
  receive_.assign(ranks, {});
  for (std::size_t l = 0; l < local_to_global_.size(); ++l) {
    auto g = static_cast<std::size_t>(local_to_global_[l]);
    auto r = static_cast<std::size_t>(owner_[g]);
    if (owner_[g] == me || debris_) continue;  // mass points: plan_points()
    request[r].push_back(static_cast<std::int64_t>(g));
    receive_[r].push_back(l);
  }
  // Nodes in the same requests, after the particles, as global index n + node.
  receive_nodes_.assign(ranks, {});
  for (std::size_t l = 0; l < node_to_global_.size(); ++l) {
    auto g = static_cast<std::size_t>(node_to_global_[l]);
    if (node_owner_[g] == me) continue;
    auto r = static_cast<std::size_t>(node_owner_[g]);
    request[r].push_back(static_cast<std::int64_t>(n + g));
    receive_nodes_[r].push_back(l);
  }
  auto wanted = mpi_.exchange(request);
  send_.assign(ranks, {});
  send_nodes_.assign(ranks, {});
  for (std::size_t r = 0; r < ranks; ++r)
    for (std::int64_t g : wanted[r]) {
      auto k = static_cast<std::size_t>(g);
      if (k < n)
        send_[r].push_back(static_cast<std::size_t>(global_to_local[k]));
      else
        send_nodes_[r].push_back(static_cast<std::size_t>(node_to_local[k - n]));
    }

  // Effects of the local model; this rank's partial sums of the accumulated energies and of
  // the boundary work carry over (exactly: the sums over ranks do not depend on which rank
  // booked a term).
  std::vector<EnergyTerm> terms;
  std::vector<Counter> counters;
  ExactSum boundary_work;
  if (sim_) {
    Ledger l = sim_->ledger();
    terms = l.terms;
    counters = l.counters;
    boundary_work = sim_->boundary_work_sum();
    past_timings_ = local_timings();
  }
  // The local model object stays the same across partitions (callers hold references).
  sim_.reset();
  if (local_)
    *local_ = std::move(*model);
  else
    local_ = std::move(model);
  Stopwatch effects_clock;
  sim_ = std::make_unique<Simulation>(*local_, factory_(*local_));
  if (debris_) plan_points();
  sim_->set_halo_exchange([this] { exchange_halo(); });
  for (const auto& e : sim_->effects())
    if (e->changes_whole_model() && !changes_whole_model_)
      throw RuntimeFailure("effect '" + std::string(e->name()) + "' changes the whole model: the decomposition needs "
                           "the global model's simulation (DecompositionOptions::global_simulation)");
  for (const auto& e : sim_->effects())
    if (e->name() == "fem_contact" && !fem_contact_)
      throw RuntimeFailure(
          "effect 'fem_contact' needs a halo of elements around each slab: the decomposition needs the "
          "global model's simulation (DecompositionOptions::global_simulation)");
  if (changes_whole_model_) sim_->defer_whole_model_changes();
  if (!debris_) {
    evaluated_flag_.assign(local_to_global_.size(), 0);
    for (std::size_t l = 0; l < local_to_global_.size(); ++l)
      evaluated_flag_[l] = complete[static_cast<std::size_t>(local_to_global_[l])];
  }
  sim_->set_ledger_scope({&owned_flag_, &owned_node_flag_, &owned_element_flag_, &evaluated_flag_});
  for (const auto& e : sim_->effects()) e->restore(terms, counters);
  sim_->set_boundary_work(boundary_work);
  // Effects whose time-step bound follows the last force evaluation see the current state;
  // the forces of the owned particles are then those of the step that produced it (velocity
  // dependent forces were evaluated at the half-step velocity, which the state no longer has).
  sim_->compute_forces();
  partition_effects_seconds_ += effects_clock.seconds();
  if (partitions_ > 0 || (options_.forces_current && gp.force.size() == n))
    for (std::size_t l : owned_) local_->particles.force[l] = gp.force[static_cast<std::size_t>(local_to_global_[l])];
  if (partitions_ > 0 || (options_.forces_current && gm.node_force.size() == nodes))
    for (std::size_t l : owned_nodes_) local_->mesh.node_force[l] = gm.node_force[static_cast<std::size_t>(node_to_global_[l])];
  // What the migration watches: the particles whose contact partners must be local (the
  // complete ones), or the owned nodes of a mesh with mass points (a mesh alone has no
  // spatial halo to leave).
  partition_position_.clear();
  watched_.clear();
  watched_nodes_.clear();
  if (!debris_) {
    for (std::size_t l = 0; l < local_to_global_.size(); ++l)
      if (complete[static_cast<std::size_t>(local_to_global_[l])]) watched_.push_back(l);
    for (std::size_t l : watched_) partition_position_.push_back(local_->particles.position[l][axis_]);
    if (fem_contact_)
      for (std::size_t l = 0; l < node_to_global_.size(); ++l)
        if (complete_node[static_cast<std::size_t>(node_to_global_[l])]) {
          watched_nodes_.push_back(l);
          partition_position_.push_back(local_->mesh.node_position[l][axis_]);
        }
  } else if (halo_ > 0) {
    for (std::size_t l : owned_nodes_) partition_position_.push_back(local_->mesh.node_position[l][axis_]);
  }
  ++partitions_;
}

// The local items (local index -> global) that this rank owns: their local indices and flags.
void Decomposition::mark_owned(const std::vector<Index>& to_global, const std::vector<int>& owner,
                               std::vector<std::size_t>& owned, std::vector<std::uint8_t>& flag) const {
  owned.clear();
  flag.assign(to_global.size(), 0);
  for (std::size_t l = 0; l < to_global.size(); ++l)
    if (owner[static_cast<std::size_t>(to_global[l])] == mpi_.rank()) {
      owned.push_back(l);
      flag[l] = 1;
    }
}

// Mass points belong to the slab that holds them (cut_), decided afresh before every step
// from the positions every rank holds alike.
void Decomposition::assign_points(const std::vector<Vec3>& position) {
  for (std::size_t i = 0; i < position.size(); ++i)
    owner_[i] = static_cast<int>(std::upper_bound(cut_.begin(), cut_.end(), position[i][axis_]) - cut_.begin()) - 1;
}

// Every rank holds every mass point; an owner sends its points' states to all other ranks.
void Decomposition::plan_points() {
  const auto ranks = static_cast<std::size_t>(mpi_.size());
  const int me = mpi_.rank();
  mark_owned(local_to_global_, owner_, owned_, owned_flag_);
  const auto& x = local_->particles.position;
  evaluated_flag_.assign(x.size(), 0);
  for (std::size_t l = 0; l < x.size(); ++l) {
    const double c = x[l][axis_];
    evaluated_flag_[l] = owned_flag_[l] || (c >= slab_lo_ - window_ && c <= slab_hi_ + window_) ? 1 : 0;
  }
  send_.assign(ranks, {});
  receive_.assign(ranks, {});
  for (std::size_t l = 0; l < local_to_global_.size(); ++l) {
    const int r = owner_[static_cast<std::size_t>(local_to_global_[l])];
    if (r != me) {
      receive_[static_cast<std::size_t>(r)].push_back(l);
      continue;
    }
    for (std::size_t s = 0; s < ranks; ++s)
      if (static_cast<int>(s) != me) send_[s].push_back(l);
  }
}

// The mesh part of the local model: the complete nodes (owned, and in a coupled model those
// an owned tied particle follows), every element that holds one (so such a node receives all
// its element forces) with all their nodes, in global order; in a coupled model also the
// element or node of every local tied particle's tie. Every local element is computed from
// nodes that carry their owners' states, so its stress, erosion and time step are the serial
// ones; the forces on other ghost nodes are incomplete and replaced by the halo exchange. An
// element is booked by the owner of its first node.
std::vector<Index> Decomposition::partition_mesh(Model& model, const std::vector<std::uint8_t>& complete_node,
                                                 const std::vector<Index>& particle_to_local) {
  const auto& gm = global_.mesh;
  const int me = mpi_.rank();
  std::vector<std::uint8_t> local(gm.node_count(), 0), wanted(gm.element_count(), 0);
  // With mass points also every element with a node within the contact halo of the slab.
  auto near_slab = [&](Index a) {
    const double c = gm.node_position[static_cast<std::size_t>(a)][axis_];
    return (debris_ || fem_contact_) && halo_ > 0 && c >= slab_lo_ - halo_ && c <= slab_hi_ + halo_;
  };
  for (std::size_t e = 0; e < gm.element_count(); ++e) {
    const auto& h = gm.hex8[e];
    wanted[e] = std::any_of(h.begin(), h.end(), [&](Index a) { return complete_node[static_cast<std::size_t>(a)] || near_slab(a); });
  }
  const auto& gc = global_.coupling;
  auto is_local = [&](Index i) { return particle_to_local[static_cast<std::size_t>(i)] != none; };
  for (std::size_t k = 0; k < gc.hybrid_particle.size(); ++k)
    if (is_local(gc.hybrid_particle[k])) local[static_cast<std::size_t>(gc.hybrid_node[k])] = 1;
  for (const SlavedParticles* set : {&gc.support, &gc.virtuals})
    for (std::size_t k = 0; k < set->size(); ++k)
      if (is_local(set->particle[k])) wanted[static_cast<std::size_t>(set->element[k])] = 1;
  std::vector<std::size_t> elements;
  for (std::size_t e = 0; e < gm.element_count(); ++e)
    if (wanted[e]) {
      elements.push_back(e);
      for (Index a : gm.hex8[e]) local[static_cast<std::size_t>(a)] = 1;
    }
  for (std::size_t a = 0; a < gm.node_count(); ++a)
    if (complete_node[a]) local[a] = 1;
  std::vector<Index> node_to_local(gm.node_count(), none);
  node_to_global_.clear();
  for (std::size_t a = 0; a < gm.node_count(); ++a)
    if (local[a]) {
      node_to_local[a] = static_cast<Index>(node_to_global_.size());
      node_to_global_.push_back(static_cast<Index>(a));
    }
  auto& lm = model.mesh;
  lm.resize_nodes(node_to_global_.size());
  take_rows(lm.node_id, gm.node_id, node_to_global_);
  take_rows(lm.node_position, gm.node_position, node_to_global_);
  take_rows(lm.node_velocity, gm.node_velocity, node_to_global_);
  take_rows(lm.node_mass, gm.node_mass, node_to_global_);
  mark_owned(node_to_global_, node_owner_, owned_nodes_, owned_node_flag_);
  lm.resize_elements(elements.size());
  element_to_global_.assign(elements.begin(), elements.end());
  const auto& rows = element_to_global_;
  take_rows(lm.element_material, gm.element_material, rows);
  take_rows(lm.element_body, gm.element_body, rows);
  take_rows(lm.eroded, gm.eroded, rows);
  take_rows(lm.plastic_strain, gm.plastic_strain, rows);
  take_rows(lm.damage, gm.damage, rows);
  take_rows(lm.stress, gm.stress, rows);
  take_rows(lm.internal_energy, gm.internal_energy, rows);
  if (gm.reference_volume.size() == gm.element_count() && gm.reference_dt.size() == gm.element_count()) {
    take_rows(lm.reference_volume, gm.reference_volume, rows);
    take_rows(lm.reference_dt, gm.reference_dt, rows);
  }
  if (gm.hourglass_force.size() == gm.element_count()) {
    take_rows(lm.hourglass_force, gm.hourglass_force, rows);
    take_rows(lm.hourglass_energy, gm.hourglass_energy, rows);
  }
  owned_element_flag_.assign(elements.size(), 0);
  for (std::size_t k = 0; k < elements.size(); ++k) {
    const auto& h = gm.hex8[elements[k]];
    for (int c = 0; c < 8; ++c) lm.hex8[k][c] = node_to_local[static_cast<std::size_t>(h[c])];
    owned_element_flag_[k] = node_owner_[static_cast<std::size_t>(h[0])] == me ? 1 : 0;
  }
  lm.stable_dt = gm.stable_dt;
  // Mass-point pairs on uncovered faces of local elements (the points keep their indices:
  // every rank holds all of them).
  std::vector<Index> element_to_local(gm.element_count(), none);
  for (std::size_t k = 0; k < elements.size(); ++k) element_to_local[elements[k]] = static_cast<Index>(k);
  lm.contact_pair.clear();
  lm.contact_offset.clear();
  lm.contact_dashpot.clear();
  const bool dashpots = gm.contact_dashpot.size() == gm.contact_pair.size();
  for (std::size_t k = 0; k < gm.contact_pair.size(); ++k) {
    const auto [point, slot] = gm.contact_pair[k];
    const Index e = element_to_local[static_cast<std::size_t>(slot / 6)];
    if (e == none) continue;
    lm.contact_pair.push_back({point, e * 6 + slot % 6});
    lm.contact_offset.push_back(gm.contact_offset[k]);
    if (dashpots) lm.contact_dashpot.push_back(gm.contact_dashpot[k]);
  }
  // The node pairs of local nodes and elements (sorted: local order is global order).
  lm.node_contact_pair.clear();
  lm.node_contact_offset.clear();
  for (std::size_t k = 0; k < gm.node_contact_pair.size(); ++k) {
    const auto [node, slot] = gm.node_contact_pair[k];
    const Index n = node_to_local[static_cast<std::size_t>(node)];
    const Index e = element_to_local[static_cast<std::size_t>(slot / 6)];
    if (n == none || e == none) continue;
    lm.node_contact_pair.push_back({n, e * 6 + slot % 6});
    lm.node_contact_offset.push_back(gm.node_contact_offset[k]);
  }
  // The ties of the local particles, in global order (the coupling sums a node's terms in
  // that order); their elements and nodes are local (above).
  auto& lc = model.coupling;
  lc.interfaces = gc.interfaces;
  lc.revision = gc.revision;
  auto to_local = [](const std::vector<Index>& map, Index g) { return map[static_cast<std::size_t>(g)]; };
  for (std::size_t k = 0; k < gc.hybrid_particle.size(); ++k) {
    if (!is_local(gc.hybrid_particle[k])) continue;
    lc.hybrid_particle.push_back(to_local(particle_to_local, gc.hybrid_particle[k]));
    lc.hybrid_node.push_back(to_local(node_to_local, gc.hybrid_node[k]));
    lc.hybrid_interface.push_back(gc.hybrid_interface[k]);
  }
  for (auto [from, to] : {std::pair{&gc.support, &lc.support}, std::pair{&gc.virtuals, &lc.virtuals}})
    for (std::size_t k = 0; k < from->size(); ++k) {
      if (!is_local(from->particle[k])) continue;
      to->particle.push_back(to_local(particle_to_local, from->particle[k]));
      to->element.push_back(to_local(element_to_local, from->element[k]));
      to->xi.push_back(from->xi[k]);
      to->interface.push_back(from->interface[k]);
    }
  if (gc.node_reference.size() == gm.node_count()) take_rows(lc.node_reference, gc.node_reference, node_to_global_);
  if (gc.converted.size() == gm.element_count()) take_rows(lc.converted, gc.converted, element_to_global_);
  return node_to_local;
}

// The plan fixes who sends how many ghosts to whom until the next partition, so the states
// go point to point into buffers of known size (receives posted first), neighbours only.
void Decomposition::exchange_halo() {
  const auto ranks = static_cast<std::size_t>(mpi_.size());
  if (ranks == 1) return;
  ScopedTimer timer(halo_seconds_);
  auto& lp = local_->particles;
  auto& lm = local_->mesh;
  send_buffer_.resize(ranks);
  receive_buffer_.resize(ranks);
  auto pack = [](double*& o, const Vec3& x, const Vec3& v) {
    *o++ = x[0], *o++ = x[1], *o++ = x[2], *o++ = v[0], *o++ = v[1], *o++ = v[2];
  };
  for (std::size_t r = 0; r < ranks; ++r) {
    auto& out = send_buffer_[r];
    out.resize(6 * (send_[r].size() + send_nodes_[r].size()));
    double* o = out.data();
    for (std::size_t l : send_[r]) pack(o, lp.position[l], lp.velocity[l]);
    for (std::size_t l : send_nodes_[r]) pack(o, lm.node_position[l], lm.node_velocity[l]);
    receive_buffer_[r].resize(6 * (receive_[r].size() + receive_nodes_[r].size()));
  }
  mpi_.exchange_known(send_buffer_, receive_buffer_);
  for (std::size_t r = 0; r < ranks; ++r) {
    const auto& in = receive_buffer_[r];
    std::size_t k = 0;
    for (std::size_t l : receive_[r]) {
      lp.position[l] = vec_at(in, k++);
      lp.velocity[l] = vec_at(in, k++);
    }
    for (std::size_t l : receive_nodes_[r]) {
      lm.node_position[l] = vec_at(in, k++);
      lm.node_velocity[l] = vec_at(in, k++);
    }
  }
}

// Along the slab axis: every set a rank holds (slab, halo, contact window) is a range of the
// axis coordinate over the whole cross-section, so motion across the axis leaves every
// partner where the partition put it.
std::array<double, 2> Decomposition::largest_displacements() const {
  double up = 0, down = 0;
  auto add = [&](const Vec3& x, std::size_t k) {
    const double d = x[axis_] - partition_position_[k];
    up = std::max(up, d);
    down = std::max(down, -d);
  };
  if (!debris_) {
    for (std::size_t k = 0; k < watched_.size(); ++k) add(local_->particles.position[watched_[k]], k);
    for (std::size_t k = 0; k < watched_nodes_.size(); ++k)
      add(local_->mesh.node_position[watched_nodes_[k]], watched_.size() + k);
    return {up, down};
  }
  if (partition_position_.empty()) return {up, down};
  // Nodes of live elements only: a node that erosion left without elements flies off and
  // touches nothing.
  const auto& lm = local_->mesh;
  std::vector<std::uint8_t> live(lm.node_count(), 0);
  for (std::size_t e = 0; e < lm.element_count(); ++e)
    if (!lm.eroded[e])
      for (Index a : lm.hex8[e]) live[static_cast<std::size_t>(a)] = 1;
  for (std::size_t k = 0; k < owned_nodes_.size(); ++k)
    if (live[owned_nodes_[k]]) add(lm.node_position[owned_nodes_[k]], k);
  return {up, down};
}

// A rank's particles that lie beyond its halo on the side of higher coordinates belong to
// the ranks of higher slabs, and the other way round; so two particles of ranks s < r can
// have closed by at most up_s + down_r, the displacements toward each other. Particles
// migrate when some pair of ranks may have closed one margin: a particle that flies away from
// every other rank's slab (ejecta on the outer side of an end slab) or along the slab's
// faces never forces one. With mass points, the faces a point may touch stay local while no
// node has moved half the margin either way.
bool Decomposition::past_margin(const std::vector<double>& up_down) const {
  const std::size_t ranks = up_down.size() / 2;
  if (debris_) return *std::max_element(up_down.begin(), up_down.end()) > 0.5 * margin_;
  double up_below = 0;  // largest up_s over the ranks s below r
  for (std::size_t r = 1; r < ranks; ++r) {
    up_below = std::max(up_below, up_down[2 * (r - 1)]);
    if (up_below + up_down[2 * r + 1] > margin_) return true;
  }
  return false;
}

bool Decomposition::needs_migration() const {
  if (migration_known_at_ == local_->step) return migrate_next_;
  const auto [up, down] = largest_displacements();
  return past_margin(mpi_.all_gather(std::vector<double>{up, down}));
}

Decomposition::Snapshot Decomposition::pack_owned() const {
  const auto& lm = local_->mesh;
  Snapshot mine;
  pack_owned_items(*local_, Entity::particle, owned_, local_to_global_, mine.index, mine.state);
  for (std::size_t b = 0; b < local_->bonds.size(); ++b)
    if (local_->bonds.broken[b]) mine.broken.push_back(static_cast<std::int64_t>(bond_to_global_[b]));
  pack_owned_items(*local_, Entity::node, owned_nodes_, node_to_global_, mine.node_index, mine.node_state);
  std::vector<std::size_t> owned_elements;
  for (std::size_t k = 0; k < element_to_global_.size(); ++k)
    if (owned_element_flag_[k]) owned_elements.push_back(k);
  pack_owned_items(*local_, Entity::element, owned_elements, element_to_global_, mine.element_index,
                   mine.element_state);
  for (std::size_t k = 0; k < lm.contact_pair.size(); ++k) {
    const auto [point, slot] = lm.contact_pair[k];
    if (!owned_flag_[static_cast<std::size_t>(point)]) continue;
    mine.pair.push_back(local_to_global_[static_cast<std::size_t>(point)]);
    mine.pair.push_back(element_to_global_[static_cast<std::size_t>(slot / 6)] * 6 + slot % 6);
    mine.pair_offset.push_back(lm.contact_offset[k]);
    mine.pair_dashpot.push_back(k < lm.contact_dashpot.size() ? lm.contact_dashpot[k] : 0.0);
  }
  for (std::size_t k = 0; k < lm.node_contact_pair.size(); ++k) {
    const auto [node, slot] = lm.node_contact_pair[k];
    if (!owned_node_flag_[static_cast<std::size_t>(node)]) continue;
    mine.node_pair.push_back(node_to_global_[static_cast<std::size_t>(node)]);
    mine.node_pair.push_back(element_to_global_[static_cast<std::size_t>(slot / 6)] * 6 + slot % 6);
    mine.node_pair_offset.push_back(lm.node_contact_offset[k]);
  }
  mine.stable_dt = lm.stable_dt;
  return mine;
}

void Decomposition::unpack_into_global(const Snapshot& all) {
  auto& gp = global_.particles;
  gp.force.resize(gp.size(), Vec3::Zero());
  unpack_items(global_, Entity::particle, all.index, all.state);
  // Every bond is local on the rank that owns its first particle, so the ranks' lists hold
  // every broken bond: the flags are replaced, not merged (the snapshot may be older than the
  // global copy, as the last good state of a failed run is).
  std::fill(global_.bonds.broken.begin(), global_.bonds.broken.end(), std::uint8_t{0});
  for (std::int64_t b : all.broken) global_.bonds.broken[static_cast<std::size_t>(b)] = 1;
  auto& gm = global_.mesh;
  gm.node_force.resize(gm.node_count(), Vec3::Zero());
  unpack_items(global_, Entity::node, all.node_index, all.node_state);
  unpack_items(global_, Entity::element, all.element_index, all.element_state);
  gm.stable_dt = all.stable_dt;
  // The pairs of every point come from its owner; sorted by (point, face) as the effect keeps them.
  std::vector<std::size_t> order(all.pair_offset.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&](std::size_t k) { return std::array<std::int64_t, 2>{all.pair[2 * k], all.pair[2 * k + 1]}; };
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  gm.contact_pair.clear();
  gm.contact_offset.clear();
  gm.contact_dashpot.clear();
  for (std::size_t k : order) {
    gm.contact_pair.push_back(key(k));
    gm.contact_offset.push_back(all.pair_offset[k]);
    gm.contact_dashpot.push_back(all.pair_dashpot[k]);
  }
  gm.node_contact_pair.clear();
  gm.node_contact_offset.clear();
  for (std::size_t k = 0; k < all.node_pair_offset.size(); ++k) {
    gm.node_contact_pair.push_back({all.node_pair[2 * k], all.node_pair[2 * k + 1]});
    gm.node_contact_offset.push_back(all.node_pair_offset[k]);
  }
  gm.sort_node_contact_pairs();
  global_.time = local_->time;
  global_.step = local_->step;
}

// Every rank's snapshot on every rank (all) or on root (gather).
Decomposition::Snapshot Decomposition::collect(const Snapshot& mine, bool all) const {
  auto join = [&](const auto& v) { return all ? mpi_.all_gather(v) : mpi_.gather(v); };
  Snapshot out{join(mine.index),       join(mine.state),         join(mine.broken),        join(mine.node_index),
               join(mine.node_state),  join(mine.element_index), join(mine.element_state), join(mine.pair),
               join(mine.pair_offset), join(mine.pair_dashpot),  join(mine.node_pair),     join(mine.node_pair_offset)};
  // The solid's stable step is the smallest of the ranks' (each holds true element steps).
  out.stable_dt = mpi_.min(mine.stable_dt);
  return out;
}

void Decomposition::migrate() {
  ScopedTimer timer(partition_seconds_);
  {
    ScopedTimer gather_timer(migration_gather_seconds_);
    unpack_into_global(collect(pack_owned(), true));
  }
  partition();
}

// One collective per step: the ranks' stable steps (the minimum is the step) and largest
// displacements since the partition, which decide the migration before the coming step.
double Decomposition::stable_dt() const {
  if (held_stable_dt_ > 0) {  // the step after a whole-model change, as Simulation::stable_dt
    bound_code_ = -1;
    migrate_next_ = false;
    migration_known_at_ = local_->step;
    return held_stable_dt_;
  }
  const double mine = sim_->stable_dt();
  const auto [up, down] = largest_displacements();
  const auto gathered = mpi_.all_gather(std::vector<double>{mine, up, down});
  double stable = std::numeric_limits<double>::infinity();
  std::vector<double> up_down;
  for (std::size_t r = 0; r < gathered.size(); r += 3) {
    stable = std::min(stable, gathered[r]);
    up_down.insert(up_down.end(), {gathered[r + 1], gathered[r + 2]});
  }
  migrate_next_ = past_margin(up_down);
  migration_known_at_ = local_->step;
  // What set the step: the lowest code among the ranks whose own bound is the step.
  const double code = mine == stable && sim_->bound_code() >= 0 ? sim_->bound_code() : 1e9;
  const double lowest = mpi_.min(std::vector<double>{code})[0];
  bound_code_ = lowest < 1e9 ? static_cast<int>(lowest) : -1;
  return stable;
}

double Decomposition::choose_dt() const { return choose_time_step(global_.run, stable_dt()); }

void Decomposition::compute_forces() { sim_->compute_forces(); }

void Decomposition::apply_prescribed_velocities() {
  sim_->apply_prescribed_velocities();
  exchange_halo();
}

void Decomposition::step(double dt) {
  held_stable_dt_ = 0;
  if (needs_migration()) migrate();
  if (debris_ && local_->particles.size() > 0) {
    assign_points(local_->particles.position);
    plan_points();
  }
  sim_->step(dt);
  if (changes_whole_model_ && mpi_.max(sim_->whole_model_change_due() ? 1 : 0) > 0) change_whole_model(dt);
}

// A change due on any rank is made on the whole model: every rank gathers all owned states
// into its global model, whose own effects (those of the serial simulation of it) make the
// change from the serial state, bit for bit as a serial run does, and the slabs are cut
// again. The next step takes the stable step found before the change, as in Simulation::step.
void Decomposition::change_whole_model(double dt) {
  const double before = stable_dt();
  ScopedTimer timer(partition_seconds_);
  {
    ScopedTimer gather_timer(migration_gather_seconds_);
    unpack_into_global(collect(pack_owned(), true));
  }
  options_.global_simulation->change_whole_model(dt);
  partition();
  held_stable_dt_ = before;
  ++whole_model_changes_;
}

void Decomposition::gather() { gather(pack_owned()); }

void Decomposition::gather(const Snapshot& mine) {
  Snapshot all = collect(mine, false);
  if (mpi_.is_root()) unpack_into_global(all);
}

Ledger Decomposition::ledger() const {
  Ledger l = sim_->ledger();
  // The terms of whole-model changes are those of the global model's effects, which made
  // them: the same on every rank, so root contributes them and the others zero.
  if (changes_whole_model_) {
    std::vector<EnergyTerm> terms;
    std::vector<Counter> counters;
    for (const auto& e : options_.global_simulation->effects())
      if (e->changes_whole_model()) e->report(global_, terms, counters);
    const bool root = mpi_.is_root();
    for (auto& t : l.terms)
      for (const auto& g : terms)
        if (t.name == g.name) t = root ? g : EnergyTerm(g.name, 0.0, g.kind, ExactSum());
    for (auto& c : l.counters)
      for (const auto& g : counters)
        if (c.name == g.name) c = root ? g : Counter{g.name, 0.0, g.exact ? std::optional<ExactSum>(ExactSum()) : std::nullopt};
  }
  // One reduction: the words of every exact sum, then the counters (integers).
  std::vector<std::int64_t> words;
  auto put = [&words](const ExactSum& s) {
    auto w = s.words();
    words.insert(words.end(), w.begin(), w.end());
  };
  put(l.kinetic_sum);
  for (const auto& m : l.momentum_sum) put(m);
  for (const auto& t : l.terms) {
    if (!t.exact) throw RuntimeFailure("ledger term '" + t.name + "' has no exact sum to add over ranks");
    put(*t.exact);
  }
  for (const auto& c : l.counters)
    if (c.exact)
      put(*c.exact);
    else
      words.push_back(std::llround(c.value));
  words = mpi_.sum(words);
  std::size_t at = 0;
  auto take = [&]() {
    ExactSum s = ExactSum::from_words(words.data() + at, ExactSum::word_count);
    at += ExactSum::word_count;
    return s;
  };
  l.kinetic_sum = take();
  l.kinetic = l.kinetic_sum.value();
  for (std::size_t c = 0; c < 3; ++c) {
    l.momentum_sum[c] = take();
    l.momentum[static_cast<Eigen::Index>(c)] = l.momentum_sum[c].value();
  }
  for (auto& t : l.terms) {
    t.exact = take();
    t.value = t.exact->value();
  }
  for (auto& c : l.counters)
    if (c.exact) {
      c.exact = take();
      c.value = c.exact->value();
    } else {
      c.value = static_cast<double>(words[at++]);
    }
  return l;
}

void Decomposition::restore(const std::vector<EnergyTerm>& terms, const std::vector<Counter>& counters,
                            const ExactSum& boundary_work) {
  for (const auto& e : sim_->effects()) e->restore(terms, counters);
  sim_->set_boundary_work(boundary_work);
}

namespace {

// The lowest global index among the owned items with a non-finite position or velocity
// (owned ascends in global order), over all ranks; -1: none.
std::int64_t first_non_finite_of(const MpiContext& mpi, const std::vector<std::size_t>& owned,
                                 const std::vector<Index>& to_global, const std::vector<Vec3>& position,
                                 const std::vector<Vec3>& velocity) {
  std::int64_t first = std::numeric_limits<std::int64_t>::max();
  for (std::size_t l : owned)
    if (!position[l].allFinite() || !velocity[l].allFinite()) {
      first = to_global[l];
      break;
    }
  first = mpi.min(first);
  return first == std::numeric_limits<std::int64_t>::max() ? -1 : first;
}

}  // namespace

std::int64_t Decomposition::first_non_finite() const {
  return first_non_finite_of(mpi_, owned_, local_to_global_, local_->particles.position, local_->particles.velocity);
}

std::int64_t Decomposition::first_non_finite_node() const {
  return first_non_finite_of(mpi_, owned_nodes_, node_to_global_, local_->mesh.node_position,
                             local_->mesh.node_velocity);
}

namespace {

// The lowest global index among the owned items of largest m |v|^2, over all ranks.
std::int64_t fastest_of(const MpiContext& mpi, const std::vector<std::size_t>& owned, const std::vector<Index>& to_global,
                        const std::vector<double>& mass, const std::vector<Vec3>& velocity) {
  double e_max = -1;
  std::int64_t index = std::numeric_limits<std::int64_t>::max();
  for (std::size_t l : owned) {
    double e = mass[l] * velocity[l].squaredNorm();
    if (e > e_max) {
      e_max = e;
      index = to_global[l];
    }
  }
  double global_max = mpi.max(e_max);
  return mpi.min(e_max == global_max ? index : std::numeric_limits<std::int64_t>::max());
}

// Position and velocity of a global item from its owner: the owner contributes the state,
// every other rank zeros, so the sum is the owner's bits.
std::pair<Vec3, Vec3> state_of(const MpiContext& mpi, std::int64_t global, const std::vector<int>& owner,
                               const std::vector<Index>& to_global, const std::vector<Vec3>& position,
                               const std::vector<Vec3>& velocity) {
  std::vector<double> state(6, 0.0);
  const auto g = static_cast<std::size_t>(global);
  if (global >= 0 && g < owner.size() && owner[g] == mpi.rank()) {
    auto it = std::lower_bound(to_global.begin(), to_global.end(), static_cast<Index>(global));
    auto l = static_cast<std::size_t>(it - to_global.begin());
    state = {position[l][0], position[l][1], position[l][2], velocity[l][0], velocity[l][1], velocity[l][2]};
  }
  state = mpi.sum(state);
  return {vec_at(state, 0), vec_at(state, 1)};
}

}  // namespace

std::int64_t Decomposition::fastest() const {
  return fastest_of(mpi_, owned_, local_to_global_, local_->particles.mass, local_->particles.velocity);
}

std::int64_t Decomposition::fastest_node() const {
  return fastest_of(mpi_, owned_nodes_, node_to_global_, local_->mesh.node_mass, local_->mesh.node_velocity);
}

std::pair<Vec3, Vec3> Decomposition::particle_state(std::int64_t global) const {
  return state_of(mpi_, global, owner_, local_to_global_, local_->particles.position, local_->particles.velocity);
}

std::pair<Vec3, Vec3> Decomposition::node_state(std::int64_t global) const {
  return state_of(mpi_, global, node_owner_, node_to_global_, local_->mesh.node_position, local_->mesh.node_velocity);
}

std::vector<EffectTiming> Decomposition::local_timings() const {
  std::vector<EffectTiming> out = sim_->timings();
  for (std::size_t k = 0; k < out.size() && k < past_timings_.size(); ++k) out[k].seconds += past_timings_[k].seconds;
  return out;
}

std::vector<EffectTiming> Decomposition::timings() const {
  std::vector<EffectTiming> out = local_timings();
  // The whole-model changes are timed by the global model's simulation (the same effect table).
  if (changes_whole_model_) {
    const auto& global = options_.global_simulation->timings();
    for (std::size_t k = 0; k < out.size() && k < global.size(); ++k)
      if (options_.global_simulation->effects()[k]->changes_whole_model()) out[k].seconds += global[k].seconds;
  }
  return out;
}

}  // namespace shard
