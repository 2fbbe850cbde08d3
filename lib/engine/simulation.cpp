#include "engine/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.hpp"
#include "core/timer.hpp"

namespace shard {

double Ledger::total() const {
  double sum = kinetic;
  for (const auto& t : terms) sum += t.kind == EnergyTerm::Kind::work ? -t.value : t.value;
  return sum;
}

double Ledger::value(const std::string& name) const {
  for (const auto& t : terms)
    if (t.name == name) return t.value;
  for (const auto& c : counters)
    if (c.name == name) return c.value;
  return 0.0;
}

Simulation::Simulation(Model& model, std::vector<std::unique_ptr<Effect>> effects)
    : model_(model), effects_(std::move(effects)) {
  for (const auto& e : effects_) timings_.push_back({std::string(e->name()), 0.0});
  model_.particles.force.assign(model_.particles.size(), Vec3::Zero());
  model_.mesh.node_force.assign(model_.mesh.node_count(), Vec3::Zero());
}

double Simulation::stable_dt() const {
  bound_code_ = -1;
  if (held_stable_dt_ > 0) return held_stable_dt_;
  double dt = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < effects_.size(); ++k)
    if (const double d = effects_[k]->stable_dt_given(model_, dt); d < dt) {
      dt = d;
      bound_code_ = static_cast<int>(k) * parts_per_effect + effects_[k]->bound_part();
    }
  return dt;
}

std::string Simulation::bound_label(int code) const {
  if (code < 0 || static_cast<std::size_t>(code / parts_per_effect) >= effects_.size()) return "held";
  return effects_[static_cast<std::size_t>(code / parts_per_effect)]->bound_label(code % parts_per_effect);
}

double choose_time_step(const RunSettings& run, double stable) {
  if (run.dt) {
    if (*run.dt > stable) {
      std::ostringstream msg;
      msg << "run.dt = " << *run.dt << " s exceeds the stable time step " << stable
          << " s of the active effects; lower it or remove it to use dt_safety";
      throw InputError(msg.str());
    }
    return *run.dt;
  }
  if (!std::isfinite(stable))
    throw InputError("no active effect bounds the time step (nothing to integrate?); set run.dt");
  return run.dt_safety * stable;
}

void Simulation::compute_forces() {
  std::fill(model_.particles.force.begin(), model_.particles.force.end(), Vec3::Zero());
  std::fill(model_.mesh.node_force.begin(), model_.mesh.node_force.end(), Vec3::Zero());
  add_forces();
}

void Simulation::add_forces() {
  for (std::size_t k = 0; k < effects_.size(); ++k) {
    ScopedTimer timer(timings_[k].seconds);
    effects_[k]->add_forces(model_);
  }
}

void Simulation::kick(double half_dt) {
  auto& p = model_.particles;
  for (std::size_t i = 0; i < p.size(); ++i) p.velocity[i] += (half_dt / p.mass[i]) * p.force[i];
  auto& m = model_.mesh;
  for (std::size_t n = 0; n < m.node_count(); ++n)
    if (m.node_mass[n] > 0) m.node_velocity[n] += (half_dt / m.node_mass[n]) * m.node_force[n];
}

// The first half kick, the drift and the zeroing of the forces in one pass over the arrays.
// Prescribed components take their values between kick and drift, so the particles and nodes
// that have one drift again from their saved positions: the result is that of kick, apply,
// drift, bit for bit.
void Simulation::kick_drift(double half_dt, double dt) {
  auto& p = model_.particles;
  auto& m = model_.mesh;
  saved_position_.clear();
  for (const auto& bc : model_.boundary) {
    for (Index i : bc.particles) saved_position_.push_back(p.position[i]);
    for (Index n : bc.nodes) saved_position_.push_back(m.node_position[n]);
  }
  Vec3* x = p.position.data();
  Vec3* v = p.velocity.data();
  Vec3* f = p.force.data();
  const double* mass = p.mass.data();
  for (std::size_t i = 0; i < p.size(); ++i) {
    v[i] += (half_dt / mass[i]) * f[i];
    x[i] += dt * v[i];
    f[i] = Vec3::Zero();
  }
  for (std::size_t n = 0; n < m.node_count(); ++n) {
    if (m.node_mass[n] > 0) m.node_velocity[n] += (half_dt / m.node_mass[n]) * m.node_force[n];
    m.node_position[n] += dt * m.node_velocity[n];
    m.node_force[n] = Vec3::Zero();
  }
  if (model_.boundary.empty()) return;
  apply_prescribed_velocities();
  std::size_t k = 0;
  for (const auto& bc : model_.boundary) {
    for (Index i : bc.particles) x[i] = saved_position_[k++] + dt * v[i];
    for (Index n : bc.nodes) m.node_position[n] = saved_position_[k++] + dt * m.node_velocity[n];
  }
}

void Simulation::apply_prescribed_velocities() {
  for (const auto& bc : model_.boundary)
    for (int c = 0; c < 3; ++c) {
      double v = bc.velocity[c];
      if (std::isnan(v)) continue;
      for (Index i : bc.particles) model_.particles.velocity[i][c] = v;
      for (Index n : bc.nodes) model_.mesh.node_velocity[n][c] = v;
    }
}

// A prescribed component moves at its given velocity whatever the force on it; the support
// supplies the reaction R = -f (no acceleration), whose power is R . v. The work of a step is
// the trapezoidal rule dt/2 (P(t) + P(t + dt)); each component's term is added exactly, so
// the sum does not depend on which rank holds the particle.
void Simulation::add_constraint_work(double half_dt) {
  for (const auto& bc : model_.boundary)
    for (int c = 0; c < 3; ++c) {
      double v = bc.velocity[c];
      if (std::isnan(v) || v == 0.0) continue;
      for (Index i : bc.particles) boundary_work_.add(-half_dt * model_.particles.force[i][c] * v);
      for (Index n : bc.nodes) boundary_work_.add(-half_dt * model_.mesh.node_force[n][c] * v);
    }
}

void Simulation::set_ledger_scope(const RankScope& scope) {
  scope_ = scope;
  for (const auto& e : effects_) e->set_ledger_scope(scope);
}

bool Simulation::step(double dt) {
  add_constraint_work(0.5 * dt);
  kick_drift(0.5 * dt, dt);
  if (halo_exchange_) halo_exchange_();
  add_forces();
  kick(0.5 * dt);
  apply_prescribed_velocities();
  if (halo_exchange_) halo_exchange_();
  add_constraint_work(0.5 * dt);
  model_.time += dt;
  ++model_.step;
  held_stable_dt_ = 0;
  bool changed = false;
  for (std::size_t k = 0; k < effects_.size(); ++k) {
    if (effects_[k]->changes_whole_model()) continue;
    ScopedTimer timer(timings_[k].seconds);
    changed = effects_[k]->after_step(model_, dt) || changed;
  }
  if (!defer_whole_model_ && whole_model_change_due()) {
    held_stable_dt_ = stable_dt();
    changed = change_whole_model(dt) || changed;
  }
  return changed;
}

bool Simulation::whole_model_change_due() const {
  for (const auto& e : effects_)
    if (e->changes_whole_model() && e->change_due(model_)) return true;
  return false;
}

bool Simulation::change_whole_model(double dt) {
  bool changed = false;
  for (std::size_t k = 0; k < effects_.size(); ++k) {
    if (!effects_[k]->changes_whole_model()) continue;
    ScopedTimer timer(timings_[k].seconds);
    changed = effects_[k]->after_step(model_, dt) || changed;
  }
  return changed;
}

std::vector<EffectTiming> Simulation::timings() const {
  std::vector<EffectTiming> out = timings_;
  for (std::size_t k = 0; k < effects_.size(); ++k) {
    const auto shares = effects_[k]->time_shares();
    double moved = 0;
    for (const auto& share : shares) moved += share.second;
    // Shares are estimates (sampled): never more than the effect's own time is moved.
    const double scale = moved > timings_[k].seconds && moved > 0 ? timings_[k].seconds / moved : 1.0;
    double given = 0;
    for (const auto& [name, seconds] : shares)
      for (auto& t : out)
        if (t.name == name) {
          t.seconds += scale * seconds;
          given += scale * seconds;
        }
    out[k].seconds = std::max(0.0, out[k].seconds - given);  // not below zero by round-off
  }
  return out;
}

Ledger Simulation::ledger() const {
  Ledger l;
  l.time = model_.time;
  auto book = [&l](double mass, const Vec3& v) {
    l.kinetic_sum.add(0.5 * mass * v.squaredNorm());
    for (int c = 0; c < 3; ++c) l.momentum_sum[static_cast<std::size_t>(c)].add(mass * v[c]);
  };
  const auto& p = model_.particles;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (scope_.particles == nullptr || (*scope_.particles)[i]) book(p.mass[i], p.velocity[i]);
  const auto& m = model_.mesh;
  for (std::size_t n = 0; n < m.node_count(); ++n)
    if (scope_.nodes == nullptr || (*scope_.nodes)[n]) book(m.node_mass[n], m.node_velocity[n]);
  l.kinetic = l.kinetic_sum.value();
  for (int c = 0; c < 3; ++c) l.momentum[c] = l.momentum_sum[static_cast<std::size_t>(c)].value();
  for (const auto& e : effects_) e->report(model_, l.terms, l.counters);
  l.terms.push_back({"work_boundary", boundary_work_.value(), EnergyTerm::Kind::work, boundary_work_});
  return l;
}

}  // namespace shard
