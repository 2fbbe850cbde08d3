// One impact run coupled against all-DEM (issue 7, DESIGN.md §7): a 0.2 mm aluminium sphere at
// 2 km/s hits a 3 x 3 x 0.3 mm Al 6061-T6 plate. All-DEM: the whole plate is an sc lattice of
// s = 0.05 mm. Coupled: only the central strip 1 mm wide under the impact is DEM at the same s,
// the two outer strips are FEM of h = 0.1 mm tied by variant (c) interfaces. Counters: wall
// seconds of the run, mass-point steps per second, model memory, and the fragment counts
// (all fragments and the resolved ones, >= 27 particles) and the cumulative distribution
// N(n >= k) of the fragments' particle counts, k = 1 to 27, of the two runs side by side.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/registry.hpp"
#include "engine/simulation.hpp"
#include "fragments/catalogue.hpp"
#include "geometry/discretize.hpp"
#include "materials/library.hpp"

using namespace shard;

namespace {

const std::string common = R"(version: 1
materials:
  plate_al: {library: Al6061-T6}
  ball_al: {library: Al6061-T6, failure_stretch: null}
bodies:
  - {name: ball, method: dem, material: ball_al, lattice: sc, spacing: 0.05 mm,
     shape: {type: sphere, center: [1.5 mm, 1.5 mm, 0.55 mm], radius: 0.2 mm}, velocity: [0, 0, -2 km/s]}
)";

const std::string all_dem = common + R"(  - {name: plate, method: dem, material: plate_al, lattice: sc, spacing: 0.05 mm,
     shape: {type: box, min: [0, 0, 0], max: [3 mm, 3 mm, 0.3 mm]}}
run: {t_end: 0.3 us}
)";

const std::string coupled = common + R"(  - {name: plate, method: dem, material: plate_al, lattice: sc, spacing: 0.05 mm,
     shape: {type: box, min: [1 mm, 0, 0], max: [2 mm, 3 mm, 0.3 mm]}}
  - {name: left, method: fem, material: plate_al, spacing: 0.1 mm,
     shape: {type: box, min: [0, 0, 0], max: [1 mm, 3 mm, 0.3 mm]}}
  - {name: right, method: fem, material: plate_al, spacing: 0.1 mm,
     shape: {type: box, min: [2 mm, 0, 0], max: [3 mm, 3 mm, 0.3 mm]}}
coupling:
  - {name: left_edge, fem: left, dem: plate, variant: c}
  - {name: right_edge, fem: right, dem: plate, variant: c}
run: {t_end: 0.3 us}
)";

void run(benchmark::State& state, const std::string& text) {
  const auto library = materials::load_library(materials::default_library_path());
  const io::Scene scene = io::parse_scene_text(text, "bench_couple.yaml");
  double points = 0, steps = 0, bytes = 0, fragments = 0, resolved = 0, largest = 0;
  // The cumulative size distribution, in particles per fragment (N(n >= k)), of the two runs
  // side by side: at s = 0.05 mm almost every fragment is below the resolution in L_c.
  const std::vector<std::int64_t> sizes = {1, 2, 4, 8, 27};
  std::vector<double> cumulative(sizes.size(), 0.0);
  for (auto _ : state) {
    state.PauseTiming();
    Model model = geometry::discretize(scene, library);
    state.ResumeTiming();
    Simulation sim(model, create_effects(model, select_effects(model)));
    sim.compute_forces();
    double dt = sim.choose_dt();
    steps = 0;
    while (model.time < model.run.t_end) {
      if (sim.step(dt)) dt = sim.choose_dt();
      ++steps;
    }
    state.PauseTiming();
    points = static_cast<double>(model.particles.size() + model.mesh.node_count());
    bytes = static_cast<double>(geometry::model_bytes(model));
    auto catalogue = fragments::extract(model, fragments::Options{}, "bench");
    fragments = static_cast<double>(catalogue.size());
    resolved = 0;
    for (auto r : catalogue.resolved) resolved += r;
    largest = catalogue.mass.empty() ? 0 : catalogue.mass.front();
    for (std::size_t k = 0; k < sizes.size(); ++k)
      cumulative[k] = static_cast<double>(std::count_if(catalogue.n_particles.begin(), catalogue.n_particles.end(),
                                                        [&](std::int64_t n) { return n >= sizes[k]; }));
    state.ResumeTiming();
  }
  state.counters["mass_points"] = points;
  state.counters["mass_point_steps_per_s"] =
      benchmark::Counter(points * steps, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["model_MiB"] = bytes / (1024.0 * 1024.0);
  state.counters["fragments"] = fragments;
  state.counters["resolved_fragments"] = resolved;
  state.counters["largest_fragment_mg"] = largest * 1e6;
  for (std::size_t k = 0; k < sizes.size(); ++k)
    state.counters["N_n_ge_" + std::to_string(sizes[k])] = cumulative[k];
}

void BM_ImpactAllDem(benchmark::State& state) { run(state, all_dem); }
void BM_ImpactCoupled(benchmark::State& state) { run(state, coupled); }

BENCHMARK(BM_ImpactAllDem)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_ImpactCoupled)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
