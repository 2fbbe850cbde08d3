#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/h5.hpp"
#include "io/model_io.hpp"

using namespace shard;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  auto dir = fs::temp_directory_path() / "shard-test-io";
  fs::create_directories(dir);
  return dir / name;
}

Model small_model() {
  Model m;
  m.scene_name = "tiny";
  m.scene_text = "version: 1\n";
  m.run.t_end = 1e-6;
  m.run.effects = {"bonds", "contact"};
  Material al;
  al.name = "al";
  al.library = "Al6061-T6";
  al.density = 2703;
  al.youngs_modulus = 68.9e9;
  al.poisson_ratio = 0.33;
  al.failure_stretch = 0.03;
  al.johnson_cook = JohnsonCook{324e6, 114e6, 0.42, 0.002, 1.34, 1.0, 925, 293};
  al.johnson_cook_failure = JohnsonCookFailure{-0.77, 1.45, -0.47, 0, 1.6};
  m.materials.push_back(al);
  Body b;
  b.name = "cube";
  b.calibration = DemCalibration{"fcc", 1e-3, 1e5, 6146, 50e9, 0.25};
  m.bodies.push_back(b);
  m.particles.resize(3);
  for (int k = 0; k < 3; ++k) {
    m.particles.id[k] = k;
    m.particles.position[k] = Vec3(k * 1e-3, 0.5, -1.0);
    m.particles.mass[k] = 1e-6 * (k + 1);
    m.particles.radius[k] = 0.5e-3;
    m.particles.volume[k] = 1e-9;
  }
  m.bonds.resize(2);
  m.bonds.i = {0, 1};
  m.bonds.j = {1, 2};
  m.bonds.rest_length = {1e-3, 1e-3};
  m.bonds.stiffness = {1e5, 1e5};
  m.bonds.broken = {0, 1};
  m.boundary.push_back({"fixed", {0}, {}, Vec3(0, std::numeric_limits<double>::quiet_NaN(), 0)});
  m.tracers.push_back({"probe", Vec3(1e-3, 0.5, -1), Tracer::Target::particle, 1});
  return m;
}
}  // namespace

TEST(Hdf5, ModelRoundTripIsExact) {
  auto path = scratch("roundtrip.h5");
  Model written = small_model();
  written.run.impact_heating = 0.1;  // not exact in binary: the file keeps every bit
  {
    auto f = h5::File::create(path);
    io::write_header(f, {"model", "test", {}}, written.scene_text);
    io::write_model(f, written);
  }
  auto f = io::open_shard_file(path);
  Model read = io::read_model(f);
  EXPECT_EQ(read.scene_name, "tiny");
  EXPECT_EQ(read.run.effects, written.run.effects);
  EXPECT_EQ(read.run.impact_heating, written.run.impact_heating);
  ASSERT_EQ(read.particles.size(), 3u);
  EXPECT_EQ(read.particles.position[2], written.particles.position[2]);
  EXPECT_EQ(read.particles.mass[1], written.particles.mass[1]);
  EXPECT_EQ(read.bonds.broken, written.bonds.broken);
  ASSERT_TRUE(read.materials[0].johnson_cook);
  EXPECT_EQ(read.materials[0].johnson_cook->n, 0.42);
  ASSERT_TRUE(read.materials[0].johnson_cook_failure);
  EXPECT_EQ(read.materials[0].johnson_cook_failure->D3, -0.47);
  EXPECT_EQ(read.materials[0].johnson_cook_failure->D5, 1.6);
  EXPECT_EQ(*read.materials[0].failure_stretch, 0.03);
  EXPECT_FALSE(read.materials[0].erosion_strain);
  EXPECT_EQ(read.bodies[0].calibration->lattice, "fcc");
  EXPECT_TRUE(std::isnan(read.boundary[0].velocity.y()));
  EXPECT_EQ(read.tracers[0].index, 1);
}

TEST(Hdf5, MissingDatasetNamesFileAndDataset) {
  auto path = scratch("missing.h5");
  {
    auto f = h5::File::create(path);
    io::write_header(f, {"model", "test", {}}, "");
    f.write<double>("/particles/mass", {1.0});
  }
  auto f = io::open_shard_file(path);
  try {
    (void)f.read<Vec3>("/particles/position");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.h5"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("/particles/position"), std::string::npos);
  }
  EXPECT_THROW((void)f.read<Vec3>("/particles/mass"), InputError);  // wrong width
}

TEST(Hdf5, RejectsWrongFormatVersionAndTruncatedFiles) {
  auto path = scratch("version.h5");
  {
    auto f = h5::File::create(path);
    io::write_header(f, {"model", "test", {}}, "");
    f.set_attr("/", "format_version", std::int64_t{2});
  }
  EXPECT_THROW(io::open_shard_file(path), InputError);
  auto empty = scratch("empty.h5");
  std::ofstream(empty).close();
  EXPECT_THROW(io::open_shard_file(empty), InputError);
}

TEST(Hdf5, AtomicOutputLeavesNothingUnlessCommitted) {
  auto target = scratch("atomic.h5");
  fs::remove(target);
  {
    h5::AtomicOutput out(target);
    h5::File::create(out.temporary());
    EXPECT_TRUE(fs::exists(out.temporary()));
  }
  EXPECT_FALSE(fs::exists(target));
  {
    h5::AtomicOutput out(target);
    h5::File::create(out.temporary());
    out.commit();
  }
  EXPECT_TRUE(fs::exists(target));
  EXPECT_THROW(h5::AtomicOutput(target, {target}), InputError);
}

// FIPS 180-4 example: SHA-256("abc").
TEST(Hdf5, Sha256MatchesTheStandardVector) {
  auto path = scratch("abc.txt");
  std::ofstream(path) << "abc";
  EXPECT_EQ(h5::sha256_file(path), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  auto empty = scratch("empty.txt");
  std::ofstream(empty).close();
  EXPECT_EQ(h5::sha256_file(empty), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

// A tool stopped by SIGTERM, SIGINT or SIGHUP while writing leaves no *.partial-PID file: the
// handler removes the temporaries of the outputs being written, then the signal ends the
// process as it would have (docs/running.md, "What is never overwritten").
TEST(Hdf5, ASignalWhileWritingLeavesNoPartialFile) {
  for (int signal : {SIGTERM, SIGINT, SIGHUP}) {
    auto target = scratch("signalled-" + std::to_string(signal) + ".h5");
    pid_t pid = fork();
    if (pid == 0) {
      h5::AtomicOutput out(target);
      { auto f = h5::File::create(out.temporary()); }
      ::raise(signal);
      _exit(0);  // not reached
    }
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << signal;
    EXPECT_EQ(WTERMSIG(status), signal);
    auto partial = target;
    partial += ".partial-" + std::to_string(pid);
    EXPECT_FALSE(std::filesystem::exists(partial)) << partial;
    EXPECT_FALSE(std::filesystem::exists(target));
  }
}
