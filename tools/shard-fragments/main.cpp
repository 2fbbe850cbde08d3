// shard-fragments: bond-connected fragments of an impact or coupled run, their NASA
// characteristic lengths, areas and velocities, and the debris cloud for shard-plate.
//   shard-fragments impact.h5 -o fragments.h5 [--csv fragments.csv] [--min-particles N]
#include <filesystem>
#include <sstream>

#include "common/cli.hpp"
#include "core/timer.hpp"
#include "fragments/catalogue.hpp"
#include "fragments/cloud.hpp"
#include "fragments/components.hpp"
#include "io/model_io.hpp"

namespace fs = std::filesystem;
using namespace shard;

int main(int argc, char** argv) {
  CLI::App app{"Bond-connected fragments of a shard run, their properties and the debris cloud"};
  fs::path input, output, csv;
  fragments::Options options;
  cli::Common common;
  app.add_option("input", input, "impact.h5 or coupled.h5 (a complete model)")->required();
  app.add_option("-o,--output", output, "fragments.h5 to write")->required();
  app.add_option("--csv", csv, "also write the catalogue as CSV");
  app.add_option("--min-particles", options.min_particles,
                 "fragments with fewer particles are below the resolution limit")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cli::add_common(app, common, "shard-fragments");
  if (auto done = cli::parse(app, argc, argv)) return *done;

  return cli::run(common, [&] {
    std::vector<cli::Output> outputs{{output, "-o"}};
    if (!csv.empty()) outputs.push_back({csv, "--csv"});
    cli::check_outputs(outputs, {input});
    Stopwatch watch;
    Model model;
    {
      auto file = io::open_shard_file(input);
      model = io::read_model(file);
      // The mesh is catalogued where the run that wrote the input moved it (shard-couple).
      options.mesh = fragments::moves_mesh(io::recorded_effects(file));
    }
    if (model.particles.size() == 0 && (!options.mesh || model.mesh.node_count() == 0))
      throw InputError(input.string() + ": missing dataset '/particles/position' (no particles to fragment" +
                       (model.mesh.node_count() > 0 ? ", and no run has moved its FEM mesh)" : ")"));
    if (!options.mesh && model.mesh.element_count() > 0) {
      double mesh_mass = 0;
      for (double m : model.mesh.node_mass) mesh_mass += m;
      log::info("the FEM mesh (" + std::to_string(model.mesh.element_count()) + " elements, " +
                log::format_quantity(mesh_mass, "kg") + ") was not moved by the run that wrote " + input.string() +
                "; only particles are catalogued");
    }
    auto catalogue = fragments::extract(model, options, input.string());
    model.masspoints = fragments::debris_cloud(model, catalogue);
    auto cloud = fragments::cloud_metrics(model, catalogue);

    h5::AtomicOutput out(output, {input});
    {
      auto file = h5::File::create(out.temporary());
      io::write_header(file, {"fragments", "shard-fragments", {input}}, model.scene_text);
      io::write_model(file, model);
      fragments::write_catalogue(file, catalogue);
      fragments::write_cloud(file, cloud);
    }
    if (!csv.empty()) fragments::write_csv(csv, model, catalogue);
    out.commit();

    std::size_t resolved = 0, pieces_with_elements = 0;
    for (std::size_t f = 0; f < catalogue.size(); ++f) {
      resolved += catalogue.resolved[f];
      pieces_with_elements += catalogue.n_elements[f] > 0 ? 1 : 0;
    }
    double total = 0;
    for (double m : catalogue.mass) total += m;
    std::string members = std::to_string(model.particles.size()) + " particles";
    if (model.mesh.node_count() > 0) members += " and " + std::to_string(model.mesh.node_count()) + " FEM nodes";
    std::string mesh_pieces;
    if (model.mesh.element_count() > 0)
      mesh_pieces = "; " + std::to_string(pieces_with_elements) + " hold intact elements, " +
                    log::format_quantity(catalogue.eroded_node_mass, "kg") + " on nodes of eroded elements";
    log::info(members + " -> " + std::to_string(catalogue.size()) + " fragments (" + std::to_string(resolved) +
              " resolved: at least " + std::to_string(options.min_particles) + " particles or an element" +
              mesh_pieces + "), " + log::format_quantity(total, "kg") + ", in " +
              log::format_duration(watch.seconds()) + "; wrote " + output.string());
    if (cloud.defined) {
      std::ostringstream line;
      line.precision(3);
      line << "cloud of " << cloud.projectile << " at " << cloud.impact_speed << " m/s: leading edge "
           << cloud.leading_edge_velocity / cloud.impact_speed << " v0, radial " << cloud.radial_velocity / cloud.impact_speed
           << " v0; projectile's largest piece " << 100 * cloud.projectile_largest_share << " %, hole "
           << cloud.hole_diameter * 1e3 << " mm (removed mass: " << cloud.removed_equivalent_diameter * 1e3
           << " mm equivalent), uprange " << cloud.uprange_mass * 1e3 << " g";
      log::info(line.str());
    }
    return 0;
  });
}
