// The fragment census (fragments/census.hpp): counts at L_c thresholds on rods of known L_c,
// the broken-bond fraction and the largest fragment, and the /census round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "fragments/catalogue.hpp"
#include "fragments/census.hpp"
#include "io/h5.hpp"
#include "synthetic.hpp"

namespace shard::fragments {
namespace {

using namespace shard::testing;
constexpr double s = 1e-3;  // lattice spacing, m

// A rod of 10 particles of diameter s: L_c = (10 + 2) s / 3 = 4 s (a line of n balls: X = n s,
// Y = Z = s). Cut in the middle: two rods of 5, L_c = 7 s / 3 each. All bonds broken: ten
// single particles, L_c = s.
TEST(Census, CountsFragmentsAtEachSizeAsTheRodBreaks) {
  Model m = empty_model();
  add_block(m, 10, 1, 1, s, Vec3::Zero());
  const double cell = aluminium_density * s * s * s;
  Census census({0.9 * s, 2 * s, 3 * s, 5 * s});
  census.sample(m, true);
  m.time = 1e-6;
  cut(m, Vec3::UnitX(), 4.5 * s);
  census.sample(m, true);
  m.time = 2e-6;
  for (auto& b : m.bonds.broken) b = 1;
  census.sample(m, true);

  ASSERT_EQ(census.rows(), 3u);
  EXPECT_EQ(census.time(), (std::vector<double>{0, 1e-6, 2e-6}));
  EXPECT_EQ(census.count()[0], (std::vector<std::int64_t>{1, 2, 10}));  // L_c >= 0.9 s
  EXPECT_EQ(census.count()[1], (std::vector<std::int64_t>{1, 2, 0}));   // >= 2 s
  EXPECT_EQ(census.count()[2], (std::vector<std::int64_t>{1, 0, 0}));   // >= 3 s
  EXPECT_EQ(census.count()[3], (std::vector<std::int64_t>{0, 0, 0}));   // >= 5 s
  EXPECT_EQ(census.fragments(), (std::vector<std::int64_t>{1, 2, 10}));
  EXPECT_DOUBLE_EQ(census.broken_bond_fraction()[0], 0.0);
  EXPECT_DOUBLE_EQ(census.broken_bond_fraction()[1], 1.0 / 9.0);
  EXPECT_DOUBLE_EQ(census.broken_bond_fraction()[2], 1.0);
  EXPECT_NEAR(census.largest_mass()[0], 10 * cell, 1e-12 * cell);
  EXPECT_NEAR(census.largest_mass()[1], 5 * cell, 1e-12 * cell);
  EXPECT_NEAR(census.largest_mass()[2], cell, 1e-12 * cell);
}

TEST(Census, RoundTripsThroughTheFileAndNamesItsColumnsInMillimetres) {
  Model m = empty_model();
  add_block(m, 4, 1, 1, s, Vec3::Zero());
  Census census({2e-3, 0.5e-2});
  census.sample(m, true);
  EXPECT_EQ(Census::column(2e-3), "n_lc_ge_2mm");
  EXPECT_EQ(Census::column(0.5e-2), "n_lc_ge_5mm");
  EXPECT_EQ(Census::column(2.5e-4), "n_lc_ge_0.25mm");
  auto path = std::filesystem::temp_directory_path() / "shard_test_census.h5";
  {
    auto f = h5::File::create(path);
    census.write(f);
  }
  auto f = h5::File::open_read(path);
  Census back = Census::read(f);
  EXPECT_EQ(back.lc(), census.lc());
  EXPECT_EQ(back.count(), census.count());
  EXPECT_EQ(back.largest_mass(), census.largest_mass());
  EXPECT_EQ(f.attr_strings("/census", "columns"), (std::vector<std::string>{"n_lc_ge_2mm", "n_lc_ge_5mm"}));
  std::filesystem::remove(path);
}

TEST(Census, CountsAsTheCatalogueDoes) {
  // A 12 × 12 × 6 block with 80 % of its bonds broken at random: hundreds of fragments, most
  // of one or two particles (measured by the census only when their box could reach the
  // smallest size). The census must count exactly the catalogue's L_c and largest mass.
  Model m = empty_model();
  add_block(m, 12, 12, 6, s, Vec3::Zero());
  std::mt19937_64 rng(11);
  std::bernoulli_distribution breaks(0.8);
  for (auto& b : m.bonds.broken) b = breaks(rng) ? 1 : 0;
  const std::vector<double> sizes{1.5 * s, 2 * s, 3 * s, 4 * s};
  Census census(sizes);
  census.sample(m, true);
  Catalogue c = extract(m, Options{}, "the block");
  ASSERT_GT(c.size(), 100u);
  for (std::size_t k = 0; k < sizes.size(); ++k)
    EXPECT_EQ(census.count()[k][0], std::count_if(c.lc.begin(), c.lc.end(), [&](double l) { return l >= sizes[k]; }))
        << "L_c >= " << sizes[k];
  EXPECT_GT(census.count()[0][0], 0);
  EXPECT_EQ(census.fragments()[0], static_cast<std::int64_t>(c.size()));
  EXPECT_EQ(census.largest_mass()[0], c.mass.front());

  // With an FEM bar torn in two beside it, both pieces count as the catalogue counts them; a
  // run that does not move the mesh leaves it out of both.
  add_bar_mesh(m, 7, 2 * s, Vec3(0, 0, -4 * s));
  m.mesh.eroded[3] = 1;
  for (bool mesh : {true, false}) {
    Census with(sizes);
    with.sample(m, mesh);
    Options options;
    options.mesh = mesh;
    Catalogue d = extract(m, options, "the block and the bar");
    ASSERT_EQ(d.size(), c.size() + (mesh ? 2u : 0u));
    for (std::size_t k = 0; k < sizes.size(); ++k)
      EXPECT_EQ(with.count()[k][0], std::count_if(d.lc.begin(), d.lc.end(), [&](double l) { return l >= sizes[k]; }))
          << "L_c >= " << sizes[k] << (mesh ? " with" : " without") << " the mesh";
    EXPECT_EQ(with.count()[3][0], census.count()[3][0] + (mesh ? 2 : 0));  // the bar's pieces: L_c > 4 s
    EXPECT_EQ(with.largest_mass()[0], d.mass.front());
  }
}

TEST(Census, RefusesSizesThatAreNotIncreasing) {
  EXPECT_THROW(Census({2e-3, 1e-3}), shard::InputError);
  EXPECT_THROW(Census({0.0}), shard::InputError);
}

}  // namespace
}  // namespace shard::fragments
