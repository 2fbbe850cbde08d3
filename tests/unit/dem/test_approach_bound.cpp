// The kinematic time-step bound of contact over the pairs that can meet
// (dem/approach_bound.hpp), against a brute-force evaluation of its definition.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "dem/approach_bound.hpp"

using namespace shard;
using dem::ApproachBound;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr double radius = 0.5e-3;

Particles cloud(std::size_t n, double extent, double speed, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> at(-extent, extent), v(-speed, speed);
  Particles p;
  for (std::size_t i = 0; i < n; ++i) {
    p.position.emplace_back(at(rng), at(rng), at(rng));
    p.velocity.emplace_back(v(rng), v(rng), v(rng));
    p.radius.push_back(radius);
  }
  return p;
}

// The definition, pair by pair: the fastest approach of two particles in the same or adjacent
// cells of edge 4 R_max, and the bound on the particles of cells that are not adjacent.
double brute_force(const Particles& p) {
  const double edge = ApproachBound::cell_in_radii * radius;
  double w = 0, v_max = 0;
  auto cell = [&](const Vec3& x) {
    return Eigen::Vector3d(std::floor(x[0] / edge), std::floor(x[1] / edge), std::floor(x[2] / edge));
  };
  for (std::size_t i = 0; i < p.position.size(); ++i) {
    v_max = std::max(v_max, p.velocity[i].norm());
    for (std::size_t j = 0; j < p.position.size(); ++j) {
      if (i == j || (cell(p.position[i]) - cell(p.position[j])).cwiseAbs().maxCoeff() > 1) continue;
      const Vec3 d = p.position[j] - p.position[i];
      w = std::max(w, -(p.velocity[j] - p.velocity[i]).dot(d) / d.norm());
    }
  }
  double near = w > 0 ? 0.5 * radius / w : inf;
  return std::min(near, (edge - 2 * radius) / (2 * v_max));
}

}  // namespace

// Two particles flying at each other at 1 km/s each, a radius apart: they close at 2 km/s and
// may close by R/2 per step; the bound is exactly 0.5 R / 2 km/s.
TEST(ApproachBound, HeadOnPairClosesByHalfARadiusPerStep) {
  Particles p;
  p.position = {Vec3(0.1e-3, 0.1e-3, 0.1e-3), Vec3(1.6e-3, 0.1e-3, 0.1e-3)};
  p.velocity = {Vec3(1e3, 0, 0), Vec3(-1e3, 0, 0)};
  p.radius = {radius, radius};
  ApproachBound bound;
  EXPECT_DOUBLE_EQ(bound.stable_dt(p, nullptr, radius, radius, inf), 0.5 * radius / 2e3);
  // Flying apart they set only the bound of cells that are not adjacent: (4 R - 2 R) / (2 v).
  std::swap(p.velocity[0], p.velocity[1]);
  EXPECT_DOUBLE_EQ(bound.stable_dt(p, nullptr, radius, radius, inf), radius / 1e3);
}

// One particle thrown clear at 4 km/s, far from a block whose particles drift at 10 m/s: the
// step is no longer held to 0.5 R / 4 km/s.
TEST(ApproachBound, AParticleFlyingAloneDoesNotSetTheStep) {
  Particles p = cloud(400, 5e-3, 10.0, 3);
  p.position.emplace_back(0.5, 0.0, 0.0);
  p.velocity.emplace_back(4e3, 0.0, 0.0);
  p.radius.push_back(radius);
  ApproachBound bound;
  double dt = bound.stable_dt(p, nullptr, radius, radius, inf);
  EXPECT_DOUBLE_EQ(dt, brute_force(p));
  EXPECT_GT(dt, 1.9 * (0.5 * radius / 4e3));  // the bound of cells not adjacent: (4 R - 2 R) / (2 v)
}

// Random clouds, dense and sparse, slow and fast: equal to the definition when it is below
// `needed`, at or above `needed` when the definition is.
TEST(ApproachBound, MatchesTheDefinitionBelowTheStepNeeded) {
  ApproachBound bound;  // one object, reused as in a run
  int below = 0, above = 0;
  for (unsigned seed = 1; seed <= 12; ++seed) {
    Particles p = cloud(300, seed % 2 ? 4e-3 : 40e-3, seed % 3 ? 100.0 : 3e3, seed);
    const double exact = brute_force(p);
    for (double needed : {inf, 4.0 * exact, 1.01 * exact, 0.99 * exact, 0.25 * exact}) {
      double dt = bound.stable_dt(p, nullptr, radius, radius, needed);
      if (exact < needed) {
        EXPECT_DOUBLE_EQ(dt, exact) << "seed " << seed << ", needed " << needed;
        ++below;
      } else {
        EXPECT_GE(dt, needed) << "seed " << seed << ", needed " << needed;
        ++above;
      }
    }
  }
  EXPECT_GT(below, 20);
  EXPECT_GT(above, 20);
}

// What MPI relies on: the bound does not depend on the particle order, and the smaller of the
// bounds from two disjoint sets of own particles (two ranks, each holding every particle) is
// the bound over all.
TEST(ApproachBound, IndependentOfOrderAndSplitOverOwners) {
  Particles p = cloud(500, 6e-3, 2e3, 11);
  ApproachBound bound;
  const double all = bound.stable_dt(p, nullptr, radius, radius, inf);
  Particles shuffled;
  std::vector<std::size_t> order(p.position.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  for (std::size_t k : order) {
    shuffled.position.push_back(p.position[k]);
    shuffled.velocity.push_back(p.velocity[k]);
    shuffled.radius.push_back(p.radius[k]);
  }
  EXPECT_EQ(bound.stable_dt(shuffled, nullptr, radius, radius, inf), all);
  std::vector<std::uint8_t> first(p.position.size()), second(p.position.size());
  for (std::size_t i = 0; i < first.size(); ++i) (i % 3 == 0 ? first : second)[i] = 1;
  EXPECT_EQ(std::min(bound.stable_dt(p, &first, radius, radius, inf), bound.stable_dt(p, &second, radius, radius, inf)),
            all);
}

TEST(ApproachBound, NothingMovingSetsNoStep) {
  Particles p = cloud(50, 2e-3, 0.0, 2);
  ApproachBound bound;
  EXPECT_EQ(bound.stable_dt(p, nullptr, radius, radius, inf), inf);
}
