// Domain decomposition (docs/parallel.md): a sphere hitting a plate across the slab boundary
// at 3 km/s, advanced by the plain serial Simulation on rank 0 and by the decomposition on
// every rank of the run (mpirun -np 1 to -np 4). Positions, velocities, broken bonds and
// the kinetic energy must be bit-identical: the decomposition only changes which rank
// evaluates a particle, never the operations or their order (no tolerance to justify).
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "../verification/dem_lattice.hpp"
#include "core/mpi_context.hpp"
#include "engine/decomposition.hpp"
#include "engine/registry.hpp"

using namespace shard;

namespace {

MpiContext* world = nullptr;

// Exp 20 in miniature: a 0.6 mm Al sphere 0.05 mm above a 3 x 3 x 0.5 mm Al plate, fcc at
// 0.1 mm, failure stretch 0.03; about 12 000 particles.
Model impact_model() {
  return demtest::sphere_on_plate({.name = "mpi-sphere-on-plate", .failure_stretch = 0.03, .spacing = 0.1e-3,
                                   .half_side = 1.5e-3, .thickness = 0.5e-3, .radius = 0.6e-3, .gap = 0.1e-3,
                                   .speed = 3000});
}

constexpr int steps = 250;

TEST(Decomposition, SameStateAsSerial) {
  Model model = impact_model();
  auto names = select_effects(model);
  ASSERT_NE(std::find(names.begin(), names.end(), "contact"), names.end());
  ASSERT_NE(std::find(names.begin(), names.end(), "bond_failure"), names.end());
  auto factory = [&names](Model& m) { return create_effects(m, names); };

  // A margin of one spacing (twice the radius), so that the 250 steps migrate on two ranks
  // (a migration only moves where the work is done, never what it computes).
  Model distributed = model;
  Decomposition d(*world, distributed, factory, {.margin = 0.1e-3});
  d.apply_prescribed_velocities();
  d.compute_forces();
  for (int k = 0; k < steps; ++k) d.step(d.choose_dt());
  d.gather();
  Ledger reduced = d.ledger();
  if (!world->is_root()) return;

  Simulation serial(model, create_effects(model, names));
  serial.apply_prescribed_velocities();
  serial.compute_forces();
  for (int k = 0; k < steps; ++k) serial.step(serial.choose_dt());

  ASSERT_EQ(distributed.time, model.time);
  std::size_t differing = 0;
  for (std::size_t i = 0; i < model.particles.size(); ++i)
    if (distributed.particles.position[i] != model.particles.position[i] ||
        distributed.particles.velocity[i] != model.particles.velocity[i])
      ++differing;
  EXPECT_EQ(differing, 0u) << "particles whose position or velocity differ from the serial run";
  EXPECT_EQ(distributed.bonds.broken, model.bonds.broken);
  // Every ledger entry, summed over ranks from what each owns, is the serial one.
  Ledger l = serial.ledger();
  EXPECT_EQ(reduced.kinetic, l.kinetic);
  EXPECT_EQ(reduced.momentum, l.momentum);
  ASSERT_EQ(reduced.terms.size(), l.terms.size());
  for (std::size_t k = 0; k < l.terms.size(); ++k) {
    EXPECT_EQ(reduced.terms[k].name, l.terms[k].name);
    EXPECT_EQ(reduced.terms[k].value, l.terms[k].value) << l.terms[k].name;
  }
  ASSERT_EQ(reduced.counters.size(), l.counters.size());
  for (std::size_t k = 0; k < l.counters.size(); ++k)
    EXPECT_EQ(reduced.counters[k].value, l.counters[k].value) << l.counters[k].name;
  EXPECT_GT(l.value("dissipated"), 0.0);
  EXPECT_GT(l.value("contacts"), 0.0);

  // The case must exercise what it claims: bonds broken and, on two ranks, particles
  // migrated (one rank holds every partner and never migrates), broken bonds and touching
  // unbonded pairs whose particles belong to different ranks.
  auto broken = std::count(model.bonds.broken.begin(), model.bonds.broken.end(), std::uint8_t{1});
  EXPECT_GT(broken, 100);
  if (world->size() < 2) {
    EXPECT_EQ(d.partitions(), 1);
    return;
  }
  EXPECT_GT(d.partitions(), 1);
  const auto& owner = d.owner();
  const auto& b = distributed.bonds;
  std::int64_t broken_across = 0;
  std::set<std::pair<Index, Index>> intact;
  for (std::size_t m = 0; m < b.size(); ++m) {
    if (b.broken[m] && owner[static_cast<std::size_t>(b.i[m])] != owner[static_cast<std::size_t>(b.j[m])]) ++broken_across;
    if (!b.broken[m]) intact.insert({b.i[m], b.j[m]});
  }
  EXPECT_GT(broken_across, 0);
  const auto& p = distributed.particles;
  std::int64_t touching_across = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (owner[i] == owner[j]) continue;
      if ((p.position[i] - p.position[j]).squaredNorm() >= std::pow(p.radius[i] + p.radius[j], 2)) continue;
      if (!intact.count({static_cast<Index>(i), static_cast<Index>(j)})) ++touching_across;
    }
  EXPECT_GT(touching_across, 0);
}

}  // namespace

int main(int argc, char** argv) {
  MpiContext mpi(&argc, &argv);
  world = &mpi;
  ::testing::InitGoogleTest(&argc, argv);
  // Only rank 0 reports; the others still take part in every collective.
  if (!mpi.is_root()) {
    auto& listeners = ::testing::UnitTest::GetInstance()->listeners();
    delete listeners.Release(listeners.default_result_printer());
  }
  int failed = RUN_ALL_TESTS();
  return mpi.max(failed);
}
