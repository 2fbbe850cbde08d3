// shard-impact: the explicit DEM impact stage (bonds, failure, contact) of the two-stage
// approach (DESIGN.md §1, docs/running.md).
//   shard-impact model.h5 -o impact.h5 [--t-end T] [--output-every T] [--vtk DIR]
//                [--checkpoint-every T] [--restart FILE]
// Under `mpirun -np N` the particles are decomposed over N ranks (docs/parallel.md).
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "common/cli.hpp"
#include "common/parallel.hpp"
#include "core/mpi_context.hpp"
#include "dem/inference.hpp"
#include "engine/decomposition.hpp"
#include "engine/registry.hpp"
#include "engine/runner.hpp"
#include "io/model_io.hpp"

namespace fs = std::filesystem;
using namespace shard;


int main(int argc, char** argv) {
  MpiContext mpi(&argc, &argv);
  CLI::App app{"Explicit bonded-particle DEM impact run of a shard model"};
  fs::path input, output;
  cli::RunCli run;
  cli::Common common;
  app.add_option("model", input, "model.h5 from shard-discretize (optional with --restart)");
  app.add_option("-o,--output", output, "impact.h5 to write (a complete, restartable model)")->required();
  cli::add_run_options(app, run, "end time, e.g. '10 us' (default: the scene's run.t_end)",
                       "directory for a .vtp/.vtu series with .pvd indices");
  cli::add_common(app, common, "shard-impact");
  if (auto done = cli::parse(app, argc, argv)) return *done;

  // A failure on one rank must not leave the others waiting in a collective. An instability
  // is found by all ranks together (the run's checks use reduced numbers) after rank 0 has
  // written the last good state: every rank then returns 3 and MPI finalises normally.
  auto abort_ranks = [&mpi](int code) {
    if (mpi.size() > 1 && code != static_cast<int>(ExitCode::instability)) mpi.abort(code);
  };
  return cli::run(common, [&] {
    if (input.empty() && run.restart.empty()) throw InputError("give a model file or --restart FILE");
    const fs::path& source = run.restart.empty() ? input : run.restart;
    auto file = io::open_shard_file(source);
    Model model = io::read_model(file);
    if (model.particles.size() == 0 && model.mesh.node_count() == 0)
      throw InputError(source.string() + ": missing dataset '/particles/position' (nothing to simulate)");
    RunOptions options = cli::run_options(run, model, output, {"impact", "shard-impact", {source}});

    auto names = run.restart.empty() ? select_effects(model) : io::recorded_effects(file);
    if (names.empty()) names = select_effects(model);
    std::string skipped;
    std::erase_if(names, [&](const std::string& n) {
      if (dem::is_dem_effect(n)) return false;
      skipped += (skipped.empty() ? "" : ", ") + n;
      return true;
    });
    if (!skipped.empty()) log::info("not run by shard-impact (FEM stage): " + skipped);
    log::info("effects: " + cli::join(names));
    Simulation sim(model, cli::on_file(source, [&] { return create_effects(model, names); }));

    Runner runner(sim, options);
    if (!run.restart.empty()) runner.restore(file);
    file.close();
    auto decomposition = cli::distribute(mpi, runner, sim, names, !run.restart.empty());
    std::ostringstream what;
    what << model.particles.size() << " particles, " << model.bonds.size() << " bonds; t = "
         << log::format_quantity(model.time, "s") << " -> " << log::format_quantity(options.t_end, "s");
    log::info(what.str());
    runner.run();
    if (decomposition) cli::report(*decomposition);
    return 0;
  }, mpi.is_root(), abort_ranks);
}
