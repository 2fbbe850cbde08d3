// shard-couple on 1 and 2 ranks (docs/parallel.md, "Coupled models"): the block of
// tests/data/mpi_couple.yaml, hit on the centre line where the slabs meet, so that ties,
// bonds, contacts and on-the-fly conversions cross the rank boundary, for each coupling
// variant. `mpirun -np 1` and `-np 2` must write the same file bit for bit (particles, bonds,
// nodes, element state, the coupling sets, /history, tracers), and so must a 2-rank restart
// from a 1-rank checkpoint. No tolerance: the decomposition changes which rank evaluates a
// particle, node or element, never the floating-point operations or their order, and every
// conversion is made by every rank on the same gathered state.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "tool_runs.hpp"

using namespace shard;
using namespace shard::mpitest;

namespace {

struct Case {
  std::string name, settings;
};

class CoupleRanks : public ::testing::TestWithParam<Case> {};

void expect_same_coupled(const fs::path& a_path, const fs::path& b_path) {
  auto a = io::open_shard_file(a_path);
  auto b = io::open_shard_file(b_path);
  expect_same_datasets<Vec3>(a, b, {"/particles/position", "/particles/velocity", "/mesh/node_position",
                                    "/mesh/node_velocity", "/coupling/support/xi", "/coupling/virtual/xi"});
  expect_same_datasets<double>(a, b, {"/particles/mass", "/bonds/rest_length", "/bonds/stiffness", "/mesh/node_mass",
                                      "/mesh/plastic_strain", "/mesh/internal_energy"});
  expect_same_datasets<Index>(a, b, {"/bonds/i", "/bonds/j", "/coupling/hybrid/particle", "/coupling/hybrid/node",
                                     "/coupling/support/particle", "/coupling/support/element",
                                     "/coupling/virtual/particle", "/coupling/virtual/element"});
  expect_same_datasets<std::uint8_t>(a, b, {"/bonds/broken", "/mesh/eroded", "/coupling/converted"});
  expect_same_datasets<std::array<double, 6>>(a, b, {"/mesh/stress"});
  expect_same_history(a, b);
}

TEST_P(CoupleRanks, OneAndTwoRanksWriteTheSameModel) {
  const Case& c = GetParam();
  auto model = scratch(c.name + "-model.h5");
  ASSERT_EQ(run((tools / "shard-discretize").string() + " tests/data/mpi_couple.yaml --quiet " + c.settings + " -o " +
                model.string()),
            0);
  // The first cut: the median x of particles and nodes (the slabs of equal count).
  double cut = 0;
  {
    Model m = io::read_model(io::open_shard_file(model));
    std::vector<double> x;
    for (const auto& p : m.particles.position) x.push_back(p[0]);
    for (const auto& p : m.mesh.node_position) x.push_back(p[0]);
    std::sort(x.begin(), x.end());
    cut = x[x.size() / 2];
  }
  auto [one, two, again] = run_on_one_and_two_ranks("shard-couple", c.name, model.string(), "0.15 us");
  {
    // The case exercises what crosses the rank boundary (else it proves little): elements
    // convert on both sides of the cut, and particles stay tied to the FEM.
    auto f = io::open_shard_file(two);
    EXPECT_EQ(f.attr_int("/run", "ranks"), 2);
    Model m = io::read_model(f);
    int left = 0, right = 0;
    for (std::size_t e = 0; e < m.coupling.converted.size(); ++e) {
      if (!m.coupling.converted[e]) continue;
      double x = 0;
      for (Index a : m.mesh.hex8[e]) x += 0.125 * m.coupling.node_reference[static_cast<std::size_t>(a)][0];
      (x < cut ? left : right) += 1;
    }
    EXPECT_GT(left, 8) << "cut at x = " << cut;
    EXPECT_GT(right, 8) << "cut at x = " << cut;
    EXPECT_GT(m.coupling.hybrid_particle.size() + m.coupling.support.size() + m.coupling.virtuals.size(), 100u);
  }
  expect_same_coupled(one, two);
  expect_same_coupled(one, again);
  fs::remove_all(model.parent_path());
}

// The same block at dt_safety = 2.5 (beyond the stability limit of the bonds and elements)
// stops with exit 3 on one and on two ranks, names the same step, time and particle or node,
// and leaves the same last good state.
TEST(CoupleRanks, AnUnstableCoupledRunStopsWithExit3OnEveryRank) {
  auto model = scratch("couple-model.h5"), unstable = scratch("unstable-couple.h5");
  ASSERT_EQ(run((tools / "shard-discretize").string() + " tests/data/mpi_couple.yaml --quiet -o " + model.string()), 0);
  // dt_safety above 1 is refused in a scene; written into the model it reaches the solver.
  write_changed_model(model, unstable, [](Model& m) { m.run.dt_safety = 2.5; });
  const auto runs = run_unstable_on_one_and_two_ranks("shard-couple", unstable, "unstable-couple");
  EXPECT_EQ(runs[0].message, runs[1].message);
  auto a = io::open_shard_file(runs[0].last_good);
  auto b = io::open_shard_file(runs[1].last_good);
  EXPECT_EQ(a.attr_int("/", "step"), b.attr_int("/", "step"));
  expect_same_datasets<Vec3>(a, b, {"/particles/position", "/particles/velocity", "/mesh/node_position",
                                    "/mesh/node_velocity"});
  fs::remove_all(model.parent_path());
}

// Two FEM bodies meeting across the cut (tests/data/mpi_fem_contact.yaml): the node-to-face
// pairs, the elements eroded under the sphere and the pairs on the faces they uncover
// (/mesh/node_contact_pair, with their offsets) are the same on one, two and four ranks and
// after a 2-rank restart from a 1-rank checkpoint.
TEST(CoupleRanks, FemBodiesInContactAcrossTheCutWriteTheSameModel) {
  auto model = scratch("fem-contact-model.h5");
  ASSERT_EQ(
      run((tools / "shard-discretize").string() + " tests/data/mpi_fem_contact.yaml --quiet -o " + model.string()), 0);
  auto [one, two, again] = run_on_one_and_two_ranks("shard-couple", "fem-contact", model.string(), "0.5 us");
  // And on four ranks (slabs of 3 mm: a rank's halo reaches past its neighbours' slabs).
  const auto four = scratch("fem-contact4.h5");
  EXPECT_EQ(run(mpirun(4) + (tools / "shard-couple").string() + " --quiet " + model.string() + " -o " + four.string(),
                "fem-contact4.txt"),
            0)
      << read_text(scratch("fem-contact4.txt"));
  {
    // The case exercises what crosses the rank boundary: contact on both sides of x = 0 and
    // erosion under the sphere.
    auto f = io::open_shard_file(two);
    EXPECT_EQ(f.attr_int("/run", "ranks"), 2);
    EXPECT_GT(f.read<double>("/history/fem_contacts").back(), 4.0);
    EXPECT_GT(f.read<double>("/history/eroded_elements").back(), 10.0);
  }
  for (const auto& other : {two, again, four}) {
    expect_same_mesh(one, other);
    auto a = io::open_shard_file(one);
    auto b = io::open_shard_file(other);
    ASSERT_EQ(a.exists("/mesh/node_contact_pair"), b.exists("/mesh/node_contact_pair"));
    if (a.exists("/mesh/node_contact_pair")) {
      expect_same_datasets<std::array<std::int64_t, 2>>(a, b, {"/mesh/node_contact_pair"});
      expect_same_datasets<double>(a, b, {"/mesh/node_contact_offset"});
    }
  }
  fs::remove_all(model.parent_path());
}

INSTANTIATE_TEST_SUITE_P(Variants, CoupleRanks,
                         ::testing::Values(Case{"c", ""}, Case{"b", "--set variant=b"},
                                           Case{"a", "--set variant=a --set s=0.1mm --set seeds=1"}),
                         [](const auto& variant) { return variant.param.name; });

}  // namespace
