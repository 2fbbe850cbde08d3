// shard-plate on 1 and 2 ranks (docs/parallel.md, "FEM meshes"): the plate of
// tests/data/mpi_plate.yaml, punched through its centre so that plasticity, the EOS,
// viscosity, hourglass control and erosion act across the slab boundary x = 0, and the plate
// of tests/data/mpi_debris_plate.yaml hit there by a cloud of steel mass points that cross the
// boundary. `mpirun -np 1` and `-np 2` must write the same file bit for bit (nodes, element
// state, mass points, /history, tracers), and so must a 2-rank restart from a 1-rank
// checkpoint. No tolerance: the decomposition changes which rank evaluates an element or a
// point, never the floating-point operations or their order.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "tool_runs.hpp"

using namespace shard;
using namespace shard::mpitest;

namespace {

TEST(PlateRanks, OneAndTwoRanksWriteTheSamePlate) {
  auto model = scratch("plate-model.h5");
  ASSERT_EQ(run((tools / "shard-discretize").string() + " tests/data/mpi_plate.yaml --quiet -o " + model.string()), 0);
  auto [one, two, again] = run_on_one_and_two_ranks("shard-plate", "plate", model.string(), "0.6 us");
  {
    auto f = io::open_shard_file(two);
    EXPECT_EQ(f.attr_int("/run", "ranks"), 2);
    // The case exercises what crosses the rank boundary (else it proves little): yield,
    // erosion and hourglass work.
    EXPECT_GT(f.read<double>("/history/eroded_elements").back(), 4.0);
    EXPECT_GT(f.read<double>("/history/hourglass").back(), 0.0);
    auto strain = f.read<double>("/mesh/plastic_strain");
    double largest = 0;
    for (double e : strain) largest = std::max(largest, e);
    EXPECT_GT(largest, 0.5);
  }
  expect_same_mesh(one, two);
  expect_same_mesh(one, again);
  fs::remove_all(model.parent_path());
}

TEST(PlateRanks, DebrisAcrossTheSlabBoundaryGivesTheSamePlate) {
  auto model = scratch("debris-model.h5"), debris = scratch("debris.h5");
  ASSERT_EQ(run((tools / "shard-discretize").string() + " tests/data/mpi_debris_plate.yaml --quiet -o " + model.string()),
            0);
  {
    // 7 x 7 steel spheres of 0.1 mm radius (7 850 kg/m^3) over the plate's centre, 0.2 mm
    // apart, 0.2 to 0.5 mm above it, at 6 km/s down with lateral components that carry them
    // across x = 0 (they crater and erode the plate there); and two rows of 7 at x = +-1.8 mm
    // moving towards x = 0 at 1.5 km/s, which start outside the other rank's contact window
    // (about 1.2 mm from its slab) and enter it.
    Model cloud;
    const int side = 7;
    const double radius = 1e-4, mass = 7850.0 * 4.0 / 3.0 * std::acos(-1.0) * radius * radius * radius;
    auto add = [&](const Vec3& x, const Vec3& v) {
      auto& m = cloud.masspoints;
      m.position.push_back(x);
      m.velocity.push_back(v);
      m.mass.push_back(mass);
      m.radius.push_back(radius);
      m.fragment.push_back(static_cast<Index>(m.fragment.size()));
    };
    for (int a = 0; a < side; ++a)
      for (int b = 0; b < side; ++b) {
        const double x = (a - 3) * 0.2e-3, y = (b - 3) * 0.2e-3;
        add(Vec3(x, y, 0.2e-3 + 0.05e-3 * ((a + b) % 7)), Vec3(-x / 0.6e-3 * 300.0, 100.0 * (b - 3), -6000.0));
      }
    for (double x : {-1.8e-3, 1.8e-3})
      for (int b = 0; b < side; ++b)
        add(Vec3(x, (b - 3) * 0.5e-3, 0.3e-3), Vec3(x > 0 ? -1500.0 : 1500.0, 0.0, -6000.0));
    auto f = h5::File::create(debris);
    io::write_header(f, {"fragments", "plate_ranks", {}}, "");
    io::write_model(f, cloud);
  }
  auto [one, two, again] = run_on_one_and_two_ranks("shard-plate", "debris", model.string() + " --debris " + debris.string(), "0.25 us");
  {
    auto f = io::open_shard_file(two);
    EXPECT_EQ(f.attr_int("/run", "ranks"), 2);
    // The points hit (contacts, work on the plate, the dashpots of their impacts) and erode
    // elements on both sides of x = 0.
    auto contacts = f.read<double>("/history/masspoint_contacts");
    EXPECT_GT(*std::max_element(contacts.begin(), contacts.end()), 20.0);
    EXPECT_GT(f.read<double>("/history/masspoint_impact").back(), 0.1);
    EXPECT_GT(f.read<double>("/history/internal_energy").back(), 0.1);
    auto eroded = f.read<std::uint8_t>("/mesh/eroded");
    auto hex8 = f.read<std::array<Index, 8>>("/mesh/hex8");
    auto node = f.read<Vec3>("/mesh/node_position");
    int left = 0, right = 0;
    for (std::size_t e = 0; e < eroded.size(); ++e) {
      if (!eroded[e]) continue;
      double x = 0;
      for (auto n : hex8[e]) x += node[static_cast<std::size_t>(n)][0] / 8;
      (x < 0 ? left : right) += 1;
    }
    EXPECT_GT(left, 0);
    EXPECT_GT(right, 0);
  }
  for (const auto& other : {two, again}) {
    expect_same_mesh(one, other);
    auto a = io::open_shard_file(one), b = io::open_shard_file(other);
    expect_same_datasets<Vec3>(a, b, {"/particles/position", "/particles/velocity"});
  }
  // With the impact heat (docs/fem.md): the heat of a pair goes into its face's element on
  // every rank that holds both, booked by the element's booker; the same bits again, and the
  // heat's exact sum continues across the restart.
  auto heated_model = scratch("debris-heated-model.h5");
  write_changed_model(model, heated_model, [](Model& m) { m.run.impact_heating.reset(); });
  auto [hot1, hot2, hot_again] = run_on_one_and_two_ranks(
      "shard-plate", "heated", heated_model.string() + " --debris " + debris.string(), "0.25 us");
  EXPECT_GT(io::open_shard_file(hot2).read<double>("/history/impact_heat").back(), 0.1);
  for (const auto& other : {hot2, hot_again}) {
    expect_same_mesh(hot1, other);
    auto a = io::open_shard_file(hot1), b = io::open_shard_file(other);
    expect_same_datasets<Vec3>(a, b, {"/particles/position", "/particles/velocity"});
  }
  fs::remove_all(model.parent_path());
}

// The punch at 12 km/s without erosion drives the plate until the energy check fails: exit 3
// on one and on two ranks, with the same message (step, time, fastest node) and a last good
// state written by rank 0.
TEST(PlateRanks, AnUnstablePlateStopsWithExit3OnEveryRank) {
  auto model = scratch("plate-model.h5"), unstable = scratch("unstable-plate.h5");
  ASSERT_EQ(run((tools / "shard-discretize").string() + " tests/data/mpi_plate.yaml --quiet -o " + model.string()), 0);
  write_changed_model(model, unstable, [](Model& m) {
    m.run.effects = {"fem_elastic", "plasticity", "eos", "artificial_viscosity", "hourglass"};
    for (auto& bc : m.boundary)
      if (bc.name == "punch") bc.velocity[2] = -12e3;
  });
  const auto runs = run_unstable_on_one_and_two_ranks("shard-plate", unstable, "unstable");
  for (const auto& r : runs) EXPECT_NE(r.message.find("fastest node index"), std::string::npos) << r.message;
  EXPECT_EQ(runs[0].message, runs[1].message);
  fs::remove_all(model.parent_path());
}

}  // namespace
