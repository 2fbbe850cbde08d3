// Unit tests of lib/coupling: hex8 shape functions and their inverse, the /coupling group
// round trip, and the momentum bookkeeping of the coupling effect.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "../../verification/couple_wave_model.hpp"
#include "core/error.hpp"
#include "coupling/coupling_effect.hpp"
#include "coupling/scene_key.hpp"
#include "coupling/shape.hpp"
#include "dem/bonds.hpp"
#include "engine/registry.hpp"
#include "engine/runner.hpp"
#include "engine/simulation.hpp"
#include "fem/fem_elastic.hpp"
#include "io/model_io.hpp"
#include "io/scene.hpp"

namespace shard::coupling {
namespace {

Mesh distorted_element() {
  Mesh m;
  m.resize_nodes(8);
  for (std::size_t a = 0; a < 8; ++a) {
    const auto& c = fem::hex8_natural[a];
    m.node_position[a] = Vec3(1e-3 * (1 + c[0]) + 1e-4 * c[1] * c[2], 1.2e-3 * (1 + c[1]) + 2e-4 * c[0],
                              0.9e-3 * (1 + c[2]) - 1e-4 * c[0] * c[1]);
  }
  m.resize_elements(1);
  m.hex8[0] = {0, 1, 2, 3, 4, 5, 6, 7};
  return m;
}

TEST(Hex8Shape, PartitionOfUnityAndNodalValues) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    auto n = hex8_shape({u(rng), u(rng), u(rng)});
    double sum = 0;
    for (double v : n) sum += v;
    EXPECT_NEAR(sum, 1.0, 1e-15);  // partition of unity, exact up to round-off
  }
  for (std::size_t a = 0; a < 8; ++a) {
    auto n = hex8_shape(fem::hex8_natural[a]);
    for (std::size_t b = 0; b < 8; ++b) EXPECT_DOUBLE_EQ(n[b], a == b ? 1.0 : 0.0);
  }
}

TEST(Hex8Shape, InverseMapRecoversNaturalCoordinates) {
  Mesh m = distorted_element();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 20; ++k) {
    Xi xi{u(rng), u(rng), u(rng)};
    auto back = hex8_natural_coordinates(m, 0, hex8_point(m, 0, xi));
    ASSERT_TRUE(back.has_value());
    for (int d = 0; d < 3; ++d) EXPECT_NEAR((*back)[d], xi[d], 1e-10);  // Newton to 1e-12 of the size
  }
  EXPECT_FALSE(hex8_natural_coordinates(m, 0, Vec3(5e-3, 0, 0)).has_value());
}

TEST(CouplingIo, RoundTripIsExact) {
  couple_test::WaveBlock block;
  block.variant = CouplingVariant::c;
  block.refine = 2;
  block.width = 2;
  Model written = couple_test::wave_model(block);
  written.coupling.interfaces[0].conversion = true;
  written.coupling.interfaces[0].conversion_min = Vec3(0, -1, -1);
  written.coupling.node_reference = written.mesh.node_position;
  written.coupling.converted.assign(written.mesh.element_count(), 0);
  written.coupling.converted[3] = 1;
  written.coupling.hybrid_particle = {0};
  written.coupling.hybrid_node = {5};
  written.coupling.hybrid_interface = {0};
  auto path = std::filesystem::temp_directory_path() / "shard-test-coupling-io.h5";
  {
    auto f = h5::File::create(path);
    io::write_header(f, {"model", "test", {}}, "version: 1\n");
    io::write_model(f, written);
  }
  auto f = h5::File::open_read(path);
  Model read = io::read_model(f);
  const auto& a = written.coupling;
  const auto& b = read.coupling;
  ASSERT_EQ(b.interfaces.size(), 1u);
  EXPECT_EQ(b.interfaces[0].name, "wave");
  EXPECT_EQ(b.interfaces[0].variant, CouplingVariant::c);
  EXPECT_TRUE(b.interfaces[0].conversion);
  EXPECT_EQ(b.interfaces[0].conversion_min, a.interfaces[0].conversion_min);
  EXPECT_TRUE(std::isinf(b.interfaces[0].conversion_max[0]));
  EXPECT_EQ(b.hybrid_particle, a.hybrid_particle);
  EXPECT_EQ(b.hybrid_node, a.hybrid_node);
  EXPECT_EQ(b.virtuals.particle, a.virtuals.particle);
  EXPECT_EQ(b.virtuals.element, a.virtuals.element);
  EXPECT_EQ(b.virtuals.xi, a.virtuals.xi);
  EXPECT_EQ(b.virtuals.interface, a.virtuals.interface);
  EXPECT_EQ(b.node_reference, a.node_reference);
  EXPECT_EQ(b.converted, a.converted);
  EXPECT_GT(b.virtuals.size(), 0u);
}

TEST(CouplingIo, VirtualOutsideItsElementIsRejected) {
  couple_test::WaveBlock block;
  block.variant = CouplingVariant::c;
  block.refine = 2;
  Model m = couple_test::wave_model(block);
  m.coupling.virtuals.xi[0][1] = 1.5;
  auto path = std::filesystem::temp_directory_path() / "shard-test-coupling-bad.h5";
  {
    auto f = h5::File::create(path);
    io::write_header(f, {"model", "test", {}}, "version: 1\n");
    io::write_model(f, m);
  }
  auto f = h5::File::open_read(path);
  EXPECT_THROW(io::read_model(f), InputError);
}

// Mass is counted once: FEM lumped masses plus DEM tributary masses of variants (a) and (b),
// FEM node masses plus virtual masses taken from them in (c), equal rho V of the whole bar.
TEST(CouplingMass, NoMassCountedTwice) {
  for (auto variant : {CouplingVariant::a, CouplingVariant::b, CouplingVariant::c}) {
    couple_test::WaveBlock block;
    block.variant = variant;
    block.refine = variant == CouplingVariant::a ? 1 : 2;
    block.width = 2;
    Model m = couple_test::wave_model(block);
    double mass = 0;
    for (double v : m.particles.mass) mass += v;
    for (double v : m.mesh.node_mass) mass += v;
    double expected = m.materials[0].density * block.length * std::pow(block.width * block.h, 2);
    EXPECT_NEAR(mass, expected, 1e-12 * expected);  // round-off of a few thousand sums
    for (double v : m.mesh.node_mass) EXPECT_GT(v, 0.0);
  }
}

// Momentum of the coupled system changes only by the external (prescribed) forces: with no
// boundary condition, it is conserved to round-off while the bar rings.
TEST(CouplingEffect, ConservesMomentumAndMovesTiedPointsWithTheMesh) {
  for (auto variant : {CouplingVariant::a, CouplingVariant::b, CouplingVariant::c}) {
    couple_test::WaveBlock block;
    block.variant = variant;
    block.refine = variant == CouplingVariant::a ? 1 : 2;
    block.width = 1;
    Model m = couple_test::wave_model(block);
    m.boundary.clear();
    std::mt19937 rng(11);
    std::normal_distribution<double> kick(0, 5.0);
    for (auto& v : m.mesh.node_velocity) v = Vec3(kick(rng), kick(rng), kick(rng));
    for (auto& v : m.particles.velocity) v = Vec3(kick(rng), kick(rng), kick(rng));
    std::vector<std::unique_ptr<Effect>> effects;
    effects.push_back(std::make_unique<dem::BondsEffect>(m));
    effects.push_back(std::make_unique<fem::FemElastic>(m));
    auto tie = std::make_unique<CouplingEffect>(m);  // places tied particles on the mesh
    effects.push_back(std::move(tie));
    Simulation sim(m, std::move(effects));
    Vec3 p0 = sim.ledger().momentum;
    double scale = 0;
    for (std::size_t i = 0; i < m.particles.size(); ++i) scale += m.particles.mass[i] * m.particles.velocity[i].norm();
    sim.compute_forces();
    double dt = sim.choose_dt();
    for (int k = 0; k < 200; ++k) sim.step(dt);
    Vec3 p1 = sim.ledger().momentum;
    EXPECT_LT((p1 - p0).norm(), 1e-10 * scale) << "variant " << static_cast<int>(variant);  // round-off
    auto table = tie_table(m);
    for (std::size_t s = 0; s < table.particle.size(); ++s) {
      Vec3 x = Vec3::Zero();
      for (auto e = static_cast<std::size_t>(table.offset[s]); e < static_cast<std::size_t>(table.offset[s + 1]); ++e)
        x += table.weight[e] * m.mesh.node_position[static_cast<std::size_t>(table.node[e])];
      EXPECT_LT((x - m.particles.position[static_cast<std::size_t>(table.particle[s])]).norm(), 1e-15);
    }
  }
}

// A coupled run stopped half-way and restarted from its output ends in the state of the run
// that went through in one go: /coupling, the tied particles and the effects' state survive
// the file (elastic effects, whose state is all in the model).
TEST(CouplingRestart, RestartedRunMatchesTheStraightRun) {
  couple_test::WaveBlock block;
  block.variant = CouplingVariant::c;
  block.refine = 2;
  block.width = 2;
  auto dir = std::filesystem::temp_directory_path() / "shard-test-coupling-restart";
  std::filesystem::create_directories(dir);
  auto run = [&](Model& model, const std::filesystem::path& out, double t_end, const h5::File* from) {
    model.run.effects = {"bonds", "fem_elastic", "hourglass", "coupling"};
    Simulation sim(model, create_effects(model, select_effects(model)));
    RunOptions options;
    options.output = out;
    options.t_end = t_end;
    options.provenance = {"coupled", "test", {}};
    Runner runner(sim, options);
    if (from) runner.restore(*from);
    runner.run();
  };
  Model straight = couple_test::wave_model(block);
  run(straight, dir / "straight.h5", 0.8e-6, nullptr);
  Model first = couple_test::wave_model(block);
  run(first, dir / "first.h5", 0.4e-6, nullptr);
  auto file = io::open_shard_file(dir / "first.h5");
  Model resumed = io::read_model(file);
  EXPECT_EQ(resumed.coupling.virtuals.size(), straight.coupling.virtuals.size());
  run(resumed, dir / "resumed.h5", 0.8e-6, &file);
  ASSERT_EQ(resumed.particles.size(), straight.particles.size());
  double worst = 0;
  for (std::size_t i = 0; i < straight.particles.size(); ++i)
    worst = std::max(worst, (resumed.particles.velocity[i] - straight.particles.velocity[i]).norm());
  for (std::size_t n = 0; n < straight.mesh.node_count(); ++n)
    worst = std::max(worst, (resumed.mesh.node_velocity[n] - straight.mesh.node_velocity[n]).norm());
  // The runner ends each leg exactly on its t_end, so the step sequences differ after the
  // break: the states agree to the time-discretization error (1.4e-5 v0 observed), while a
  // lost tie, mass or force would show as a difference of order v0.
  EXPECT_LT(worst, 1e-3 * block.v0);
}

// The scene's conversion key for variants (a) and (b): conversion.seeds defaults to the element
// size over the particle spacing (the DEM body's node lattice) and any other value is refused
// with an InputError naming the key; variant (c) keeps its default of 2.
TEST(CouplingScene, NodeLatticeConversionSeeds) {
  std::ifstream in(std::string(SHARD_SOURCE_DIR) + "/data/scenes/wave_b.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str(), plain = "variant: b}";
  ASSERT_NE(text.find(plain), std::string::npos);
  auto parse = [&](const std::string& coupling) {
    std::string edited = text;
    edited.replace(edited.find(plain), plain.size(), coupling);
    io::Scene scene = io::parse_scene_text(edited, "wave_b.yaml");
    Model model;
    model.bodies = {Body{"fem_half", Method::fem, 0, 0.08e-3, Vec3::Zero(), 0, std::nullopt},
                    Body{"dem_half", Method::dem, 0, 0.04e-3, Vec3::Zero(), 0, std::nullopt}};
    parse_coupling_key(*scene.coupling, model);
    return model.coupling.interfaces.at(0);
  };
  EXPECT_EQ(parse("variant: b, conversion: true}").conversion_seeds, 2);             // h / s
  EXPECT_EQ(parse("variant: b, conversion: {seeds: 2}}").conversion_seeds, 2);
  EXPECT_THROW(parse("variant: b, conversion: {seeds: 3}}"), InputError);
  EXPECT_EQ(parse("variant: c, conversion: {seeds: 3}}").conversion_seeds, 3);
}

// Checkpoint and restart of coupled runs. The bar of the conversion tests
// (couple_conversion.cpp), squeezed by its initial velocity field, runs to 0.6 us straight and
// again stopped after a checkpoint and continued from it.
constexpr double restart_t_end = 0.6e-6;  // s

Model squeezed_bar(CouplingVariant variant, bool conversion) {
  couple_test::WaveBlock block;
  block.variant = variant;
  block.refine = variant == CouplingVariant::a ? 1 : 2;
  block.width = 2;
  Model m = couple_test::wave_model(block);
  m.materials[0].conversion_strain = 2e-3;
  m.coupling.interfaces[0].conversion = conversion;
  m.coupling.interfaces[0].conversion_seeds = block.refine;
  m.coupling.node_reference = m.mesh.node_position;
  m.coupling.converted.assign(m.mesh.element_count(), 0);
  m.boundary.clear();
  for (std::size_t n = 0; n < m.mesh.node_count(); ++n)
    m.mesh.node_velocity[n] = Vec3(-40.0 * (m.mesh.node_position[n][0] / 1.92e-3 - 1.0) + 15.0, 0, 0);
  for (auto& v : m.particles.velocity) v = Vec3(15.0, 0, 0);
  m.run.effects = {"bonds", "fem_elastic", "hourglass", "coupling"};
  if (conversion) m.run.effects.push_back("conversion");
  return m;
}

// When the runs write /history rows and checkpoints, and where the interrupted run stops
// (after its first checkpoint, before a second one).
struct RestartSchedule {
  double output_every = restart_t_end / 10;  // s; one below the time step writes a row after every step
  double checkpoint_every = 0.25e-6;         // s
  double first_leg_end = 0.3e-6;             // s
  std::string name = "scheduled";            // one directory per case: ctest runs tests side by side
};

RunOptions restart_options(const RestartSchedule& schedule, const std::filesystem::path& out, double until) {
  RunOptions o;
  o.output = out;
  o.t_end = until;
  o.output_every = schedule.output_every;
  o.checkpoint_every = schedule.checkpoint_every;
  o.provenance = {"coupled", "test", {}};
  return o;
}

std::filesystem::path restart_directory(CouplingVariant variant, bool conversion, const RestartSchedule& schedule) {
  auto dir = std::filesystem::temp_directory_path() /
             ("shard-test-coupling-checkpoint-" + std::to_string(static_cast<int>(variant)) +
              (conversion ? "-conv-" : "-") + schedule.name);
  std::filesystem::create_directories(dir);
  return dir;
}

// The uninterrupted run of the bar to restart_t_end: its final state and /history. Its
// checkpoints leave the state alone, so one straight run serves every checkpoint schedule.
struct StraightRun {
  Model bar;
  History history;
};

StraightRun straight_bar_run(CouplingVariant variant, bool conversion, const RestartSchedule& schedule) {
  StraightRun s{squeezed_bar(variant, conversion), {}};
  const auto out = restart_directory(variant, conversion, schedule) / "straight.h5";
  {
    Simulation sim(s.bar, create_effects(s.bar, select_effects(s.bar)));
    Runner(sim, restart_options(schedule, out, restart_t_end)).run();
  }
  s.history = History::read(io::open_shard_file(out));
  return s;
}

struct RestartComparison {
  bool bitwise = false;            // positions, velocities, coupling sets, every /history column
  double velocity = 0;             // largest velocity difference, m/s
  std::int64_t converted_first = 0, converted = 0;  // at the checkpoint, at the end
  bool same_sets = false;          // converted flags and tied particles identical
  std::int64_t checkpoint_step = 0;  // the step the checkpoint was written after
  double checkpoint_time = 0;        // s
  // The bound the checkpoint holds for the next step (/run/state@stable_dt) and the one the
  // restored state's force evaluation gives, s.
  double stable_dt_stored = 0, stable_dt_restored = 0;
};

// Runs the bar to its checkpoint and on from it to restart_t_end, and compares the end with
// `straight_run`, a straight run with the same output schedule.
RestartComparison restart_comparison(CouplingVariant variant, bool conversion, const RestartSchedule& schedule,
                                     const StraightRun& straight_run) {
  const auto dir = restart_directory(variant, conversion, schedule);
  const Model& straight = straight_run.bar;
  const History& a = straight_run.history;
  const auto ckpt = dir / "first.checkpoint.h5";
  {
    Model m = squeezed_bar(variant, conversion);
    Simulation sim(m, create_effects(m, select_effects(m)));
    auto o = restart_options(schedule, dir / "first.h5", schedule.first_leg_end);
    o.checkpoint = ckpt;
    Runner(sim, o).run();
  }
  auto f = io::open_shard_file(ckpt);
  Model resumed = io::read_model(f);
  RestartComparison r;
  for (auto flag : resumed.coupling.converted) r.converted_first += flag;
  r.checkpoint_step = resumed.step;
  r.checkpoint_time = resumed.time;
  r.stable_dt_stored = f.attr_double("/run/state", "stable_dt");
  {
    Simulation sim(resumed, create_effects(resumed, io::recorded_effects(f)));
    auto o = restart_options(schedule, dir / "resumed.h5", restart_t_end);
    o.checkpoint = dir / "resumed.checkpoint.h5";
    Runner runner(sim, o);
    runner.restore(f);
    r.stable_dt_restored = sim.stable_dt();
    runner.run();
  }
  for (auto flag : straight.coupling.converted) r.converted += flag;
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  r.same_sets = resumed.step == straight.step && same(resumed.coupling.converted, straight.coupling.converted) &&
                same(resumed.coupling.hybrid_particle, straight.coupling.hybrid_particle) &&
                same(resumed.coupling.support.particle, straight.coupling.support.particle) &&
                same(resumed.coupling.virtuals.particle, straight.coupling.virtuals.particle) &&
                resumed.particles.size() == straight.particles.size();
  if (!r.same_sets) return r;
  for (std::size_t i = 0; i < straight.particles.size(); ++i)
    r.velocity = std::max(r.velocity, (resumed.particles.velocity[i] - straight.particles.velocity[i]).norm());
  for (std::size_t n = 0; n < straight.mesh.node_count(); ++n)
    r.velocity = std::max(r.velocity, (resumed.mesh.node_velocity[n] - straight.mesh.node_velocity[n]).norm());
  auto b = History::read(io::open_shard_file(dir / "resumed.h5"));
  r.bitwise = same(resumed.particles.position, straight.particles.position) &&
              same(resumed.particles.velocity, straight.particles.velocity) &&
              same(resumed.mesh.node_position, straight.mesh.node_position) &&
              same(resumed.mesh.node_velocity, straight.mesh.node_velocity) && a.columns == b.columns;
  for (std::size_t c = 0; r.bitwise && c < a.columns.size(); ++c) r.bitwise = same(a.values[c], b.values[c]);
  return r;
}

// Every kind of tie, with and without conversion on both legs: the restarted run converts the
// same elements at the same steps, ties the same particles and ends bit for bit in the state
// of the straight one (positions, velocities, every /history column). Exact equality: the
// restart repeats the straight run's arithmetic, so any difference is state lost at the
// checkpoint. The checkpoint at 0.25 us falls on a step that converted nothing.
TEST(CouplingRestart, CheckpointRestartIsBitIdentical) {
  struct Case {
    CouplingVariant variant;
    bool conversion;
  };
  const Case cases[] = {{CouplingVariant::a, false}, {CouplingVariant::b, false}, {CouplingVariant::c, false},
                        {CouplingVariant::b, true},  {CouplingVariant::c, true}};
  for (const Case& k : cases) {
    SCOPED_TRACE(std::string("variant ") + "abc"[static_cast<int>(k.variant)] + (k.conversion ? ", conversion" : ""));
    const RestartSchedule schedule;
    auto r = restart_comparison(k.variant, k.conversion, schedule, straight_bar_run(k.variant, k.conversion, schedule));
    EXPECT_TRUE(r.same_sets);
    EXPECT_TRUE(r.bitwise);
    EXPECT_EQ(r.velocity, 0.0);  // largest velocity difference, m/s
    if (k.conversion) {
      EXPECT_GT(r.converted_first, 0);
      EXPECT_GT(r.converted, r.converted_first);  // conversions on both legs
    }
  }
}

// A checkpoint written on a step that converted elements: the conversion adds particles and
// bonds after the step's force evaluation, so the straight run's next step is bounded by the
// bonds of that evaluation, not yet by the new ones, and the restart takes that bound from the
// checkpoint (/run/state@stable_dt) instead of its own evaluation of the converted state. A run
// writing a /history row after every step gives the converting steps; the restart checkpoints
// exactly on the last of them (checkpoint_every = its time: the first step at or past it), whose
// checkpoint also holds the ties of earlier conversions.
TEST(CouplingRestart, CheckpointOnAConvertingStepIsBitIdentical) {
  for (auto variant : {CouplingVariant::b, CouplingVariant::c}) {
    SCOPED_TRACE(std::string("variant ") + "abc"[static_cast<int>(variant)]);
    RestartSchedule schedule;
    schedule.output_every = 1e-15;  // s, far below the ~5 ns step: a row after every step
    schedule.name = "converting-step";
    const StraightRun straight = straight_bar_run(variant, true, schedule);
    const auto& time = straight.history.column("time");
    const auto& converted = straight.history.column("converted_elements");
    ASSERT_EQ(static_cast<std::int64_t>(time.size()), straight.bar.step + 1);  // row k: the state after step k
    std::size_t last = 0;  // the last step that converted, with a step after it
    for (std::size_t k = 1; k + 1 < time.size(); ++k)
      if (converted[k] > converted[k - 1]) last = k;
    ASSERT_GT(last, 0u);
    ASSERT_GT(converted[last - 1], 0.0);  // earlier conversions, on the first leg
    schedule.checkpoint_every = time[last];
    schedule.first_leg_end = time[last + 1];  // one step past the checkpoint, before a second one
    auto r = restart_comparison(variant, true, schedule, straight);
    EXPECT_EQ(r.checkpoint_step, static_cast<std::int64_t>(last));
    EXPECT_EQ(r.checkpoint_time, time[last]);
    EXPECT_EQ(static_cast<double>(r.converted_first), converted[last]);  // the checkpoint holds that step's conversions
    // The case this covers: the converted state bounds the step differently from the last
    // force evaluation (6.8e-13 s of 5.17 ns apart for (b), 1.1e-10 s of 5.52 ns for (c)).
    EXPECT_NE(r.stable_dt_restored, r.stable_dt_stored);
    EXPECT_TRUE(r.same_sets);
    EXPECT_TRUE(r.bitwise);
    EXPECT_EQ(r.velocity, 0.0);  // largest velocity difference, m/s
  }
}

}  // namespace
}  // namespace shard::coupling
