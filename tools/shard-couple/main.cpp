// shard-couple: the fully coupled FEM–DEM stage (DESIGN.md §1, seed §2, docs/coupling.md):
// DEM and FEM effects in one run, tied by the model's coupling interfaces, with on-the-fly
// conversion of failing elements into bonded particles. The output has particles, bonds and
// mesh like shard-impact's, so shard-fragments takes it directly.
//   shard-couple model.h5 -o coupled.h5 [--t-end T] [--output-every T] [--vtk DIR]
//                [--checkpoint-every T] [--restart FILE]
#include <filesystem>
#include <string>

#include "common/cli.hpp"
#include "common/parallel.hpp"
#include "core/mpi_context.hpp"
#include "engine/registry.hpp"
#include "engine/runner.hpp"
#include "io/model_io.hpp"

namespace fs = std::filesystem;
using namespace shard;

int main(int argc, char** argv) {
  MpiContext mpi(&argc, &argv);
  CLI::App app{"Coupled FEM-DEM run of a shard model (hybrid, support and virtual ties; conversion)"};
  fs::path input, output;
  cli::RunCli run;
  cli::Common common;
  app.add_option("model", input, "model.h5 from shard-discretize (optional with --restart)");
  app.add_option("-o,--output", output, "coupled.h5 to write (a complete, restartable model)")->required();
  cli::add_run_options(app, run, "end time, e.g. '10 us' (default: the scene's run.t_end)",
                       "directory for a .vtp/.vtu series with .pvd indices");
  cli::add_common(app, common, "shard-couple");
  if (auto done = cli::parse(app, argc, argv)) return *done;

  // As shard-impact: an instability is found by all ranks together; any other failure stops
  // every rank (docs/parallel.md, "Coupled models").
  auto abort_ranks = [&mpi](int code) {
    if (mpi.size() > 1 && code != static_cast<int>(ExitCode::instability)) mpi.abort(code);
  };
  return cli::run(common, [&] {
    if (input.empty() && run.restart.empty()) throw InputError("give a model file or --restart FILE");
    const fs::path& source = run.restart.empty() ? input : run.restart;
    auto file = io::open_shard_file(source);
    Model model = io::read_model(file);
    if (model.particles.size() == 0 && model.mesh.node_count() == 0)
      throw InputError(source.string() + ": missing datasets '/particles/position' and '/mesh/node_position' "
                       "(nothing to simulate)");
    if (model.coupling.empty())
      log::warning(source.string() + ": no coupling interface (/coupling); FEM and DEM bodies run side by side");
    RunOptions options = cli::run_options(run, model, output, {"coupled", "shard-couple", {source}});

    auto names = run.restart.empty() ? select_effects(model) : io::recorded_effects(file);
    if (names.empty()) names = select_effects(model);
    log::info("effects: " + cli::join(names));
    Simulation sim(model, cli::on_file(source, [&] { return create_effects(model, names); }));

    Runner runner(sim, options);
    if (!run.restart.empty()) runner.restore(file);
    file.close();
    auto decomposition = cli::distribute(mpi, runner, sim, names, !run.restart.empty());
    log::info(std::to_string(model.particles.size()) + " particles, " + std::to_string(model.bonds.size()) +
              " bonds, " + std::to_string(model.mesh.element_count()) + " elements, " +
              std::to_string(model.coupling.hybrid_particle.size() + model.coupling.support.size() +
                             model.coupling.virtuals.size()) +
              " tied particles; t = " + log::format_quantity(model.time, "s") + " -> " +
                  log::format_quantity(options.t_end, "s"));
    runner.run();
    if (decomposition) cli::report(*decomposition);
    return 0;
  }, mpi.is_root(), abort_ranks);
}
