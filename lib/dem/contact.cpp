#include "dem/contact.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "dem/bond_law.hpp"
#include "dem/shock.hpp"

namespace shard::dem {

ContactEffect::ContactEffect(const Model& model) : bonds_(BondTopology::build(model)) {
  const auto& p = model.particles;
  std::size_t n = p.size();
  stiffness_.assign(n, 0.0);
  share_.resize(n);
  std::vector<double> share_by_body;
  for (std::size_t b = 0; b < model.bodies.size(); ++b)
    share_by_body.push_back(repulsion_share(model, static_cast<std::int32_t>(b)));
  inverse_mass_.resize(n);
  radius_max_ = 0;
  radius_min_ = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    inverse_mass_[i] = 1.0 / p.mass[i];
    radius_max_ = std::max(radius_max_, p.radius[i]);
    radius_min_ = std::min(radius_min_, p.radius[i]);
    const auto& body = model.bodies[static_cast<std::size_t>(p.body[i])];
    share_[i] = share_by_body[static_cast<std::size_t>(p.body[i])];
    if (body.calibration && body.calibration->bond_stiffness > 0) {
      stiffness_[i] = body.calibration->bond_stiffness;
      continue;
    }
    // Without a calibration: the mean stiffness of the particle's own bonds, or else the
    // spring E d of a cube of edge d = 2R (order of magnitude of a lattice bond).
    double sum = 0;
    std::int32_t count = bonds_.offset[i + 1] - bonds_.offset[i];
    for (std::int32_t e = bonds_.offset[i]; e < bonds_.offset[i + 1]; ++e)
      sum += model.bonds.stiffness[static_cast<std::size_t>(bonds_.bond[static_cast<std::size_t>(e)])];
    stiffness_[i] = count > 0 ? sum / count
                              : model.materials[static_cast<std::size_t>(p.material[i])].youngs_modulus * 2.0 * p.radius[i];
  }
  ids_increasing_ = true;
  for (std::size_t i = 1; i < n && ids_increasing_; ++i) ids_increasing_ = p.id[i - 1] < p.id[i];
  // A skin of one radius to start with (see full_rebuild): at the kinematic time-step bound a
  // particle flying at a neighbour needs at least two steps to cross half of it.
  skin_ = radius_max_;
}

std::size_t ContactEffect::bytes() const {
  return grid_.bytes() + approach_.bytes() + (moving_grid_ ? moving_grid_->bytes() : 0) + moving_position_.capacity() * sizeof(Vec3) +
         (count_.capacity() + list_partner_.capacity() + moving_list_.capacity()) * 4 +
         (built_at_.capacity() + searched_at_.capacity()) * sizeof(Vec3) + moving_.capacity() +
         broken_seen_.capacity() + (stiffness_.capacity() + share_.capacity() + inverse_mass_.capacity()) * 8 +
         (bonds_.offset.capacity() + bonds_.partner.capacity() + bonds_.bond.capacity()) * 4;
}

std::size_t ContactEffect::evaluated_count(std::size_t n) const {
  const auto* flags = ledger_scope().evaluated;
  return flags ? static_cast<std::size_t>(std::count(flags->begin(), flags->end(), std::uint8_t{1})) : n;
}

bool ContactEffect::held(const Model& model, std::size_t i, std::int32_t j) const {
  const auto& broken = model.bonds.broken;
  for (auto e = static_cast<std::size_t>(bonds_.offset[i]); e < static_cast<std::size_t>(bonds_.offset[i + 1]); ++e)
    if (bonds_.partner[e] == j && !broken[static_cast<std::size_t>(bonds_.bond[e])]) return true;
  return false;
}

void ContactEffect::search(const Model& model, std::size_t i, double margin, std::vector<std::int32_t>& partner) {
  const auto& p = model.particles;
  const double* radius = p.radius.data();
  partner.clear();
  const Vec3 xi = p.position[i];
  double ri = radius[i] + margin;
  if (built_at_.size() != p.size()) {
    // A full rebuild: the grid holds every particle at its current position.
    grid_.for_each_near_position(xi, [&](std::int32_t j, const Vec3& xj) {
      double reach = ri + radius[j];
      if ((xj - xi).squaredNorm() < reach * reach && static_cast<std::size_t>(j) != i) partner.push_back(j);
    });
  } else {
    // A moving particle between full rebuilds: the resting partners from the grid of the full
    // rebuild (each within skin/4 of its position there, hence the slack of the first test),
    // the moving ones from the grid of the moving particles at their current positions.
    const Vec3* x = p.position.data();
    const double slack = resting_slack * skin_;
    grid_.for_each_near_position(xi, [&](std::int32_t j, const Vec3& xj_built) {
      if (moving_[static_cast<std::size_t>(j)]) return;
      double reach = ri + radius[j];
      double coarse = reach + slack;
      if ((xj_built - xi).squaredNorm() < coarse * coarse && (x[j] - xi).squaredNorm() < reach * reach)
        partner.push_back(j);
    });
    moving_grid_->for_each_near_position(xi, [&](std::int32_t k, const Vec3& xj) {
      std::int32_t j = moving_list_[static_cast<std::size_t>(k)];
      double reach = ri + radius[j];
      if ((xj - xi).squaredNorm() < reach * reach && static_cast<std::size_t>(j) != i) partner.push_back(j);
    });
  }
  std::sort(partner.begin(), partner.end(), [&](std::int32_t a, std::int32_t b) { return before(model, a, b); });
  // Both lists are in partner-id order: one merge finds the bonds of each bonded pair, and a
  // pair with an intact bond leaves the list.
  const std::uint8_t* broken = model.bonds.broken.data();
  auto e = static_cast<std::size_t>(bonds_.offset[i]);
  auto e_end = static_cast<std::size_t>(bonds_.offset[i + 1]);
  std::size_t kept = 0;
  for (std::int32_t j : partner) {
    while (e < e_end && before(model, bonds_.partner[e], j)) ++e;
    bool intact = false;
    for (; e < e_end && bonds_.partner[e] == j; ++e) intact = intact || !broken[bonds_.bond[e]];
    if (!intact) partner[kept++] = j;
  }
  partner.resize(kept);
}

void ContactEffect::full_rebuild(const Model& model) {
  const auto& x = model.particles.position;
  std::size_t n = x.size();
  // Until a particle moves, its pairs are those within R_i + R_j + skin/2 (see below). The
  // grid serves the searches of moving particles until the next full rebuild, whose reach is
  // R_i + R_j + skin plus the slack of a resting partner's displacement.
  // The skin follows the motion: R_max, and 1.6 R_max while full rebuilds come more often than
  // every 20 force evaluations (a cloud flying apart, whose particles all move) until they come
  // less often than every 80. 1.6 R_max is the most that keeps the second neighbours of a
  // resting lattice (at 2 sqrt(2) R, sc and fcc) out of the lists (R_i + R_j + skin/2 <
  // 2.83 R), which a compact impact would otherwise sweep at every step (docs/benchmarks.md).
  // The forces do not depend on it (see partial_rebuild).
  const bool rebuilt_before = !built_at_.empty();
  if (rebuilt_before && evaluations_since_rebuild_ < 20) skin_ = cloud_skin * radius_max_;
  if (rebuilt_before && evaluations_since_rebuild_ > 80) skin_ = radius_max_;
  evaluations_since_rebuild_ = 0;
  const double margin = 0.5 * skin_;
  built_at_.clear();
  grid_.build(x, 2.0 * radius_max_ + (1.0 + resting_slack) * skin_);
  std::vector<std::int32_t> partner;
  // Room for the compression of an impact: twice the densest list at the first build, at
  // least 32; a full list later triggers a full rebuild with room again. The first build
  // fills the lists from its one search.
  bool fits = false;
  if (capacity_ == 0) {
    std::vector<std::int32_t> found;
    std::vector<std::size_t> start{0};
    for (std::size_t i = 0; i < n; ++i) {
      search(model, i, margin, partner);
      capacity_ = std::max(capacity_, partner.size());
      found.insert(found.end(), partner.begin(), partner.end());
      start.push_back(found.size());
    }
    capacity_ = std::max<std::size_t>(32, 2 * capacity_);
    count_.assign(n, 0);
    list_partner_.assign(n * capacity_, -1);
    for (std::size_t i = 0; i < n; ++i) {
      std::copy(found.begin() + static_cast<std::ptrdiff_t>(start[i]), found.begin() + static_cast<std::ptrdiff_t>(start[i + 1]),
                list_partner_.begin() + static_cast<std::ptrdiff_t>(i * capacity_));
      count_[i] = static_cast<std::int32_t>(start[i + 1] - start[i]);
    }
    fits = true;
  }
  while (!fits) {
    fits = true;
    count_.assign(n, 0);
    list_partner_.assign(n * capacity_, -1);
    for (std::size_t i = 0; i < n && fits; ++i) {
      search(model, i, margin, partner);
      if (partner.size() > capacity_) {
        capacity_ = 2 * partner.size();
        fits = false;
        break;
      }
      std::copy(partner.begin(), partner.end(), list_partner_.begin() + static_cast<std::ptrdiff_t>(i * capacity_));
      count_[i] = static_cast<std::int32_t>(partner.size());
    }
  }
  built_at_ = x;
  searched_at_ = x;
  moving_.assign(n, 0);
  moving_list_.clear();
  moving_evaluated_ = 0;
  broken_seen_ = model.bonds.broken;
  ++rebuilds_;
}

bool ContactEffect::insert(const Model& model, std::size_t owner, std::int32_t partner) {
  std::int32_t* slots = list_partner_.data() + owner * capacity_;
  auto count = static_cast<std::size_t>(count_[owner]);
  std::size_t at = 0;
  while (at < count && before(model, slots[at], partner)) ++at;
  if (at < count && slots[at] == partner) return true;
  if (count == capacity_) return false;
  for (std::size_t k = count; k > at; --k) slots[k] = slots[k - 1];
  slots[at] = partner;
  ++count_[owner];
  return true;
}

bool ContactEffect::admit_broken_pairs(const Model& model) {
  const auto& broken = model.bonds.broken;
  const auto& b = model.bonds;
  constexpr std::size_t block = 4096;
  for (std::size_t first = 0; first < broken.size(); first += block) {
    std::size_t len = std::min(block, broken.size() - first);
    if (std::memcmp(broken.data() + first, broken_seen_.data() + first, len) == 0) continue;
    for (std::size_t m = first; m < first + len; ++m) {
      if (broken[m] == broken_seen_[m]) continue;
      if (!broken[m]) return false;  // a bond restored (the runner went back to a good state)
      broken_seen_[m] = 1;
      auto i = static_cast<std::int32_t>(b.i[m]);
      auto j = static_cast<std::int32_t>(b.j[m]);
      if (held(model, static_cast<std::size_t>(i), j)) continue;  // another intact bond joins them
      if (!insert(model, static_cast<std::size_t>(i), j) || !insert(model, static_cast<std::size_t>(j), i))
        return false;
    }
  }
  return true;
}

// Which pairs a list must hold. Positions stay within skin/4 of where they were at the full
// rebuild ("resting" particles) or within skin/3 of where they were last searched ("moving"
// ones):
//  - a full rebuild lists the pairs within R_i + R_j + skin/2: two particles that both still
//    rest have each moved at most skin/4 since, so a pair beyond that reach cannot touch (a
//    resting lattice keeps its second neighbours, at 2.83 R, out of the lists);
//  - a particle that has moved more than skin/4 since the full rebuild is "moving" and is
//    searched again, within R_i + R_j + skin, at once and whenever it has moved skin/3 since
//    its last search; every partner found gets it inserted into its own list. A pair with a
//    moving particle is covered by the later of the two searches (a resting particle's last
//    "search" is the full rebuild, at the same skin or more): since then the later-searched
//    one has moved at most skin/3 and the other at most 2 skin/3 (it may swing back through
//    the point of its own search and beyond), a resting one at most skin/2, so the pair has
//    closed by at most the skin. (With skin/2 for the moving ones the pair could close by
//    1.5 skin unseen: test Contact.TwoMovingParticlesSearchedAtDifferentStepsKeepTheirPair;
//    the 1.5 mm satellite lost a pair that way at 45 us.)
//  - a pair held by an intact bond is left out and inserted into both lists when the bond breaks.
// Lists only ever hold a superset of the touching pairs, and forces skip pairs beyond
// R_i + R_j, so the force sum does not depend on which particles were searched when. A full
// rebuild starts afresh when a quarter of the particles are moving or a list is full; under
// MPI a quarter of those the rank evaluates (its ghosts lie along the slab's faces, through
// an impact as often as not, and would otherwise call for full rebuilds twice as often).
bool ContactEffect::partial_rebuild(const Model& model, const std::vector<std::int32_t>& moved) {
  const auto& x = model.particles.position;
  if (!moving_grid_) moving_grid_ = std::make_unique<NeighbourGrid>();
  moving_position_.resize(moving_list_.size());
  for (std::size_t k = 0; k < moving_list_.size(); ++k) moving_position_[k] = x[static_cast<std::size_t>(moving_list_[k])];
  moving_grid_->build(moving_position_, 2.0 * radius_max_ + skin_);
  std::vector<std::int32_t> partner;
  for (std::int32_t m : moved) {
    auto i = static_cast<std::size_t>(m);
    search(model, i, skin_, partner);
    if (partner.size() > capacity_) return false;
    std::copy(partner.begin(), partner.end(), list_partner_.begin() + static_cast<std::ptrdiff_t>(i * capacity_));
    count_[i] = static_cast<std::int32_t>(partner.size());
    searched_at_[i] = x[i];
    for (std::int32_t j : partner)
      if (!insert(model, static_cast<std::size_t>(j), m)) return false;
  }
  ++partial_rebuilds_;
  return true;
}

void ContactEffect::add_forces(Model& model) {
  // Particles or bonds added during the run (FEM->DEM conversion): start afresh.
  if (inverse_mass_.size() != model.particles.size() || bonds_.bond.size() != 2 * model.bonds.size()) {
    auto rebuilds = rebuilds_;
    *this = ContactEffect(model);
    rebuilds_ = rebuilds;
  }
  const auto& p = model.particles;
  std::size_t n = p.size();
  ++evaluations_since_rebuild_;
  if (built_at_.size() != n) {
    full_rebuild(model);
  } else {
    const double quarter2 = 0.0625 * skin_ * skin_, third2 = skin_ * skin_ / 9.0;
    std::vector<std::int32_t> moved;
    for (std::size_t i = 0; i < n; ++i) {
      if (!moving_[i]) {
        if ((p.position[i] - built_at_[i]).squaredNorm() <= quarter2) continue;
        moving_[i] = 1;
        moving_list_.push_back(static_cast<std::int32_t>(i));
        if (evaluates(i)) ++moving_evaluated_;
        moved.push_back(static_cast<std::int32_t>(i));
      } else if ((p.position[i] - searched_at_[i]).squaredNorm() > third2) {
        moved.push_back(static_cast<std::int32_t>(i));
      }
    }
    if (!moved.empty() && (4 * moving_evaluated_ > evaluated_count(n) || !partial_rebuild(model, moved)))
      full_rebuild(model);
    if (!admit_broken_pairs(model)) full_rebuild(model);
  }

  const Vec3* x = p.position.data();
  const double* radius = p.radius.data();
  const double* k = stiffness_.data();
  const double* beta = share_.data();
  const double* inv_m = inverse_mass_.data();
  Vec3* f = model.particles.force.data();
  double omega2_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!evaluates(i)) continue;  // a ghost: its lists are kept, its force is its owner's
    const Vec3 xi = x[i];
    Vec3 fi = Vec3::Zero();
    double omega2 = 0;
    const std::int32_t* partner = list_partner_.data() + i * capacity_;
    for (std::int32_t e = 0; e < count_[i]; ++e) {
      auto j = static_cast<std::size_t>(partner[e]);
      const Vec3 d = x[j] - xi;
      double r0 = radius[i] + radius[j];
      double r2 = d.squaredNorm();
      if (r2 >= r0 * r0) continue;
      double r = std::sqrt(r2);
      double kij = 2.0 * k[i] * k[j] / (k[i] + k[j]);
      PairResponse resp = contact_response(kij, r0, r, 0.5 * (beta[i] + beta[j]));
      fi += (resp.tension / r) * d;
      omega2 += resp.stiffness * (inv_m[i] + std::sqrt(inv_m[i] * inv_m[j]));
    }
    f[i] += fi;
    omega2_max = std::max(omega2_max, omega2);
  }
  omega_squared_max_ = omega2_max;
}

double ContactEffect::stable_dt(const Model& model) const {
  return stable_dt_given(model, std::numeric_limits<double>::infinity());
}

double ContactEffect::stable_dt_given(const Model& model, double others) const {
  const double spring = omega_squared_max_ > 0 ? 2.0 / std::sqrt(omega_squared_max_)
                                               : std::numeric_limits<double>::infinity();
  const double needed = std::min(spring, others);
  const double kinematic =
      approach_.stable_dt(model.particles, ledger_scope().particles, radius_min_, radius_max_, needed);
  kinematic_bound_ = kinematic < spring;
  return std::min(spring, kinematic);
}

void ContactEffect::report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const {
  const auto& p = model.particles;
  // Particles or bonds appended since the last evaluation (FEM->DEM conversion) are not in
  // the tables yet: the pairs are those of fresh tables, as the next evaluation builds them.
  if (inverse_mass_.size() != p.size() || bonds_.bond.size() != 2 * model.bonds.size()) {
    ContactEffect fresh(model);
    fresh.set_ledger_scope(ledger_scope());
    fresh.full_rebuild(model);
    fresh.report(model, terms, counters);
    return;
  }
  ExactSum energy;  // the pairs whose lower-index particle this process books
  std::int64_t touching = 0;
  if (built_at_.size() == p.size())
    for (std::size_t i = 0; i < built_at_.size(); ++i)
      for (std::int32_t e = 0; e < count_[i]; ++e) {
        auto j = static_cast<std::size_t>(list_partner_[i * capacity_ + static_cast<std::size_t>(e)]);
        if (j < i || !books(i)) continue;  // each pair once
        double r0 = p.radius[i] + p.radius[j];
        double r = (p.position[j] - p.position[i]).norm();
        if (r >= r0) continue;
        ++touching;
        double kij = 2.0 * stiffness_[i] * stiffness_[j] / (stiffness_[i] + stiffness_[j]);
        energy.add(contact_energy(kij, r0, r, 0.5 * (share_[i] + share_[j])));
      }
  terms.push_back({"contact_energy", energy.value(), EnergyTerm::Kind::stored, energy});
  counters.push_back({"contacts", static_cast<double>(touching)});
}

}  // namespace shard::dem
