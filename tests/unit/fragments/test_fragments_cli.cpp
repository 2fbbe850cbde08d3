// shard-fragments as a user runs it: a good file gives a complete output; empty,
// truncated, wrong-version and incomplete files exit 2 naming the file and the dataset.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>

#include "io/model_io.hpp"
#include "synthetic.hpp"

using namespace shard;
using namespace shard::testing;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  auto dir = fs::temp_directory_path() / ("shard-test-fragments-cli-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

struct Run {
  int code;
  std::string stderr_text;
};

Run run_tool(const std::string& arguments) {
  auto err = scratch("stderr.txt");
  std::string command = std::string(SHARD_FRAGMENTS_EXE) + " " + arguments + " 2> " + err.string() + " > /dev/null";
  int status = std::system(command.c_str());
  std::ifstream in(err);
  std::stringstream text;
  text << in.rdbuf();
  return {WEXITSTATUS(status), text.str()};
}

Model sample_model() {
  Model m = empty_model();
  add_block(m, 6, 4, 4, 1e-3, Vec3::Zero());
  cut(m, Vec3::UnitX(), 2.5e-3);
  return m;
}

// `effects`: the /run@effects of the run that wrote the file (none: a model no runner stepped).
void write_file(const fs::path& path, const Model& m, std::int64_t version = io::format_version,
                const std::vector<std::string>& effects = {}) {
  auto f = h5::File::create(path);
  io::write_header(f, {"impact", "test", {}}, m.scene_text);
  if (version != io::format_version) f.set_attr("/", "format_version", version);
  io::write_model(f, m);
  if (!effects.empty()) {
    if (!f.exists("/run")) f.create_group("/run");
    f.set_attr("/run", "effects", effects);
  }
}

}  // namespace

TEST(FragmentsCli, WritesCompleteOutputWithCatalogueAndDebris) {
  auto in = scratch("impact.h5"), out = scratch("fragments.h5"), csv = scratch("fragments.csv");
  fs::remove(out);
  write_file(in, sample_model());
  auto run = run_tool(in.string() + " -o " + out.string() + " --csv " + csv.string() + " --quiet");
  ASSERT_EQ(run.code, 0) << run.stderr_text;
  auto f = io::open_shard_file(out);
  EXPECT_EQ(io::check_header(f), "fragments");
  auto parents = f.attr_strings("/", "parents");
  ASSERT_EQ(parents.size(), 1u);
  EXPECT_EQ(parents[0], in.string() + " " + h5::sha256_file(in));
  EXPECT_EQ(f.attr_int("/fragments", "count"), 2);
  Model back = io::read_model(f);  // the output is still a complete model
  EXPECT_EQ(back.particles.size(), 96u);
  ASSERT_EQ(back.masspoints.size(), 96u);
  auto n = f.read<std::int64_t>("/fragments/n_particles");
  EXPECT_EQ(n, (std::vector<std::int64_t>{48, 48}));  // 3×4×4 on either side of the cut
  auto fragment = f.read<Index>("/masspoints/fragment");
  EXPECT_EQ(fragment[0], fragment[1]);
  EXPECT_NE(fragment[0], fragment[5]);
  std::ifstream table(csv);
  std::string line;
  int lines = 0;
  while (std::getline(table, line)) ++lines;
  EXPECT_EQ(lines, 3);  // header + 2 fragments
}

TEST(FragmentsCli, CataloguesTheMeshWhereTheRunMovedIt) {
  // The block of two 48-particle halves beside an FEM bar of five elements whose middle one
  // eroded. Written by a run without FEM effects (the DEM stage, whose FEM bodies wait for the
  // plate stage), the mesh is left out: two fragments, every node labelled -1. Written by one
  // that moved the mesh (its /run@effects hold fem_elastic), the bar's two pieces join them.
  Model m = sample_model();
  add_bar_mesh(m, 5, 1e-3, Vec3(0, 0, -3e-3));
  m.mesh.eroded[2] = 1;
  for (bool moved : {false, true}) {
    auto in = scratch(moved ? "couple.h5" : "impact.h5"), out = scratch("fragments.h5");
    fs::remove(out);
    write_file(in, m, io::format_version,
               moved ? std::vector<std::string>{"fem_elastic", "bonds"} : std::vector<std::string>{"bonds"});
    auto run = run_tool(in.string() + " -o " + out.string());
    ASSERT_EQ(run.code, 0) << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find("was not moved") != std::string::npos, !moved) << run.stderr_text;
    auto f = io::open_shard_file(out);
    auto nodes = f.read<Index>("/fragments/node_fragment");
    ASSERT_EQ(nodes.size(), 24u);
    if (!moved) {
      EXPECT_EQ(f.attr_int("/fragments", "count"), 2);
      EXPECT_TRUE(std::all_of(nodes.begin(), nodes.end(), [](Index k) { return k == -1; }));
    } else {
      EXPECT_EQ(f.attr_int("/fragments", "count"), 4);
      auto elements = f.read<std::int64_t>("/fragments/n_elements");
      EXPECT_EQ(std::accumulate(elements.begin(), elements.end(), std::int64_t{0}), 4);
      EXPECT_TRUE(std::all_of(nodes.begin(), nodes.end(), [](Index k) { return k >= 0; }));
    }
  }
}

TEST(FragmentsCli, VersionAndUsage) {
  EXPECT_EQ(run_tool("--version").code, 0);
  EXPECT_EQ(run_tool("").code, 2);  // input and -o are required
  EXPECT_EQ(run_tool("a.h5 -o b.h5 --bogus").code, 2);
}

TEST(FragmentsCli, EmptyFileExitsTwoNamingTheFile) {
  auto in = scratch("empty.h5");
  std::ofstream(in).close();
  auto run = run_tool(in.string() + " -o " + scratch("out.h5").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.stderr_text.find(in.string()), std::string::npos) << run.stderr_text;
  EXPECT_FALSE(fs::exists(scratch("out.h5")));
}

TEST(FragmentsCli, TruncatedFileExitsTwo) {
  auto good = scratch("good.h5"), in = scratch("truncated.h5");
  write_file(good, sample_model());
  fs::copy_file(good, in, fs::copy_options::overwrite_existing);
  fs::resize_file(in, fs::file_size(good) / 2);
  auto run = run_tool(in.string() + " -o " + scratch("out.h5").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.stderr_text.find(in.string()), std::string::npos) << run.stderr_text;
}

TEST(FragmentsCli, WrongFormatVersionExitsTwo) {
  auto in = scratch("v2.h5");
  write_file(in, sample_model(), 2);
  auto run = run_tool(in.string() + " -o " + scratch("out.h5").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.stderr_text.find(in.string()), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("format_version 2"), std::string::npos) << run.stderr_text;
}

TEST(FragmentsCli, MissingDatasetExitsTwoNamingIt) {
  auto in = scratch("nomass.h5");
  write_file(in, sample_model());
  {
    hid_t id = H5Fopen(in.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(id, 0);
    H5Ldelete(id, "/particles/mass", H5P_DEFAULT);
    H5Fclose(id);
  }
  auto run = run_tool(in.string() + " -o " + scratch("out.h5").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.stderr_text.find(in.string()), std::string::npos) << run.stderr_text;
  EXPECT_NE(run.stderr_text.find("/particles/mass"), std::string::npos) << run.stderr_text;
}

TEST(FragmentsCli, ModelWithoutParticlesExitsTwo) {
  auto in = scratch("noparticles.h5");
  write_file(in, empty_model());
  auto run = run_tool(in.string() + " -o " + scratch("out.h5").string());
  EXPECT_EQ(run.code, 2);
  EXPECT_NE(run.stderr_text.find("/particles/position"), std::string::npos) << run.stderr_text;
}

TEST(FragmentsCli, RefusesToOverwriteItsInput) {
  auto in = scratch("self.h5");
  write_file(in, sample_model());
  auto before = h5::sha256_file(in);
  auto run = run_tool(in.string() + " -o " + in.string());
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(h5::sha256_file(in), before);
}
