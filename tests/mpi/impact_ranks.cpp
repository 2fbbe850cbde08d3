// The real tool on 1 and 2 ranks (issue 3, docs/parallel.md): shard-discretize builds the
// impact of tests/data/mpi_impact.yaml (the slab boundary runs through the crater), and
// `mpirun -np 1` and `mpirun -np 2 shard-impact` must write the same file, dataset by
// dataset, bit for bit; so must a 2-rank restart from a 1-rank checkpoint. Only /run (wall
// times, ranks) may differ. No tolerance: the decomposition changes which rank evaluates a
// particle, never the floating-point operations or their order.
#include <gtest/gtest.h>

#include <string>

#include "tool_runs.hpp"

using namespace shard;
using namespace shard::mpitest;

namespace {

void expect_same_run(const fs::path& a_path, const fs::path& b_path) {
  auto a = io::open_shard_file(a_path);
  auto b = io::open_shard_file(b_path);
  expect_same_datasets<Vec3>(a, b, {"/particles/position", "/particles/velocity"});
  expect_same_datasets<std::uint8_t>(a, b, {"/bonds/broken"});
  expect_same_history(a, b);
}

TEST(ImpactRanks, OneAndTwoRanksWriteTheSameRun) {
  auto model = scratch("model.h5");
  ASSERT_EQ(run((tools / "shard-discretize").string() + " tests/data/mpi_impact.yaml --quiet -o " + model.string()), 0);
  auto [one, two, again] = run_on_one_and_two_ranks("shard-impact", "np", model.string(), "0.3 us");

  {
    auto f = io::open_shard_file(two);
    EXPECT_EQ(f.attr_int("/run", "ranks"), 2);
    // The case crosses the rank boundary with failure and contact (else it proves little).
    EXPECT_LT(f.read<double>("/history/intact_bonds").back(), 0.8 * f.read<double>("/history/intact_bonds").front());
    EXPECT_GT(f.read<double>("/history/contacts").back(), 100.0);
    EXPECT_GT(f.read<double>("/history/dissipated").back(), 0.0);
  }
  expect_same_run(one, two);
  expect_same_run(one, again);
  fs::remove_all(model.parent_path());
}

// A run that blows up (the time step at 2.5 times the stability limit 2/omega_max: the
// highest bond modes grow by a factor of about 20 per step) stops with exit 3 on one and on
// two ranks, names the same step, time and particle, and leaves one last-good file, written
// by rank 0, with the same state on both rank counts.
TEST(ImpactRanks, AnUnstableRunStopsWithExit3OnEveryRank) {
  auto model = scratch("model.h5"), unstable = scratch("unstable-model.h5");
  ASSERT_EQ(run((tools / "shard-discretize").string() + " tests/data/mpi_impact.yaml --quiet -o " + model.string()), 0);
  write_changed_model(model, unstable, [](Model& m) { m.run.dt_safety = 2.5; });
  const auto runs = run_unstable_on_one_and_two_ranks("shard-impact", unstable, "blowup");
  for (const auto& r : runs) {
    // Found by all ranks together, reported once (by rank 0).
    std::size_t reports = 0;
    for (auto at = r.log.find("numerical instability at step"); at != std::string::npos;
         at = r.log.find("numerical instability at step", at + 1))
      ++reports;
    EXPECT_EQ(reports, 1u) << r.log;
    EXPECT_NE(r.message.find("particle index"), std::string::npos) << r.message;
    EXPECT_NE(r.log.find("last good state (step"), std::string::npos) << r.log;
    // The last good state is that of the last check that passed, before the failing step.
    ASSERT_TRUE(fs::exists(r.last_good));
    Model good = io::read_model(io::open_shard_file(r.last_good));
    long failed_at = std::stol(r.message.substr(std::string("numerical instability at step ").size()));
    EXPECT_LT(good.step, failed_at);
    for (const auto& v : good.particles.velocity) ASSERT_TRUE(v.allFinite());
  }
  EXPECT_EQ(runs[0].message, runs[1].message);
  auto a = io::open_shard_file(runs[0].last_good);
  auto b = io::open_shard_file(runs[1].last_good);
  EXPECT_EQ(a.attr_int("/", "step"), b.attr_int("/", "step"));
  expect_same_datasets<Vec3>(a, b, {"/particles/position", "/particles/velocity"});
  expect_same_datasets<std::uint8_t>(a, b, {"/bonds/broken"});
  // Nothing else is left beside the outputs (no partial files of a killed rank).
  for (const auto& entry : fs::directory_iterator(model.parent_path()))
    EXPECT_EQ(entry.path().string().find("partial"), std::string::npos) << entry.path();
  fs::remove_all(model.parent_path());
}

}  // namespace
