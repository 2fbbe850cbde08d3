// The MPI side of a solver front end (docs/parallel.md): with more than one rank, the model
// is decomposed into slabs and the runner steps the local models; with one, nothing changes.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/log.hpp"
#include "core/mpi_context.hpp"
#include "engine/decomposition.hpp"
#include "engine/registry.hpp"
#include "engine/runner.hpp"

namespace shard::cli {

// The decomposition of `sim`'s model (the runner's global model, restored if `restart`) over
// the ranks, with local effects from the same effect names; null on one rank.
inline std::unique_ptr<Decomposition> distribute(const MpiContext& mpi, Runner& runner, Simulation& sim,
                                                 const std::vector<std::string>& names, bool restart) {
  if (mpi.size() == 1) return nullptr;
  Model& model = sim.model();
  DecompositionOptions options;
  options.forces_current = restart;
  options.global_simulation = &sim;
  auto decomposition = std::make_unique<Decomposition>(
      mpi, model, [names](Model& m) { return create_effects(m, names); }, options);
  runner.distribute(*decomposition, mpi);
  const Model& local = decomposition->local();
  log::info(std::to_string(mpi.size()) + " ranks, slabs along " + "xyz"[decomposition->axis()] + "; rank 0: " +
            std::to_string(decomposition->owned()) + " owned, " + std::to_string(decomposition->ghosts()) +
            " ghost particles, " + std::to_string(local.mesh.node_count()) + " local nodes, " +
            std::to_string(local.mesh.element_count()) + " local elements");
  return decomposition;
}

// Where the time of a decomposed run went, after the run.
inline void report(const Decomposition& d) {
  const std::int64_t changes = d.whole_model_changes(), migrations = d.partitions() - 1 - changes;
  log::info("  " + std::to_string(d.partitions()) + " partitions (the first, " + std::to_string(migrations) +
            " migrations" + (changes > 0 ? ", " + std::to_string(changes) + " after conversions" : std::string()) +
            "); rank 0 ends with " +
            std::to_string(d.owned()) + " owned, " + std::to_string(d.ghosts()) + " ghosts; partitions " +
            log::format_duration(d.partition_seconds()) + " (gathers " +
            log::format_duration(d.migration_gather_seconds()) + ", local effects " +
            log::format_duration(d.partition_effects_seconds()) + "), halo exchange " +
            log::format_duration(d.halo_seconds()));
}

}  // namespace shard::cli
