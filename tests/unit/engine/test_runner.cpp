// The run driver: output contents, the dt refusal, in-process restart identity and the
// instability stop (docs/running.md); the integrator's order of whole-model changes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "../../verification/dem_lattice.hpp"
#include "../fem/fem_fixture.hpp"
#include "core/error.hpp"
#include "engine/registry.hpp"
#include "engine/runner.hpp"
#include "io/model_io.hpp"

using namespace shard;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  auto dir = fs::temp_directory_path() / "shard-test-runner";
  fs::create_directories(dir);
  return dir / name;
}

// Two bonded fcc cubes, the upper one falling onto the lower at 200 m/s: bonds, failure
// and contact are all active.
Model two_cubes() {
  Model m;
  m.scene_name = "two-cubes";
  m.scene_text = "version: 1\nname: two-cubes\n";
  m.materials.push_back(demtest::aluminium_6061(0.02));
  double s = 1e-4;
  demtest::add_body(m, demtest::box_body("lower", "fcc", s, Vec3(0, 0, 0), Vec3(6e-4, 6e-4, 4e-4)));
  auto upper = demtest::box_body("upper", "fcc", s, Vec3(1e-4, 1e-4, 5.2e-4), Vec3(5e-4, 5e-4, 9e-4));
  upper.velocity = Vec3(0, 0, -200);
  demtest::add_body(m, upper);
  demtest::add_tracer(m, "top", Vec3(3e-4, 3e-4, 9e-4));
  m.run.dt_safety = 0.5;
  return m;
}

// VmHWM of /proc/self/status, bytes.
double resident_high_water_mark() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return 1024.0 * std::stod(line.substr(6));
  return 0.0;
}

RunOptions options_for(const fs::path& out, double t_end) {
  RunOptions o;
  o.output = out;
  o.t_end = t_end;
  o.output_every = t_end / 10;
  o.provenance = {"impact", "test_runner", {}};
  return o;
}

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

}  // namespace

TEST(Runner, WritesHistoryTracersRunAndARestartableModel) {
  Model m = two_cubes();
  auto names = select_effects(m);
  ASSERT_EQ(names, (std::vector<std::string>{"bond_failure", "bonds", "contact"}));
  Simulation sim(m, create_effects(m, names));
  auto out = scratch("history.h5");
  Runner runner(sim, options_for(out, 0.5e-6));
  const double hwm_before = resident_high_water_mark();
  auto summary = runner.run();
  EXPECT_GT(summary.steps, 10);
  EXPECT_DOUBLE_EQ(m.time, 0.5e-6);

  auto f = io::open_shard_file(out);
  Model back = io::read_model(f);
  EXPECT_EQ(back.particles.size(), m.particles.size());
  EXPECT_DOUBLE_EQ(back.time, 0.5e-6);
  auto history = History::read(f);
  // t = 0 and ten outputs (the last at t_end).
  EXPECT_EQ(history.rows(), 11u);
  for (const char* c : {"time", "kinetic", "bond_energy", "contact_energy", "dissipated", "work_boundary",
                        "broken_bonds", "balance"})
    EXPECT_NO_THROW((void)history.column(c)) << c;
  // Energy is conserved by the integrator (contact and failure booked): the balance stays
  // below 1 % of the initial kinetic energy at dt_safety 0.5 (O(dt^2) error, reference-data §4).
  double e0 = history.column("kinetic").front();
  for (double b : history.column("balance")) EXPECT_LT(std::abs(b), 0.01 * e0);
  EXPECT_EQ(f.rows("/tracers/top/time"), 11u);
  EXPECT_EQ(f.rows("/tracers/top/velocity"), 11u);
  EXPECT_EQ(f.attr_int("/run", "steps"), summary.steps);
  EXPECT_EQ(f.attr_strings("/run", "effects"), names);
  EXPECT_EQ(f.attr_doubles("/run", "effect_seconds").size(), 3u);
  EXPECT_GT(f.attr_double("/run", "particle_steps_per_second"), 0.0);
  // The high-water mark the kernel reports for this process, in bytes: at least what it was
  // before the run, at most what it is now.
  const double peak = f.attr_double("/run", "peak_resident_bytes");
  EXPECT_GE(peak, hwm_before);
  EXPECT_LE(peak, resident_high_water_mark());
  // Momentum: no external force acts, so it is the initial one to round-off.
  Vec3 p0 = history.momentum.front();
  EXPECT_LT((history.momentum.back() - p0).norm(), 1e-12 * p0.norm());
}

TEST(Runner, RefusesATimeStepAboveTheStableOne) {
  Model m = two_cubes();
  Simulation sim(m, create_effects(m, select_effects(m)));
  double stable = sim.stable_dt();
  m.run.dt = 1.01 * stable;
  Runner runner(sim, options_for(scratch("refused.h5"), 1e-7));
  try {
    runner.run();
    FAIL() << "a dt above the stable one was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::bad_input);
  }
  EXPECT_FALSE(fs::exists(scratch("refused.h5")));
}

TEST(Runner, RestartFromACheckpointIsBitIdentical) {
  const double t_end = 0.6e-6;
  Model straight = two_cubes();
  {
    Simulation sim(straight, create_effects(straight, select_effects(straight)));
    auto o = options_for(scratch("straight.h5"), t_end);
    o.checkpoint_every = 0.25e-6;
    Runner(sim, o).run();
  }
  // The same run, stopped after its first checkpoint and continued from it.
  auto ckpt = scratch("first.checkpoint.h5");
  {
    Model m = two_cubes();
    Simulation sim(m, create_effects(m, select_effects(m)));
    auto o = options_for(scratch("first.h5"), 0.3e-6);
    o.output_every = t_end / 10;  // the schedule of the uninterrupted run
    o.checkpoint_every = 0.25e-6;
    o.checkpoint = ckpt;
    Runner(sim, o).run();
  }
  auto f = io::open_shard_file(ckpt);
  Model resumed = io::read_model(f);
  EXPECT_GT(resumed.time, 0.25e-6);
  EXPECT_LT(resumed.time, 0.3e-6);
  Simulation sim(resumed, create_effects(resumed, io::recorded_effects(f)));
  auto o = options_for(scratch("resumed.h5"), t_end);
  o.checkpoint_every = 0.25e-6;
  Runner runner(sim, o);
  runner.restore(f);
  runner.run();

  EXPECT_EQ(resumed.step, straight.step);
  EXPECT_TRUE(same_bits(resumed.particles.position, straight.particles.position));
  EXPECT_TRUE(same_bits(resumed.particles.velocity, straight.particles.velocity));
  EXPECT_TRUE(same_bits(resumed.bonds.broken, straight.bonds.broken));
  auto a = History::read(io::open_shard_file(scratch("straight.h5")));
  auto b = History::read(io::open_shard_file(scratch("resumed.h5")));
  EXPECT_EQ(a.columns, b.columns);
  for (std::size_t c = 0; c < a.columns.size(); ++c) EXPECT_TRUE(same_bits(a.values[c], b.values[c])) << a.columns[c];
  // What set the step continues across the restart: the same counts as the uninterrupted run.
  auto fa = io::open_shard_file(scratch("straight.h5")), fb = io::open_shard_file(scratch("resumed.h5"));
  EXPECT_EQ(fa.attr_strings("/run", "dt_bound_labels"), fb.attr_strings("/run", "dt_bound_labels"));
  EXPECT_EQ(fa.attr_doubles("/run", "dt_bound_steps"), fb.attr_doubles("/run", "dt_bound_steps"));
}

// What set the step, per step: the two cubes at 200 m/s are held by their bonds (2/omega of
// a 0.1 mm aluminium lattice, 6.6 ns, against 0.5 R / w = 125 ns for the approach); at
// 20 km/s the approach of the two cubes, 1.25 ns, sets it until they meet. The counts cover
// every step and the times the whole run.
TEST(Runner, ReportsWhatSetTheTimeStep) {
  for (const double speed : {200.0, 20000.0}) {
    Model m = two_cubes();
    for (std::size_t i = 0; i < m.particles.size(); ++i)
      if (m.particles.velocity[i].squaredNorm() > 0) m.particles.velocity[i] = Vec3(0, 0, -speed);
    Simulation sim(m, create_effects(m, select_effects(m)));
    auto out = scratch("bounds.h5");
    const double t_end = speed > 1000 ? 2e-9 : 0.2e-6;
    auto summary = Runner(sim, options_for(out, t_end)).run();
    auto f = io::open_shard_file(out);
    const auto labels = f.attr_strings("/run", "dt_bound_labels");
    const auto steps = f.attr_doubles("/run", "dt_bound_steps"), time = f.attr_doubles("/run", "dt_bound_time");
    double all = 0, covered = 0, kinematic = 0;
    for (std::size_t k = 0; k < labels.size(); ++k) {
      all += steps[k];
      covered += time[k];
      if (labels[k] == "contact (kinematic)") kinematic = steps[k];
    }
    EXPECT_EQ(all, static_cast<double>(summary.steps));
    EXPECT_NEAR(covered, t_end, 1e-12 * t_end);
    if (speed < 1000) {
      EXPECT_EQ(labels, std::vector<std::string>{"bonds"});
    } else {
      EXPECT_EQ(kinematic, all) << "steps " << all;
    }
  }
}

TEST(Runner, StopsAnUnstableRunWithExit3AndKeepsTheLastGoodState) {
  Model m = two_cubes();
  m.run.dt_safety = 2.5;  // beyond the 2/omega_max limit: the explicit scheme diverges
  Simulation sim(m, create_effects(m, select_effects(m)));
  auto out = scratch("unstable.h5");
  fs::remove(scratch("unstable.last-good.h5"));
  Runner runner(sim, options_for(out, 2e-6));
  try {
    runner.run();
    FAIL() << "the unstable run finished";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::instability);
    std::string what = e.what();
    EXPECT_NE(what.find("step"), std::string::npos) << what;
    EXPECT_NE(what.find("particle"), std::string::npos) << what;
  }
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(scratch("unstable.last-good.h5")));
  Model good = io::read_model(io::open_shard_file(scratch("unstable.last-good.h5")));
  for (const auto& v : good.particles.velocity) ASSERT_TRUE(v.allFinite());
}

// The last good state of an unstable FEM run is that step's whole state (core/state_columns.hpp):
// node positions, velocities and forces with the element columns (plastic strain, stress,
// internal energy, the stiffness-form hourglass state), the same bits as a run stopped at that
// step holds. Rolling back positions alone and evaluating the forces again would advance the
// element state by the increment from the diverged positions.
TEST(Runner, TheLastGoodStateOfAnFemRunIsThatStepsWholeState) {
  Model m = fem::testing::box_model(fem::testing::al6061(true, true), Vec3(0, 0, 0), Vec3(4e-3, 4e-3, 2e-3), 4, 4, 2);
  m.scene_name = "struck-block";
  m.scene_text = "version: 1\nname: struck-block\n";
  m.run.hourglass = "stiffness";
  for (std::size_t a = 0; a < m.mesh.node_count(); ++a)  // crushed at 2e5 /s: yields within a step
    m.mesh.node_velocity[a] = Vec3(0, 0, -400.0 * m.mesh.node_position[a][2] / 2e-3);
  m.run.dt_safety = 1.05;  // beyond the stable step: the explicit scheme diverges within a few steps
  const Model start = m;
  Simulation sim(m, create_effects(m, select_effects(m)));
  auto out = scratch("unstable-fem.h5");
  auto last_good = scratch("unstable-fem.last-good.h5");
  fs::remove(last_good);
  RunOptions o = options_for(out, 1e-3);
  o.output_every = 0;
  o.check_every = 1;
  Runner runner(sim, o);
  EXPECT_THROW(runner.run(), InstabilityError);
  ASSERT_TRUE(fs::exists(last_good));
  Model good = io::read_model(io::open_shard_file(last_good));
  ASSERT_GT(good.step, 1);

  Model rerun = start;
  Simulation again(rerun, create_effects(rerun, select_effects(rerun)));
  again.apply_prescribed_velocities();
  again.compute_forces();
  while (rerun.step < good.step) again.step(again.choose_dt());
  EXPECT_EQ(good.time, rerun.time);
  EXPECT_TRUE(same_bits(good.mesh.node_position, rerun.mesh.node_position));
  EXPECT_TRUE(same_bits(good.mesh.node_velocity, rerun.mesh.node_velocity));
  EXPECT_TRUE(same_bits(good.mesh.plastic_strain, rerun.mesh.plastic_strain));
  EXPECT_TRUE(same_bits(good.mesh.stress, rerun.mesh.stress));
  EXPECT_TRUE(same_bits(good.mesh.internal_energy, rerun.mesh.internal_energy));
  EXPECT_TRUE(same_bits(good.mesh.hourglass_force, rerun.mesh.hourglass_force));
  auto file = io::open_shard_file(last_good);
  EXPECT_TRUE(same_bits(file.read<Vec3>("/run/state/node_force"), rerun.mesh.node_force));
  // The case exercises what it claims: the block has yielded by then.
  EXPECT_GT(*std::max_element(good.mesh.plastic_strain.begin(), good.mesh.plastic_strain.end()), 0.0);
}

namespace {

// A time-step bound that depends on the model: 1 ns per particle.
class CountBound final : public Effect {
 public:
  [[nodiscard]] std::string_view name() const override { return "count_bound"; }
  void add_forces(Model&) override {}
  [[nodiscard]] double stable_dt(const Model& model) const override {
    return 1e-9 / static_cast<double>(model.particles.size());
  }
  bool after_step(Model& model, double) override {
    seen.push_back(model.particles.size());
    return false;
  }
  std::vector<std::size_t> seen;  // particle count at each after_step
};

// Appends a particle after step 3, as a conversion appends particles.
class AppendAtStep3 final : public Effect {
 public:
  [[nodiscard]] std::string_view name() const override { return "append"; }
  void add_forces(Model&) override {}
  [[nodiscard]] bool changes_whole_model() const override { return true; }
  [[nodiscard]] bool change_due(const Model& model) const override { return model.step == 3; }
  bool after_step(Model& model, double) override {
    if (!change_due(model)) return false;
    const std::size_t i = model.particles.size();
    model.particles.resize(i + 1);
    model.particles.mass[i] = 1.0;
    model.particles.force.resize(i + 1, Vec3::Zero());
    return true;
  }
};

}  // namespace

// A whole-model change (Effect::changes_whole_model) comes after every other effect's
// after_step, and the step after it takes the stable step found before the change (the
// effects see new particles only at their next force evaluation; docs/parallel.md). The
// bounds below are exact: 1 ns / N.
TEST(Simulation, AWholeModelChangeComesLastAndKeepsTheStableStepFoundBeforeIt) {
  Model m;
  m.particles.resize(4);
  for (std::size_t i = 0; i < 4; ++i) m.particles.mass[i] = 1.0;
  std::vector<std::unique_ptr<Effect>> effects;
  effects.push_back(std::make_unique<AppendAtStep3>());  // first in the table, applied last
  effects.push_back(std::make_unique<CountBound>());
  auto* bound = static_cast<CountBound*>(effects.back().get());
  Simulation sim(m, std::move(effects));
  sim.compute_forces();
  for (int k = 0; k < 2; ++k) EXPECT_FALSE(sim.step(1e-12));
  EXPECT_DOUBLE_EQ(sim.stable_dt(), 0.25e-9);
  EXPECT_TRUE(sim.step(1e-12));  // step 3: the particle is appended
  EXPECT_EQ(m.particles.size(), 5u);
  EXPECT_EQ(bound->seen.back(), 4u);  // the other effects' after_step saw the state before
  EXPECT_DOUBLE_EQ(sim.stable_dt(), 0.25e-9);  // found before the change
  EXPECT_FALSE(sim.step(1e-12));
  EXPECT_DOUBLE_EQ(sim.stable_dt(), 0.2e-9);  // the changed model's own bound again
}

namespace {

// A bound that halves at every step, as a contact driven ever deeper or a vanishing mass
// would make it: 1 ns, 0.5 ns, 0.25 ns, ...
class HalvingBound final : public Effect {
 public:
  [[nodiscard]] std::string_view name() const override { return "halving_bound"; }
  void add_forces(Model&) override {}
  [[nodiscard]] double stable_dt(const Model& model) const override {
    return 1e-9 * std::ldexp(1.0, -static_cast<int>(model.step));
  }
};

}  // namespace

// A run whose step collapses below a millionth of its first stops with exit 3 and names the
// bound, after 2^20 > 10^6 halvings: 20 steps, not an endless loop towards t_end.
TEST(Runner, StopsARunWhoseTimeStepCollapsesAndNamesTheBound) {
  Model m = two_cubes();
  std::vector<std::unique_ptr<Effect>> effects;
  effects.push_back(std::make_unique<HalvingBound>());
  Simulation sim(m, std::move(effects));
  auto out = scratch("collapsed.h5");
  Runner runner(sim, options_for(out, 1e-3));
  try {
    runner.run();
    FAIL() << "the run with a collapsing step finished";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::instability);
    std::string what = e.what();
    EXPECT_NE(what.find("time step fell to"), std::string::npos) << what;
    EXPECT_NE(what.find("halving_bound"), std::string::npos) << what;
  }
  EXPECT_EQ(m.step, 20);  // 20 steps ran; the next one's bound, 2^-20 of the first, is below the floor
  EXPECT_FALSE(fs::exists(out));
}

namespace {

// A stored energy that grows by 1e-18 J a step in a model at rest: rounding, as a lattice at
// rest holds ~1e-16 J from the rounding of its rest lengths; 1 J a step: a blow-up.
class CreepingEnergy final : public Effect {
 public:
  explicit CreepingEnergy(double per_step) : per_step_(per_step) {}
  [[nodiscard]] std::string_view name() const override { return "creeping"; }
  void add_forces(Model&) override {}
  [[nodiscard]] double stable_dt(const Model&) const override { return 1e-9; }
  void report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>&) const override {
    terms.push_back({"creeping_energy", per_step_ * static_cast<double>(model.step), EnergyTerm::Kind::stored});
  }

 private:
  double per_step_;
};

Model cubes_at_rest() {
  Model m = two_cubes();
  for (auto& v : m.particles.velocity) v = Vec3::Zero();
  return m;
}

}  // namespace

// Energy created at the level of rounding in a model at rest is not an instability; the same
// run creating energy far above the kinetic energy of its mass at 1 mm/s (about 3e-13 J for
// these 0.55 mg) is.
TEST(Runner, RoundingInAModelAtRestIsNoInstability) {
  for (double per_step : {1e-18, 1.0}) {
    Model m = cubes_at_rest();
    std::vector<std::unique_ptr<Effect>> effects;
    effects.push_back(std::make_unique<CreepingEnergy>(per_step));
    Simulation sim(m, std::move(effects));
    Runner runner(sim, options_for(scratch("at-rest.h5"), 100e-9));
    if (per_step < 1e-12) {
      EXPECT_NO_THROW(runner.run());
      continue;
    }
    try {
      runner.run();
      FAIL() << "energy created at 1 J a step passed";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::instability);
    }
  }
}
