// shard-plate: the FEM witness plate of the two-stage approach (seed §4.1, DESIGN.md §1,
// docs/fem.md): the FEM bodies of a model hit by the debris mass points of shard-fragments.
//   shard-plate model.h5 [--debris fragments.h5] -o plate.h5 [--t-end T] [--output-every T]
//               [--vtk DIR] [--checkpoint-every T] [--restart FILE] [--element-size H]
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>

#include "common/cli.hpp"
#include "common/parallel.hpp"
#include "core/mpi_context.hpp"
#include "engine/registry.hpp"
#include "engine/runner.hpp"
#include "fem/inference.hpp"
#include "fem/plate.hpp"
#include "fem/plate_io.hpp"
#include "fem/solid.hpp"
#include "fragments/catalogue.hpp"
#include "geometry/discretize.hpp"
#include "io/model_io.hpp"
#include "io/vtk.hpp"

namespace fs = std::filesystem;
using namespace shard;

namespace {

// The fragments file's debris cloud, one mass point per particle; with `whole_fragments` each
// resolved fragment of its catalogue as one (fragments::whole_fragment_cloud).
MassPoints read_debris(const fs::path& path, bool whole_fragments) {
  auto file = io::open_shard_file(path);
  if (!file.exists("/masspoints/position"))
    throw InputError(path.string() + ": missing dataset '/masspoints/position' (not a shard-fragments output?)");
  Model model = io::read_model(file);
  if (!whole_fragments) return model.masspoints;
  const auto catalogue = fragments::read_catalogue(file);
  if (catalogue.particle_fragment.size() != model.particles.size() || model.particles.volume.size() != model.particles.size())
    throw InputError(path.string() + ": '/fragments/particle_fragment' or '/particles/volume' does not match '/particles'");
  return fragments::whole_fragment_cloud(model, catalogue);
}

// The scene's explicit effect list and its additions and removals restricted to FEM effects
// (the DEM ones belong to the impact stage); an empty list means inference.
void keep_fem_effects(Model& model) {
  for (auto* list : {&model.run.effects, &model.run.effects_add, &model.run.effects_remove})
    list->erase(std::remove_if(list->begin(), list->end(),
                               [](const std::string& n) {
                                 return std::find(fem::effect_names.begin(), fem::effect_names.end(), n) ==
                                        fem::effect_names.end();
                               }),
                list->end());
}

}  // namespace

int main(int argc, char** argv) {
  MpiContext mpi(&argc, &argv);
  CLI::App app{"Explicit FEM witness plate hit by debris mass points: plasticity, EOS, erosion, damage metrics"};
  fs::path input, debris, output;
  cli::RunCli run;
  cli::Common common;
  app.add_option("model", input, "model.h5 with the FEM plate (with --restart: its reference geometry)");
  app.add_option("--debris", debris, "fragments.h5 whose /masspoints hit the plate");
  bool whole_fragments = false;
  app.add_flag("--whole-fragments", whole_fragments,
               "each resolved fragment of the --debris catalogue hits as one mass point (a sphere of its volume), "
               "the rest as their particles (a restart needs the same flag)");
  std::string element_size;
  app.add_option("--element-size", element_size,
                 "mesh the model's FEM bodies again at this element size, e.g. '0.5 mm' (default: the model's mesh; "
                 "a restart needs the same value)");
  app.add_option("-o,--output", output, "plate.h5 to write (a complete, restartable model with /damage)")->required();
  cli::add_run_options(
      app, run,
      "model time to stop at, from the debris state, e.g. '20 us' (default: first arrival + the scene's run.t_end)",
      "directory for a .vtu series with .pvd index (plastic strain, pressure, eroded)");
  cli::add_common(app, common, "shard-plate");
  if (auto done = cli::parse(app, argc, argv)) return *done;

  // As shard-impact: an instability is found by all ranks together; any other failure stops
  // every rank.
  auto abort_ranks = [&mpi](int code) {
    if (mpi.size() > 1 && code != static_cast<int>(ExitCode::instability)) mpi.abort(code);
  };
  return cli::run(common, [&] {
    if (input.empty() && run.restart.empty()) throw InputError("give a model file or --restart FILE");
    std::vector<fs::path> parents;
    for (const auto& p : {input, debris, run.restart})
      if (!p.empty()) parents.push_back(p);

    // The plate's reference state: the FEM part of the model (undeformed, before any debris).
    Model reference;
    if (!input.empty()) {
      auto file = io::open_shard_file(input);
      reference = cli::on_file(input, [&] {
        Model full = io::read_model(file);
        if (!element_size.empty()) full = geometry::remesh_fem(full, cli::quantity(element_size, dim::length, "--element-size"));
        return fem::plate_model(full);
      });
    }
    std::optional<h5::File> restart_file;
    Model model;
    fem::ImpactAxis axis;
    // The plate with its debris at the start of the run (after the ballistic flight); a
    // restart rebuilds it to take the same impact axis.
    auto start_model = [&]() {
      Model m = reference;
      keep_fem_effects(m);
      // Debris: the --debris file's mass points, and any a scene placed in the model itself.
      MassPoints points = m.masspoints;
      m.masspoints = MassPoints{};
      if (!debris.empty()) {
        MassPoints more = read_debris(debris, whole_fragments);
        for (std::size_t i = 0; i < more.size(); ++i) {
          points.position.push_back(more.position[i]);
          points.velocity.push_back(more.velocity[i]);
          points.mass.push_back(more.mass[i]);
          points.radius.push_back(more.radius[i]);
          points.fragment.push_back(more.fragment[i]);
        }
      }
      if (points.size() > 0) {
        fem::add_debris(m, points);
        // Start one element size before the first arrival.
        double margin = 0;
        for (const auto& b : m.bodies)
          if (b.method == Method::fem) margin = std::max(margin, b.spacing);
        double flight = fem::ballistic_transport(m, margin);
        std::ostringstream msg;
        msg << points.size() << " mass points; ballistic flight " << flight << " s to the plate";
        log::info(msg.str());
      }
      return m;
    };
    if (run.restart.empty()) {
      model = start_model();
      axis = fem::impact_axis(model);
      double end = run.t_end.empty() ? model.time + model.run.t_end : cli::quantity(run.t_end, dim::time, "--t-end");
      if (!(end > model.time))
        throw InputError("--t-end " + log::format_quantity(end, "s") + " is not after " +
                         log::format_quantity(model.time, "s") + ", when the run starts (the first mass point arrives then)");
      model.run.t_end = end;
    } else {
      restart_file = io::open_shard_file(run.restart);
      model = io::read_model(*restart_file);
      if (input.empty()) {
        log::warning("--restart without the model file: the restart state serves as the plate's reference geometry");
        reference = model;
      }
      // The axis of the uninterrupted run, from the debris before the plate deflected it
      // (without the model and debris files: from the restart state).
      axis = fem::impact_axis(input.empty() || debris.empty() ? model : start_model());
      if (!run.t_end.empty()) model.run.t_end = cli::quantity(run.t_end, dim::time, "--t-end");
    }
    // The end time was settled above (from the debris' arrival); the rest as for every solver.
    cli::RunCli settled = run;
    settled.t_end.clear();
    RunOptions options = cli::run_options(settled, model, output, {"plate", "shard-plate", parents});
    // plate.h5 is the run's complete model plus /damage of its final state.
    fem::PlateDamage damage;
    options.finish = [&](h5::File& file, const Model& final_state) {
      damage = fem::plate_damage(final_state, axis, fem::element_centroids(reference), fem::element_volumes(reference));
      fem::write_damage(file, damage);
    };

    auto names = restart_file ? io::recorded_effects(*restart_file) : std::vector<std::string>{};
    if (names.empty()) names = select_effects(model);
    log::info("effects: " + cli::join(names));
    // A restart file written by a solid carries its reference volumes and time steps; an older
    // one takes them from the model file's undeformed plate.
    const bool stored_reference = model.mesh.reference_volume.size() == model.mesh.element_count() &&
                                  model.mesh.reference_dt.size() == model.mesh.element_count();
    Simulation sim(model, cli::on_file(run.restart.empty() ? input : run.restart,
                                       [&] { return create_effects(model, names); }));
    if (restart_file && !stored_reference && !input.empty() &&
        std::find(names.begin(), names.end(), "fem_elastic") != names.end())
      fem::attach_solid(model)->set_reference(model, reference);

    Runner runner(sim, options);
    if (restart_file) runner.restore(*restart_file);
    restart_file.reset();
    auto decomposition = cli::distribute(mpi, runner, sim, names, !run.restart.empty());
    log::info(std::to_string(model.mesh.element_count()) + " elements, " + std::to_string(model.particles.size()) +
              " mass points; t = " + log::format_quantity(model.time, "s") + " -> " +
                  log::format_quantity(options.t_end, "s"));
    runner.run();
    if (decomposition) cli::report(*decomposition);
    if (!mpi.is_root()) return 0;  // rank 0 holds the gathered final state and wrote the output

    if (!run.vtk.empty()) io::write_mesh_vtu(run.vtk / "damage.vtu", model, {{"damage", 1, damage.element_damage}});
    std::ostringstream summary;
    summary << "damage: " << damage.perforations << " perforation(s), " << damage.craters << " crater(s), "
            << damage.eroded_elements << " eroded elements (" << damage.eroded_mass * 1e3 << " g), D_99 "
            << damage.d99 * 1e3 << " mm, D_RH " << damage.drh * 1e3 << " mm";
    log::info(summary.str());
    return 0;
  }, mpi.is_root(), abort_ranks);
}
