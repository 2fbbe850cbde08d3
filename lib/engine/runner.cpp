#include "engine/runner.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/mpi_context.hpp"
#include "core/timer.hpp"
#include "engine/decomposition.hpp"
#include "fragments/components.hpp"
#include "io/vtk.hpp"

namespace shard {

namespace {

std::filesystem::path with_suffix(const std::filesystem::path& p, const std::string& suffix) {
  auto out = p;
  out.replace_extension();
  out += suffix;
  return out;
}

// A time step below this fraction of the run's first step stops the run (exit 3).
constexpr double collapsed_step = 1e-6;

// First multiple of `every` strictly after t (the output and checkpoint schedules).
double next_multiple(double t, double every) { return (std::floor(t / every * (1.0 + 1e-12)) + 1.0) * every; }

std::string format_vec(const Vec3& v) {
  std::ostringstream s;
  s << '(' << v[0] << ", " << v[1] << ", " << v[2] << ')';
  return s.str();
}

}  // namespace

const std::vector<double>& History::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return values[c];
  throw InputError("/history has no column '" + name + "'");
}

void History::write(h5::File& file) const {
  file.create_group("/history");
  file.set_attr("/history", "columns", columns);
  for (std::size_t c = 0; c < columns.size(); ++c) file.write("/history/" + columns[c], values[c]);
  file.write("/history/momentum", momentum);
}

History History::read(const h5::File& file) {
  History h;
  if (!file.exists("/history")) return h;
  h.columns = file.attr_strings("/history", "columns");
  for (const auto& c : h.columns) h.values.push_back(file.read<double>("/history/" + c));
  h.momentum = file.read<Vec3>("/history/momentum");
  for (std::size_t c = 0; c < h.columns.size(); ++c)
    if (h.values[c].size() != h.momentum.size())
      throw InputError(file.path().string() + ": /history/" + h.columns[c] + " has " +
                       std::to_string(h.values[c].size()) + " rows, /history/momentum " +
                       std::to_string(h.momentum.size()));
  return h;
}

Runner::Runner(Simulation& simulation, RunOptions options) : sim_(simulation), options_(std::move(options)) {
  if (options_.checkpoint.empty() && options_.checkpoint_every > 0)
    options_.checkpoint = with_suffix(options_.output, ".checkpoint.h5");
  tracers_.resize(sim_.model().tracers.size());
  if (!options_.census_lc.empty()) census_ = fragments::Census(options_.census_lc);
  std::vector<std::string> effects;
  for (const auto& effect : sim_.effects()) effects.emplace_back(effect->name());
  census_mesh_ = fragments::moves_mesh(effects);
}

void Runner::restore(const h5::File& file) {
  Model& model = sim_.model();
  history_ = History::read(file);
  // A restart continues the census the run recorded; one started without a census begins
  // its census at the restart.
  fragments::Census stored = fragments::Census::read(file);
  if (!stored.empty()) {
    if (!census_.empty() && census_.lc() != stored.lc())
      throw InputError(file.path().string() + ": /census was taken at other sizes than --census asks for");
    census_ = std::move(stored);
  }
  for (std::size_t k = 0; k < model.tracers.size(); ++k) {
    std::string g = "/tracers/" + model.tracers[k].name;
    if (!file.exists(g + "/time")) continue;
    tracers_[k].time = file.read<double>(g + "/time");
    tracers_[k].position = file.read<Vec3>(g + "/position");
    tracers_[k].velocity = file.read<Vec3>(g + "/velocity");
  }
  const std::string s = "/run/state";
  if (!file.exists(s))
    throw InputError(file.path().string() + ": no /run/state; restart from a checkpoint or a runner's output");
  initial_total_ = file.attr_double(s, "initial_total");
  energy_scale_ = file.attr_double(s, "energy_scale");
  next_output_ = file.attr_double(s, "next_output");
  next_probe_ = file.has_attr(s, "next_probe") ? file.attr_double(s, "next_probe") : next_output_;
  next_checkpoint_ = file.attr_double(s, "next_checkpoint");
  if (file.has_attr(s, "stable_dt")) resumed_stable_dt_ = file.attr_double(s, "stable_dt");
  resumed_bound_ = file.has_attr(s, "stable_dt_bound") ? file.attr_string(s, "stable_dt_bound") : "held";
  wall_before_ = file.attr_double(s, "wall_seconds");
  if (file.has_attr(s, "peak_resident_bytes")) peak_before_ = file.attr_double(s, "peak_resident_bytes");
  steps_before_ = file.attr_int(s, "steps");
  if (file.has_attr(s, "dt_bound_labels")) {
    const auto labels = file.attr_strings(s, "dt_bound_labels");
    const auto steps = file.attr_doubles(s, "dt_bound_steps"), time = file.attr_doubles(s, "dt_bound_time");
    for (std::size_t k = 0; k < labels.size() && k < steps.size() && k < time.size(); ++k)
      bounds_[labels[k]] = {static_cast<std::int64_t>(steps[k]), time[k]};
  }
  std::vector<EnergyTerm> terms;
  std::vector<Counter> counters;
  auto term_names = file.attr_strings(s, "term_names");
  auto term_values = file.attr_doubles(s, "term_values");
  for (std::size_t k = 0; k < term_names.size() && k < term_values.size(); ++k) {
    terms.push_back({term_names[k], term_values[k], EnergyTerm::Kind::stored});
    // The exact sums go on where they stopped (a sum restarted from its rounded value would
    // round differently from the uninterrupted one).
    const std::string exact = s + "/exact/" + term_names[k];
    if (file.exists(exact)) {
      auto words = file.read<std::int64_t>(exact);
      terms.back().exact = ExactSum::from_words(words.data(), words.size());
    }
  }
  sim_.set_boundary_work(file.attr_double(s, "boundary_work"));
  for (const auto& t : terms)
    if (t.name == "work_boundary" && t.exact) sim_.set_boundary_work(*t.exact);
  restored_terms_ = terms;
  auto counter_names = file.attr_strings(s, "counter_names");
  auto counter_values = file.attr_doubles(s, "counter_values");
  for (std::size_t k = 0; k < counter_names.size() && k < counter_values.size(); ++k) {
    counters.push_back({counter_names[k], counter_values[k]});
    const std::string exact = s + "/exact_counter/" + counter_names[k];
    if (file.exists(exact)) {
      auto words = file.read<std::int64_t>(exact);
      counters.back().exact = ExactSum::from_words(words.data(), words.size());
    }
  }
  for (const auto& e : sim_.effects()) e->restore(terms, counters);
  restored_counters_ = counters;
  auto read_pairs = [&](const std::string& prefix, std::vector<std::pair<double, std::string>>& out) {
    if (!file.has_attr(s, prefix + "_times")) return;
    auto times = file.attr_doubles(s, prefix + "_times");
    auto files = file.attr_strings(s, prefix + "_files");
    for (std::size_t k = 0; k < times.size() && k < files.size(); ++k) out.emplace_back(times[k], files[k]);
  };
  read_pairs("vtk_particles", vtk_particles_);
  read_pairs("vtk_mesh", vtk_mesh_);
  // Forces of the saved state, as the interrupted run held them: velocity-dependent
  // effects evaluated them at the half-step velocity, which the saved state no longer has.
  sim_.compute_forces();
  if (file.exists(s + "/particle_force")) model.particles.force = file.read<Vec3>(s + "/particle_force");
  if (file.exists(s + "/node_force")) model.mesh.node_force = file.read<Vec3>(s + "/node_force");
  if (model.particles.force.size() != model.particles.size() || model.mesh.node_force.size() != model.mesh.node_count())
    throw InputError(file.path().string() + ": /run/state forces do not match the model's particles and nodes");
  restored_ = true;
}

void Runner::distribute(Decomposition& decomposition, const MpiContext& mpi) {
  parallel_ = &decomposition;
  mpi_ = &mpi;
  // A restart's accumulated energies continue on rank 0; the other ranks' partial sums start
  // at zero (the sums over ranks are exact, so where a term is booked does not matter).
  if (restored_ && mpi.is_root()) decomposition.restore(restored_terms_, restored_counters_, sim_.boundary_work_sum());
}

Ledger Runner::ledger() const {
  ScopedTimer timer(ledger_seconds_);
  return parallel_ ? parallel_->ledger() : sim_.ledger();
}

bool Runner::root() const { return mpi_ == nullptr || mpi_->is_root(); }

void Runner::sync() {
  if (!parallel_ || synced_step_ == parallel_->local().step) return;
  parallel_->gather();
  synced_step_ = parallel_->local().step;
}

void Runner::probe() {
  Ledger l = ledger();
  // The tracers' states: from their owners in an MPI run (one small collective each), so that
  // probing never gathers the model.
  std::vector<std::pair<Vec3, Vec3>> states;
  const Model& global = sim_.model();
  for (const auto& t : global.tracers) {
    const bool particle = t.target == Tracer::Target::particle;
    if (parallel_) {
      states.push_back(particle ? parallel_->particle_state(t.index) : parallel_->node_state(t.index));
    } else {
      auto idx = static_cast<std::size_t>(t.index);
      states.emplace_back(particle ? global.particles.position[idx] : global.mesh.node_position[idx],
                          particle ? global.particles.velocity[idx] : global.mesh.node_velocity[idx]);
    }
  }
  probed_step_ = (parallel_ ? parallel_->local() : global).step;
  if (!root()) return;
  if (history_.columns.empty()) {
    history_.columns = {"time", "kinetic"};
    for (const auto& t : l.terms) history_.columns.push_back(t.name);
    for (const auto& c : l.counters) history_.columns.push_back(c.name);
    history_.columns.push_back("balance");
    history_.values.assign(history_.columns.size(), {});
  }
  for (std::size_t c = 0; c < history_.columns.size(); ++c) {
    const auto& name = history_.columns[c];
    double v = name == "time" ? l.time : name == "kinetic" ? l.kinetic : name == "balance" ? l.total() - initial_total_
                                                                                              : l.value(name);
    history_.values[c].push_back(v);
  }
  history_.momentum.push_back(l.momentum);
  for (std::size_t k = 0; k < states.size(); ++k) {
    tracers_[k].time.push_back(l.time);
    tracers_[k].position.push_back(states[k].first);
    tracers_[k].velocity.push_back(states[k].second);
  }
}

void Runner::record() {
  const Model& state = parallel_ ? parallel_->local() : sim_.model();
  if (probed_step_ != state.step) probe();
  sync();
  if (!root()) return;
  Model& model = sim_.model();
  if (!census_.empty()) census_.sample(model, census_mesh_);
  if (options_.vtk_dir) write_vtk();
}

void Runner::write_vtk() {
  const Model& model = sim_.model();
  const auto& dir = *options_.vtk_dir;
  std::filesystem::create_directories(dir);
  char stamp[32];
  std::snprintf(stamp, sizeof stamp, "%09lld", static_cast<long long>(model.step));
  if (model.particles.size() > 0) {
    io::PointArray intact{"intact_bonds", 1, std::vector<double>(model.particles.size(), 0.0)};
    for (std::size_t b = 0; b < model.bonds.size(); ++b)
      if (!model.bonds.broken[b]) {
        intact.values[static_cast<std::size_t>(model.bonds.i[b])] += 1;
        intact.values[static_cast<std::size_t>(model.bonds.j[b])] += 1;
      }
    std::string name = std::string("particles_") + stamp + ".vtp";
    io::write_particles_vtp(dir / name, model, {intact});
    vtk_particles_.emplace_back(model.time, name);
    io::PvdSeries pvd(dir / "particles.pvd");
    for (const auto& [t, f] : vtk_particles_) pvd.add(t, dir / f);
    pvd.write();
  }
  if (model.mesh.element_count() > 0) {
    std::string name = std::string("mesh_") + stamp + ".vtu";
    io::write_mesh_vtu(dir / name, model);
    vtk_mesh_.emplace_back(model.time, name);
    io::PvdSeries pvd(dir / "mesh.pvd");
    for (const auto& [t, f] : vtk_mesh_) pvd.add(t, dir / f);
    pvd.write();
  }
}

void Runner::write_file(const std::filesystem::path& path, const Ledger& l) const {
  if (!root()) return;
  const Model& model = sim_.model();
  // A checkpoint may replace the checkpoint the run was restarted from: the file was read
  // whole before the first step and the new one continues it (resuming with the command as
  // first typed plus --restart <its checkpoint>). Every other input is protected.
  std::vector<std::filesystem::path> protect;
  for (const auto& input : options_.provenance.parents) {
    std::error_code ec;
    bool superseded = path == options_.checkpoint && std::filesystem::exists(path) &&
                      std::filesystem::equivalent(input, path, ec);
    if (!superseded) protect.push_back(input);
  }
  h5::AtomicOutput out(path, protect);
  {
    auto f = h5::File::create(out.temporary());
    io::write_header(f, options_.provenance, model.scene_text);
    io::write_model(f, model);
    if (history_.rows() > 0) history_.write(f);
    census_.write(f);
    if (path == options_.output && options_.finish) options_.finish(f, model);
    for (std::size_t k = 0; k < model.tracers.size(); ++k) {
      std::string g = "/tracers/" + model.tracers[k].name;
      f.write(g + "/time", tracers_[k].time);
      f.write(g + "/position", tracers_[k].position);
      f.write(g + "/velocity", tracers_[k].velocity);
    }
    double this_wall = clock_.seconds();
    double wall = wall_before_ + this_wall;
    // The high-water mark of this process's resident memory (of rank 0 under MPI), and of the
    // run it continues.
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const double peak = std::max(peak_before_, 1024.0 * static_cast<double>(usage.ru_maxrss));
    f.create_group("/run");
    std::vector<std::string> names;
    std::vector<double> seconds;
    for (const auto& t : parallel_ ? parallel_->timings() : sim_.timings()) {
      names.push_back(t.name);
      seconds.push_back(t.seconds);
    }
    f.set_attr("/run", "steps", model.step);
    f.set_attr("/run", "dt", dt_last_);
    f.set_attr("/run", "dt_min", dt_min_);
    f.set_attr("/run", "dt_max", dt_max_);
    write_bounds(f, "/run");
    f.set_attr("/run", "wall_seconds", wall);
    f.set_attr("/run", "ranks", std::int64_t{mpi_ ? mpi_->size() : 1});
    f.set_attr("/run", "effects", names);
    f.set_attr("/run", "effect_seconds", seconds);
    double points = static_cast<double>(model.particles.size() + model.mesh.node_count());
    double run_steps = static_cast<double>(model.step - steps_before_);
    f.set_attr("/run", "particle_steps_per_second", this_wall > 0 ? points * run_steps / this_wall : 0.0);
    f.set_attr("/run", "peak_resident_bytes", peak);
    // What a restart needs beyond the model: accumulators, schedule, forces.
    const std::string s = "/run/state";
    f.create_group(s);
    std::vector<std::string> term_names, counter_names;
    std::vector<double> term_values, counter_values;
    for (const auto& t : l.terms) {
      term_names.push_back(t.name);
      term_values.push_back(t.value);
    }
    for (const auto& c : l.counters) {
      counter_names.push_back(c.name);
      counter_values.push_back(c.value);
    }
    f.set_attr(s, "term_names", term_names);
    for (const auto& t : l.terms)
      if (t.exact) f.write(s + "/exact/" + t.name, t.exact->words());
    for (const auto& c : l.counters)
      if (c.exact) f.write(s + "/exact_counter/" + c.name, c.exact->words());
    f.set_attr(s, "term_values", term_values);
    f.set_attr(s, "counter_names", counter_names);
    f.set_attr(s, "counter_values", counter_values);
    write_bounds(f, s);
    f.set_attr(s, "initial_total", initial_total_);
    f.set_attr(s, "energy_scale", energy_scale_);
    f.set_attr(s, "boundary_work", sim_.boundary_work());
    f.set_attr(s, "next_output", next_output_);
    f.set_attr(s, "next_probe", next_probe_);
    f.set_attr(s, "next_checkpoint", next_checkpoint_);
    if (next_stable_dt_ > 0) f.set_attr(s, "stable_dt", next_stable_dt_);
    if (next_stable_dt_ > 0) f.set_attr(s, "stable_dt_bound", next_stable_bound_);
    f.set_attr(s, "wall_seconds", wall);
    f.set_attr(s, "peak_resident_bytes", peak);
    f.set_attr(s, "steps", model.step);
    auto write_pairs = [&](const std::string& prefix, const std::vector<std::pair<double, std::string>>& v) {
      std::vector<double> times;
      std::vector<std::string> files;
      for (const auto& [t, name] : v) {
        times.push_back(t);
        files.push_back(name);
      }
      f.set_attr(s, prefix + "_times", times);
      f.set_attr(s, prefix + "_files", files);
    };
    write_pairs("vtk_particles", vtk_particles_);
    write_pairs("vtk_mesh", vtk_mesh_);
    if (model.particles.size() > 0) f.write(s + "/particle_force", model.particles.force);
    if (model.mesh.node_count() > 0) f.write(s + "/node_force", model.mesh.node_force);
  }
  out.commit();
}

void Runner::write_bounds(h5::File& f, const std::string& group) const {
  std::vector<std::string> labels;
  std::vector<double> steps, time;
  for (const auto& [label, b] : bounds_) {
    labels.push_back(label);
    steps.push_back(static_cast<double>(b.first));
    time.push_back(b.second);
  }
  f.set_attr(group, "dt_bound_labels", labels);
  f.set_attr(group, "dt_bound_steps", steps);
  f.set_attr(group, "dt_bound_time", time);
}

std::string Runner::last_bound() const {
  return sim_.bound_label(parallel_ ? parallel_->bound_code() : sim_.bound_code());
}

double Runner::next_dt() {
  const Model& model = sim_.model();
  double stable = parallel_ ? parallel_->stable_dt() : sim_.stable_dt();
  next_bound_ = last_bound();
  // The first step after a restart takes the bound the interrupted run had found for it
  // (an effect may have changed the state after its last force evaluation, e.g. converted
  // elements into bonded particles, whose bond bound the next evaluation only sees).
  if (resumed_stable_dt_ > 0) {
    stable = resumed_stable_dt_;
    resumed_stable_dt_ = 0;
    next_bound_ = resumed_bound_;
  }
  if (model.run.dt) {
    if (*model.run.dt <= stable) {
      next_bound_ = "run.dt";
      return *model.run.dt;
    }
    if (!warned_dt_) {
      std::ostringstream msg;
      msg << "step " << model.step << ", t = " << model.time << " s: the stable time step fell to " << stable
          << " s, below run.dt = " << *model.run.dt << " s; continuing with dt_safety * stable";
      log::warning(msg.str());
      warned_dt_ = true;
    }
  }
  if (!std::isfinite(stable))
    throw InputError("no active effect bounds the time step (nothing to integrate?); set run.dt");
  return model.run.dt_safety * stable;
}

// Under MPI every rank calls this together (the checks decide on reduced numbers): rank 0
// writes the gathered last good state, and no rank leaves before the file is complete.
[[noreturn]] void Runner::fail(const std::string& what, const std::string& culprit) {
  Model& model = sim_.model();
  const Model& stepping = parallel_ ? parallel_->local() : model;
  std::ostringstream msg;
  msg << "numerical instability at step " << stepping.step << ", t = " << stepping.time << " s: " << what << " ("
      << culprit << ")";
  // Back to the last state that passed the checks, and keep it for inspection, unless a
  // conversion has appended particles or bonds since (the state would not fit the model).
  const bool fits = model.particles.size() == good_particles_ && model.bonds.size() == good_bonds_;
  if (have_good_ && !fits) {
    msg << "; no last good state written: elements converted into particles since the last check at step "
        << good_step_;
  } else {
    if (have_good_) {
      if (parallel_) {
        parallel_->gather(good_snapshot_);
      } else {
        restore_state(model, good_state_);
      }
      model.time = good_time_;
      model.step = good_step_;
    }
    auto last_good = with_suffix(options_.output, ".last-good.h5");
    if (root()) try {
        // The last good state comes with its forces; without one, the current state's.
        if (!have_good_) sim_.compute_forces();
        write_file(last_good, have_good_ ? good_ledger_ : sim_.ledger());
        msg << "; last good state (step " << model.step << ", t = " << model.time << " s) written to "
            << last_good.string();
      } catch (const std::exception& e) {
        msg << "; the last good state could not be written: " << e.what();
      }
  }
  if (mpi_) mpi_->barrier();
  throw InstabilityError(msg.str());
}

void Runner::check(bool force) {
  const Model& model = parallel_ ? parallel_->local() : sim_.model();
  if (!force && options_.check_every > 0 && model.step % options_.check_every != 0) return;
  check_state();
}

void Runner::check_state() {
  const Model& model = parallel_ ? parallel_->local() : sim_.model();
  const auto& ids = sim_.model().particles.id;  // global order, on every rank
  auto describe = [&](std::int64_t i, const Vec3& v) {
    return "particle index " + std::to_string(i) + ", id " + std::to_string(ids[static_cast<std::size_t>(i)]) +
           ", velocity " + format_vec(v);
  };
  const auto& node_ids = sim_.model().mesh.node_id;
  auto describe_node = [&](std::int64_t n) {
    return "node index " + std::to_string(n) + ", id " + std::to_string(node_ids[static_cast<std::size_t>(n)]);
  };
  // The particle (or, in a model of nodes alone, the node) of largest m |v|^2.
  auto fastest = [&]() -> std::string {
    if (parallel_) {
      if (!ids.empty()) {
        std::int64_t worst = parallel_->fastest();
        return "fastest " + describe(worst, parallel_->particle_state(worst).second);
      }
      if (node_ids.empty()) return "nothing moves";
      std::int64_t worst = parallel_->fastest_node();
      return "fastest " + describe_node(worst) + ", velocity " + format_vec(parallel_->node_state(worst).second);
    }
    const auto& p = model.particles;
    const auto& m = model.mesh;
    const bool nodes = p.size() == 0;
    const std::size_t count = nodes ? m.node_count() : p.size();
    if (count == 0) return "nothing moves";
    std::size_t worst = 0;
    double worst_e = -1;
    for (std::size_t i = 0; i < count; ++i) {
      double e = nodes ? m.node_mass[i] * m.node_velocity[i].squaredNorm() : p.mass[i] * p.velocity[i].squaredNorm();
      if (e > worst_e) {
        worst_e = e;
        worst = i;
      }
    }
    auto k = static_cast<std::int64_t>(worst);
    return "fastest " + (nodes ? describe_node(k) + ", velocity " + format_vec(m.node_velocity[worst])
                               : describe(k, p.velocity[worst]));
  };
  if (parallel_) {
    std::int64_t bad = parallel_->first_non_finite();
    if (bad >= 0) fail("non-finite position or velocity", describe(bad, parallel_->particle_state(bad).second));
    std::int64_t bad_node = parallel_->first_non_finite_node();
    if (bad_node >= 0) fail("non-finite position or velocity", describe_node(bad_node));
  } else {
    const auto& p = model.particles;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (!p.position[i].allFinite() || !p.velocity[i].allFinite())
        fail("non-finite position or velocity", describe(static_cast<std::int64_t>(i), p.velocity[i]));
    const auto& m = model.mesh;
    for (std::size_t n = 0; n < m.node_count(); ++n)
      if (!m.node_position[n].allFinite() || !m.node_velocity[n].allFinite())
        fail("non-finite position or velocity", describe_node(static_cast<std::int64_t>(n)));
  }
  Ledger l = ledger();
  double scale = l.kinetic;
  for (const auto& t : l.terms) scale += std::abs(t.value);
  energy_scale_ = std::max(energy_scale_, scale);
  double created = l.total() - initial_total_;
  if (!std::isfinite(created) || created > options_.energy_tolerance * std::max(energy_scale_, rounding_energy_)) {
    std::ostringstream what;
    what << "energy grew by " << created << " J, more than " << options_.energy_tolerance << " of the largest energy "
         << std::max(energy_scale_, rounding_energy_) << " J held so far";
    std::string culprit = fastest();
    fail(what.str(), culprit);
  }
  // The state that passed: kept to be written if a later check fails.
  good_ledger_ = l;
  if (parallel_) {
    good_snapshot_ = parallel_->snapshot();
  } else {
    good_state_ = copy_state(model);
  }
  have_good_ = true;
  good_particles_ = sim_.model().particles.size();  // the global model's, on every rank
  good_bonds_ = sim_.model().bonds.size();
  good_time_ = model.time;
  good_step_ = model.step;
}

RunSummary Runner::run() {
  // The stepping state: the global model, or this rank's local model in an MPI run.
  Model& model = parallel_ ? parallel_->local_model() : sim_.model();
  clock_.restart();
  const double t_end = options_.t_end;
  Activity activity("running the model from t = " + log::format_quantity(model.time, "s") + " to " +
                    log::format_quantity(t_end, "s") + " for " + options_.output.string());
  {
    const Model& m = sim_.model();  // the global model, on every rank
    double mass = 0;
    for (double x : m.particles.mass) mass += x;
    for (double x : m.mesh.node_mass) mass += x;
    for (double x : m.masspoints.mass) mass += x;
    rounding_energy_ = 0.5 * mass * rounding_speed * rounding_speed;
  }
  if (!restored_) {
    if (parallel_) {
      parallel_->apply_prescribed_velocities();
      parallel_->compute_forces();
    } else {
      sim_.apply_prescribed_velocities();
      sim_.compute_forces();
    }
    initial_total_ = ledger().total();
    next_output_ = options_.output_every > 0 ? next_multiple(model.time, options_.output_every) : t_end;
    next_probe_ = options_.probe_every > 0 ? next_multiple(model.time, options_.probe_every) : t_end;
    next_checkpoint_ = options_.checkpoint_every > 0 ? next_multiple(model.time, options_.checkpoint_every) : t_end;
    steps_before_ = model.step;
    // A requested dt above the stable one is refused here (exit 2).
    (void)(parallel_ ? parallel_->choose_dt() : sim_.choose_dt());
    record();
  } else {
    steps_before_ = model.step;
  }
  check(true);
  std::int64_t first_step = model.step;
  log::Progress progress(options_.provenance.tool.empty() ? "run" : options_.provenance.tool, t_end);
  dt_min_ = std::numeric_limits<double>::infinity();
  dt_max_ = 0;
  double first_dt = 0;
  while (model.time < t_end) {
    double dt = next_dt();
    // A step that has collapsed to a millionth of the first one will not reach t_end: a state
    // no bound can step (a vanishing mass or a contact driven through), never a long run.
    if (first_dt == 0) first_dt = dt;
    if (dt < collapsed_step * first_dt) {
      check(true);  // a diverging state is reported as such, naming its particle or node
      std::ostringstream what;
      what << "the time step fell to " << log::format_quantity(dt, "s") << ", below " << collapsed_step
           << " of this run's first step " << log::format_quantity(first_dt, "s");
      fail(what.str(), "bound by " + next_bound_);
    }
    dt_min_ = std::min(dt_min_, dt);
    dt_max_ = std::max(dt_max_, dt);
    // The last step lands on t_end; a remainder below a thousandth of dt is absorbed.
    if (model.time + dt * 1.001 >= t_end) dt = t_end - model.time;
    dt_last_ = dt;
    auto& bound = bounds_[next_bound_];
    ++bound.first;
    bound.second += dt;
    if (parallel_) {
      // An effect that fails inside the step (an inverted element without erosion) fails on
      // the ranks that hold the element only: the others would wait in the next collective.
      try {
        parallel_->step(dt);
      } catch (const InstabilityError& e) {
        log::error(e.what());
        mpi_->abort(static_cast<int>(ExitCode::instability));
      }
    } else {
      sim_.step(dt);
    }
    if (model.time >= t_end) model.time = t_end;
    check(false);
    bool at_end = model.time >= t_end;
    if (options_.output_every > 0 && model.time >= next_output_ * (1.0 - 1e-12) && !at_end) {
      check(true);
      record();
      next_output_ = next_multiple(model.time, options_.output_every);
    }
    if (options_.probe_every > 0 && model.time >= next_probe_ * (1.0 - 1e-12) && !at_end) {
      if (probed_step_ != model.step) probe();
      next_probe_ = next_multiple(model.time, options_.probe_every);
    }
    if (options_.checkpoint_every > 0 && model.time >= next_checkpoint_ * (1.0 - 1e-12) && !at_end) {
      check(true);
      next_checkpoint_ = next_multiple(model.time, options_.checkpoint_every);
      Ledger l = ledger();
      sync();
      next_stable_dt_ = parallel_ ? parallel_->stable_dt() : sim_.stable_dt();
      next_stable_bound_ = last_bound();
      write_file(options_.checkpoint, l);
    }
    std::ostringstream detail;
    detail << "step " << model.step << "  dt " << dt;
    progress.update(model.time, detail.str());
  }
  progress.finish();
  check(true);
  int final_row = root() && (history_.rows() == 0 || history_.values[0].back() != model.time) ? 1 : 0;
  if (mpi_) final_row = mpi_->max(final_row);
  if (final_row) record();
  Ledger final_ledger = ledger();
  sync();
  next_stable_dt_ = parallel_ ? parallel_->stable_dt() : sim_.stable_dt();
  next_stable_bound_ = last_bound();
  write_file(options_.output, final_ledger);

  RunSummary summary;
  summary.steps = model.step - first_step;
  summary.wall_seconds = clock_.seconds();
  summary.dt_min = summary.steps > 0 ? dt_min_ : 0.0;
  summary.dt_max = dt_max_;
  summary.dt_last = dt_last_;
  // Of the whole model (the local one of a rank holds its share and its ghosts).
  const Model& whole = sim_.model();
  double points = static_cast<double>(whole.particles.size() + whole.mesh.node_count());
  summary.mass_point_steps_per_second =
      summary.wall_seconds > 0 ? points * static_cast<double>(summary.steps) / summary.wall_seconds : 0.0;
  summary.ledger = final_ledger;

  std::ostringstream msg;
  msg << "done: " << summary.steps << " steps to t = " << log::format_quantity(model.time, "s") << " in "
      << log::format_duration(summary.wall_seconds) << " (dt " << log::format_quantity(summary.dt_min, "s") << " .. "
      << log::format_quantity(summary.dt_max, "s") << ", " << static_cast<long long>(summary.mass_point_steps_per_second)
      << " mass-point steps/s)";
  log::info(msg.str());
  if (!bounds_.empty()) {
    std::int64_t all = 0;
    double covered = 0;
    for (const auto& [label, b] : bounds_) all += b.first, covered += b.second;
    std::ostringstream set;
    set << "  time step set by:";
    const char* sep = " ";
    for (const auto& [label, b] : bounds_) {
      set << sep << label << ' ' << std::fixed << std::setprecision(1)
          << 100.0 * static_cast<double>(b.first) / static_cast<double>(all) << " % of the steps ("
          << 100.0 * b.second / covered << " % of the time)";
      sep = ", ";
    }
    log::info(set.str());
  }
  for (const auto& t : parallel_ ? parallel_->timings() : sim_.timings())
    log::info("  " + t.name + ": " + log::format_duration(t.seconds));
  log::info("  ledger and checks: " + log::format_duration(ledger_seconds_));
  std::ostringstream energy;
  energy << "  energy: kinetic " << summary.ledger.kinetic << " J";
  for (const auto& t : summary.ledger.terms) energy << ", " << t.name << ' ' << t.value << " J";
  energy << ", balance " << summary.ledger.total() - initial_total_ << " J";
  for (const auto& c : summary.ledger.counters) {
    energy << ", " << c.name << ' ';
    if (c.exact)
      energy << c.value;
    else
      energy << static_cast<long long>(c.value);
  }
  log::info(energy.str());
  log::info("  wrote " + options_.output.string());
  return summary;
}

}  // namespace shard
