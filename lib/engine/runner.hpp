// The run driver shared by shard-impact, shard-plate and shard-couple (DESIGN.md §4.2, §4.3;
// docs/running.md): advances a Simulation to t_end with the stable time step, records the
// ledger in /history and the tracers at every output, writes VTK snapshots, checkpoints, the
// final state as a complete restartable model with /run statistics, and stops a run that
// has become unstable (exit 3) after writing its last good state.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/state_columns.hpp"
#include "core/timer.hpp"
#include "engine/decomposition.hpp"
#include "engine/simulation.hpp"
#include "fragments/census.hpp"
#include "io/h5.hpp"
#include "io/model_io.hpp"

namespace shard {

class MpiContext;

struct RunOptions {
  std::filesystem::path output;                    // the run's result (complete model + history)
  double t_end = 0;                                // s, model time at which the run ends
  double output_every = 0;                         // s; 0: only the first and the last state
  // s: the interval of the /history rows and tracer samples (probes), which take no state
  // and no file; they are also taken at every output. 0: at the outputs only.
  double probe_every = 0;
  std::optional<std::filesystem::path> vtk_dir;    // VTK series (.vtp/.vtu + .pvd) when set
  double checkpoint_every = 0;                     // s of model time; 0: no checkpoints
  std::filesystem::path checkpoint;                // empty: "<output>.checkpoint.h5"
  io::Provenance provenance;                       // stage, tool and parents of every file written
  // Instability bound: the run stops when the ledger balance (energy created) exceeds this
  // fraction of the largest energy the run has held (kinetic + |stored| + |dissipated| + |work|),
  // or of the kinetic energy of the model's mass at 1 mm/s if that is larger (rounding).
  // A blow-up grows exponentially and passes any such bound within a few steps; 0.5 leaves room
  // for the bounded energy oscillation of velocity Verlet close to its stability limit (it
  // reaches ~10 % for the highest modes at dt = 0.99 of the limit).
  double energy_tolerance = 0.5;
  std::int64_t check_every = 20;                   // steps between NaN/Inf and energy checks
  // Sizes (m, increasing) of the fragment census taken at every output (/census); empty: none.
  std::vector<double> census_lc;
  // Adds a stage's own results (shard-plate: /damage) to the final output, from its final
  // model, before the output takes its name; empty: nothing more.
  std::function<void(h5::File&, const Model&)> finish;
};

struct RunSummary {
  std::int64_t steps = 0;             // taken by this invocation
  double wall_seconds = 0;            // of this invocation
  double dt_min = 0, dt_max = 0, dt_last = 0;
  double mass_point_steps_per_second = 0;
  Ledger ledger;                      // at the end
};

// The /history table: one row per probe (RunOptions::probe_every) and per output.
struct History {
  std::vector<std::string> columns;           // "time", "kinetic", terms, counters, "balance"
  std::vector<std::vector<double>> values;    // per column
  std::vector<Vec3> momentum;                 // kg m/s
  [[nodiscard]] std::size_t rows() const { return momentum.size(); }
  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;  // InputError if absent
  void write(h5::File& file) const;
  static History read(const h5::File& file);
};

// Time series of one tracer.
struct TracerSeries {
  std::vector<double> time;
  std::vector<Vec3> position, velocity;
};

class Runner {
 public:
  Runner(Simulation& simulation, RunOptions options);

  // Continues the run stored in `file` (a checkpoint or an earlier output): its /history,
  // tracer series, VTK index and /run/state (ledger accumulators, forces, schedule). The
  // model itself must already have been read from the same file.
  void restore(const h5::File& file);

  // MPI run (docs/parallel.md): the decomposition advances the particles and sums the ledger
  // over ranks (every rank checks the run with the same numbers); the simulation given to
  // the constructor holds the global model, which rank 0 gathers for every record and file.
  // Only rank 0 writes.
  void distribute(Decomposition& decomposition, const MpiContext& mpi);

  // Runs to options.t_end and writes options.output. InstabilityError (exit 3) after writing
  // "<output>.last-good.h5"; InputError (exit 2) for a requested dt above the stable one.
  RunSummary run();

  [[nodiscard]] const History& history() const { return history_; }
  // Wall time of this invocation spent evaluating the ledger (MPI: with its reduction), s.
  [[nodiscard]] double ledger_seconds() const { return ledger_seconds_; }
  [[nodiscard]] const std::vector<TracerSeries>& tracers() const { return tracers_; }
  [[nodiscard]] const fragments::Census& census() const { return census_; }

 private:
  void sync();                          // MPI: gather the global state on rank 0
  [[nodiscard]] Ledger ledger() const;  // of the whole model (MPI: a collective)
  [[nodiscard]] bool root() const;
  void probe();                         // history row and tracer samples (a collective)
  void record();                        // probe (once per step), census row, VTK frame
  void write_vtk();
  // The global model with `ledger` in /run/state (MPI: gathered on rank 0, which writes).
  void write_file(const std::filesystem::path& path, const Ledger& ledger) const;
  double next_dt();
  void check(bool force);
  void check_state();                   // NaN/Inf and energy bound on the global model
  [[noreturn]] void fail(const std::string& what, const std::string& culprit);

  Simulation& sim_;
  Decomposition* parallel_ = nullptr;
  const MpiContext* mpi_ = nullptr;
  std::vector<EnergyTerm> restored_terms_;  // the accumulated energies a restart continues
  std::vector<Counter> restored_counters_;  // and the counters kept as exact sums
  std::int64_t synced_step_ = -1;       // MPI: the step of the state last gathered on rank 0
  mutable double ledger_seconds_ = 0;   // wall time evaluating (MPI: and reducing) the ledger
  RunOptions options_;
  History history_;
  std::vector<TracerSeries> tracers_;
  fragments::Census census_;
  bool census_mesh_ = false;  // the census counts the FEM pieces: the run moves the mesh
  std::vector<std::pair<double, std::string>> vtk_particles_, vtk_mesh_;  // (time, file name)
  double initial_total_ = 0;
  double peak_before_ = 0;  // B, peak resident memory of the run a restart continues
  double energy_scale_ = 0;
  // Below the kinetic energy of the model's mass at 1 mm/s, energy created is taken as
  // rounding: a model at rest holds ~1e-16 J of bond energy from the rounding of its rest
  // lengths, which a bound relative to the energy held alone would call a blow-up. A real
  // instability grows exponentially and passes it within a few steps.
  static constexpr double rounding_speed = 1e-3;  // m/s
  double rounding_energy_ = 0;                    // J, of the model's mass at the start of run()
  double next_output_ = 0;
  double next_probe_ = 0;
  std::int64_t probed_step_ = -1;       // the step of the last probe
  double next_checkpoint_ = 0;
  double wall_before_ = 0;              // wall seconds of earlier invocations (restart)
  std::int64_t steps_before_ = 0;
  bool restored_ = false;
  bool warned_dt_ = false;
  double next_stable_dt_ = 0;     // s, the stable step after the state a file holds (/run/state@stable_dt)
  double resumed_stable_dt_ = 0;  // s, that of the restart file, for the first step
  std::string next_stable_bound_, resumed_bound_;  // what set those (/run/state@stable_dt_bound)
  double dt_min_ = 0, dt_max_ = 0, dt_last_ = 0;
  // What set each step (Simulation::bound_label, "run.dt", "held" after a restart or a
  // whole-model change): steps and model time, over the whole run (restarts continue them).
  std::string next_bound_;
  std::map<std::string, std::pair<std::int64_t, double>> bounds_;
  // What set the last stable step (serial or decomposed), as Simulation::bound_label names it.
  [[nodiscard]] std::string last_bound() const;
  // /run or /run/state attributes dt_bound_labels, dt_bound_steps, dt_bound_time.
  void write_bounds(h5::File& f, const std::string& group) const;
  StateCopy good_state_;                   // the last good state (serial)
  Decomposition::Snapshot good_snapshot_;  // MPI: each rank's part of the last good state
  Ledger good_ledger_;
  bool have_good_ = false;
  std::size_t good_particles_ = 0, good_bonds_ = 0;  // the model's size at the last good state
  double good_time_ = 0;
  std::int64_t good_step_ = 0;
  Stopwatch clock_;                     // wall time of this invocation
};

}  // namespace shard
