// shard-plate end to end: model.h5 + fragments.h5 in, plate.h5 with /damage out (ballistic
// flight to the plate, perforation, VTK series, restart), and the hard cases of the issue:
// elements crushed to inversion, bad input (10 000 mass points at 7 km/s on a plate one
// element thick: fem_plate_cloud, label slow). Exit codes as DESIGN.md §4.3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "core/error.hpp"
#include "fem_plate_tool.hpp"
#include "engine/simulation.hpp"
#include "fem/erosion.hpp"
#include "fem/fem_elastic.hpp"
#include "fem/hourglass.hpp"
#include "io/h5.hpp"
#include "io/model_io.hpp"

namespace fs = std::filesystem;

namespace shard::fem {
namespace {

using namespace testing;

TEST(FemPlateTool, SphereFromAfarPerforatesAndTheRunRestartsBitIdentical) {
  fs::path dir = work_dir("sphere");
  write_file(dir / "model.h5", plate(4), "model");
  // One 1 mm steel sphere 50 mm in front of the plate at 5 km/s: about 10 us of free flight.
  write_file(dir / "fragments.h5", debris(1, 5000, 50e-3, 0, 0.5e-3, 7830), "fragments");
  std::string common = (dir / "model.h5").string() + " --debris " + (dir / "fragments.h5").string();
  // One checkpoint, at 10.6 us: halfway through the 9.8 .. 11.5 us run, while the sphere is
  // inside the plate (plasticity, EOS, viscosity, erosion and mass-point contact all acting).
  const std::string schedule = " --t-end '11.5 us' --output-every '0.25 us' --checkpoint-every '10.6 us'";
  ASSERT_EQ(run_tool(common + " -o " + (dir / "plate.h5").string() + schedule + " --vtk " + (dir / "vtk").string()), 0);
  ASSERT_TRUE(fs::exists(dir / "plate.h5"));
  EXPECT_FALSE(fs::exists(dir / "plate.run.h5"));
  EXPECT_TRUE(fs::exists(dir / "vtk" / "mesh.pvd"));
  EXPECT_TRUE(fs::exists(dir / "vtk" / "damage.vtu"));
  auto f = io::open_shard_file(dir / "plate.h5");
  EXPECT_EQ(f.attr_string("/", "stage"), "plate");
  // The run started just before arrival: (50 mm - r - 0.5 mm margin) / 5 km/s = 9.8 us.
  auto time = f.read<double>("/history/time");
  ASSERT_FALSE(time.empty());
  EXPECT_NEAR(time.front(), (50e-3 - 0.5e-3 - 0.5e-3) / 5000, 1e-9);
  EXPECT_GE(f.attr_int("/damage", "perforations"), 1);
  EXPECT_GT(f.attr_int("/damage", "eroded_elements"), 0);
  EXPECT_EQ(f.read<double>("/damage/element_damage").size(), 1600u);

  // The run continued from its checkpoint ends bit for bit where the uninterrupted one ends:
  // every dataset (mesh state, debris, /history, /damage) has the same bytes.
  ASSERT_TRUE(fs::exists(dir / "plate.checkpoint.h5"));
  Model checkpoint = io::read_model(io::open_shard_file(dir / "plate.checkpoint.h5"));
  EXPECT_NEAR(checkpoint.time, 10.6e-6, 0.01e-6);  // the first step end at or past 10.6 us
  auto eroded_then = std::count(checkpoint.mesh.eroded.begin(), checkpoint.mesh.eroded.end(), std::uint8_t{1});
  EXPECT_GT(eroded_then, 0);  // erosion and contact were under way at the checkpoint
  ASSERT_EQ(run_tool(common + " -o " + (dir / "rest.h5").string() + " --restart " +
                     (dir / "plate.checkpoint.h5").string() + schedule),
            0);
  auto g = io::open_shard_file(dir / "rest.h5");
  EXPECT_EQ(f.attr_int("/run", "steps"), g.attr_int("/run", "steps"));
  std::vector<std::string> differ;
  std::size_t compared = compare_datasets(f, g, differ);
  EXPECT_GT(compared, 20u);
  EXPECT_TRUE(differ.empty()) << differ.size() << " datasets differ, the first " << differ.front();
  const Model full = io::read_model(f), rest = io::read_model(g);
  double worst = 0;
  for (std::size_t i = 0; i < full.mesh.node_count() && i < rest.mesh.node_count(); ++i)
    worst = std::max(worst, (rest.mesh.node_position[i] - full.mesh.node_position[i]).norm());
  std::printf("restart: %zu datasets compared, %zu differ; largest node position difference %.3g m\n", compared,
              differ.size(), worst);
  for (const char* name : {"perforations", "craters", "eroded_elements"})
    EXPECT_EQ(f.attr_int("/damage", name), g.attr_int("/damage", name)) << name;
  for (const char* name : {"eroded_mass", "damaged_area", "d99", "drh"})
    EXPECT_EQ(f.attr_double("/damage", name), g.attr_double("/damage", name)) << name;
  EXPECT_EQ(f.attr_doubles("/damage", "axis_point"), g.attr_doubles("/damage", "axis_point"));
}

// With the impact heat (the shock partition, docs/fem.md "Impact heating") the run restarts bit
// for bit too: the heat is element state, its exact sum (the counter impact_heat) continues
// from the checkpoint's words.
TEST(FemPlateTool, WithImpactHeatTheRunRestartsBitIdentical) {
  fs::path dir = work_dir("heated");
  Model model = plate(4);
  model.run.impact_heating.reset();
  write_file(dir / "model.h5", model, "model");
  write_file(dir / "fragments.h5", debris(1, 5000, 50e-3, 0, 0.5e-3, 7830), "fragments");
  std::string common = (dir / "model.h5").string() + " --debris " + (dir / "fragments.h5").string();
  const std::string schedule = " --t-end '11.5 us' --output-every '0.25 us' --checkpoint-every '10.6 us'";
  ASSERT_EQ(run_tool(common + " -o " + (dir / "plate.h5").string() + schedule), 0);
  ASSERT_EQ(run_tool(common + " -o " + (dir / "rest.h5").string() + " --restart " +
                     (dir / "plate.checkpoint.h5").string() + schedule),
            0);
  auto f = io::open_shard_file(dir / "plate.h5"), g = io::open_shard_file(dir / "rest.h5");
  const auto heat = f.read<double>("/history/impact_heat");
  ASSERT_FALSE(heat.empty());
  EXPECT_GT(heat.back(), 1.0);  // J, of the sphere's 51 J
  std::vector<std::string> differ;
  EXPECT_GT(compare_datasets(f, g, differ), 20u);
  EXPECT_TRUE(differ.empty()) << differ.size() << " datasets differ, the first " << differ.front();
}

TEST(FemPlateTool, BadInputIsExitTwo) {
  fs::path dir = work_dir("bad");
  write_file(dir / "model.h5", plate(2), "model");
  write_file(dir / "empty.h5", plate(2), "fragments");  // no /masspoints
  EXPECT_EQ(run_tool((dir / "model.h5").string() + " --debris " + (dir / "empty.h5").string() + " -o " +
                     (dir / "out.h5").string()),
            2);
  write_file(dir / "fragments.h5", debris(1, 5000, 50e-3, 0, 0.5e-3, 7830), "fragments");
  // --t-end before the first mass point arrives (9.8 us).
  EXPECT_EQ(run_tool((dir / "model.h5").string() + " --debris " + (dir / "fragments.h5").string() + " -o " +
                     (dir / "out.h5").string() + " --t-end '5 us'"),
            2);
  // --whole-fragments on mass points without a fragment catalogue (/fragments).
  EXPECT_EQ(run_tool((dir / "model.h5").string() + " --debris " + (dir / "fragments.h5").string() + " -o " +
                     (dir / "out.h5").string() + " --whole-fragments"),
            2);
  EXPECT_EQ(run_tool((dir / "missing.h5").string() + " -o " + (dir / "out.h5").string()), 2);
  EXPECT_FALSE(fs::exists(dir / "out.h5"));
}

// Killed with SIGKILL after its first checkpoint and resumed as a user would (the command as
// first typed plus --restart <its checkpoint>, which the resumed run replaces as it goes), the
// run ends in the file an uninterrupted run writes: every dataset, /damage included, the same
// bytes.
TEST(FemPlateTool, SigkilledRunResumedAsTypedEndsBitIdentical) {
  fs::path dir = work_dir("killed");
  write_file(dir / "model.h5", plate(4), "model");
  write_file(dir / "fragments.h5", debris(1, 5000, 50e-3, 0, 0.5e-3, 7830), "fragments");
  auto command = [&](const std::string& output) {
    return std::vector<std::string>{tool.string(), (dir / "model.h5").string(), "--debris",
                                    (dir / "fragments.h5").string(), "-o", (dir / output).string(), "--t-end",
                                    "11.5 us", "--output-every", "0.25 us", "--checkpoint-every", "0.3 us", "--quiet"};
  };
  ASSERT_EQ(process::run_to_end(command("straight.h5")), 0);
  const fs::path checkpoint = dir / "killed.checkpoint.h5";
  ASSERT_TRUE(process::kill_when_written(command("killed.h5"), checkpoint)) << "the run ended before it was killed";
  EXPECT_FALSE(fs::exists(dir / "killed.h5"));
  const double killed_at = io::read_model(io::open_shard_file(checkpoint)).time;
  EXPECT_LT(killed_at, 11.5e-6);
  auto resume = command("killed.h5");
  resume.insert(resume.end() - 1, {"--restart", checkpoint.string()});
  ASSERT_EQ(process::run_to_end(resume), 0);
  EXPECT_GT(io::read_model(io::open_shard_file(checkpoint)).time, killed_at);  // replaced as it went

  auto a = io::open_shard_file(dir / "straight.h5"), b = io::open_shard_file(dir / "killed.h5");
  EXPECT_EQ(a.attr_int("/", "step"), b.attr_int("/", "step"));
  std::vector<std::string> differ;
  EXPECT_GT(compare_datasets(a, b, differ), 20u);
  EXPECT_TRUE(differ.empty()) << differ.size() << " datasets differ, the first " << differ.front();
  for (const char* name : {"eroded_mass", "d99", "drh"})
    EXPECT_EQ(a.attr_double("/damage", name), b.attr_double("/damage", name)) << name;
}

// shard-plate writes the files it is told to and no other: a file of the user's beside the
// output is left alone, and an output refused before the run leaves nothing behind.
TEST(FemPlateTool, TouchesNoFileTheUserDidNotName) {
  fs::path dir = work_dir("untouched");
  write_file(dir / "model.h5", plate(2), "model");
  write_file(dir / "fragments.h5", debris(1, 5000, 2e-3, 0, 0.5e-3, 7830), "fragments");
  const std::string inputs = (dir / "model.h5").string() + " --debris " + (dir / "fragments.h5").string();
  for (const char* name : {"plate.run.h5", "plate.run.last-good.h5"}) {
    std::FILE* f = std::fopen((dir / name).string().c_str(), "w");
    std::fputs("the user's own file\n", f);
    std::fclose(f);
  }
  ASSERT_EQ(run_tool(inputs + " -o " + (dir / "plate.h5").string() + " --t-end '1 us'"), 0);
  std::size_t files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    ++files;
    if (entry.path().filename().string().rfind("plate.run", 0) == 0) {
      EXPECT_EQ(fs::file_size(entry.path()), 20u) << entry.path() << " was changed";
    }
  }
  EXPECT_EQ(files, 5u);  // the two inputs, the two files of the user's and plate.h5
  // The output onto an input, or onto a directory: refused before the run, nothing written.
  EXPECT_EQ(run_tool(inputs + " -o " + (dir / "fragments.h5").string()), 2);
  fs::create_directory(dir / "out");
  EXPECT_EQ(run_tool(inputs + " -o " + (dir / "out").string()), 2);
  files = 0;
  for (const auto& entry : fs::directory_iterator(dir)) files += entry.is_regular_file() ? 1 : 0;
  EXPECT_EQ(files, 5u);
  EXPECT_TRUE(fs::is_empty(dir / "out"));
}

// A column of elements crushed by a piston at 3 km/s against a rigid base.
Model crushed_column() {
  Model m = testing::box_model(testing::al6061(), Vec3::Zero(), Vec3(0.5e-3, 0.5e-3, 2e-3), 1, 1, 4);
  BoundaryCondition base{"base", {}, {}, Vec3(0, 0, 0)}, piston{"piston", {}, {}, Vec3(0, 0, -3000)};
  for (std::size_t i = 0; i < m.mesh.node_count(); ++i) {
    double z = m.mesh.node_position[i][2];
    if (z < 1e-6) base.nodes.push_back(static_cast<Index>(i));
    if (z > 2e-3 - 1e-6) piston.nodes.push_back(static_cast<Index>(i));
  }
  m.boundary = {base, piston};
  return m;
}

TEST(FemHardCases, CrushedElementsEitherErodeOrStopWithACause) {
  for (bool erosion : {false, true}) {
    Model m = crushed_column();
    std::vector<std::unique_ptr<Effect>> effects;
    effects.push_back(std::make_unique<FemElastic>(m));
    effects.push_back(std::make_unique<Hourglass>(m));
    if (erosion) effects.push_back(std::make_unique<Erosion>(m));
    Simulation sim(m, std::move(effects));
    sim.compute_forces();
    // The piston travels the whole column height in 0.67 us.
    auto advance = [&] {
      while (m.time < 0.8e-6) sim.step(std::min(sim.choose_dt(), 2e-9));
    };
    if (!erosion) {
      try {
        advance();
        FAIL() << "crushing through an element must stop the run";
      } catch (const InstabilityError& e) {
        std::string what = e.what();
        EXPECT_NE(what.find("element"), std::string::npos) << what;
        EXPECT_NE(what.find("step"), std::string::npos) << what;
      }
    } else {
      advance();
      EXPECT_GT(sim.ledger().value("eroded_elements"), 0.0);
      for (const auto& x : m.mesh.node_position) EXPECT_TRUE(std::isfinite(x.squaredNorm()));
      for (std::size_t e = 0; e < m.mesh.element_count(); ++e)
        for (double s : m.mesh.stress[e]) EXPECT_TRUE(std::isfinite(s));
    }
  }
}

}  // namespace
}  // namespace shard::fem
