#include "dem/shock.hpp"

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.hpp"
#include "dem/bond_law.hpp"

namespace shard::dem {

namespace {

struct Neighbour {
  double length;  // rest length / r0
  double nz2;     // squared z-component of the unit bond vector
  double nxy2;    // 1 - nz2
};

// The bonds of one particle (each shared by two particles) and the volume per particle / r0^3.
struct LatticeBonds {
  std::vector<Neighbour> bonds;
  double volume;
  double stiffness;  // k / (M r0) of the calibration
};

// States are sought below this compression (the lattice collapses at 1).
constexpr double max_strain = 0.9;

LatticeBonds lattice_bonds(const std::string& lattice) {
  LatticeBonds l;
  if (lattice == "fcc") {
    // 12 nearest neighbours (a/2)(+-1, +-1, 0) and permutations, a = sqrt(2) r0: 8 have a
    // z-component (n_z^2 = 1/2), 4 lie in the xy plane. k = M r0 / sqrt(2), Omega = r0^3/sqrt(2).
    for (int b = 0; b < 8; ++b) l.bonds.push_back({1.0, 0.5, 0.5});
    for (int b = 0; b < 4; ++b) l.bonds.push_back({1.0, 0.0, 1.0});
    l.volume = 1.0 / std::sqrt(2.0);
    l.stiffness = 1.0 / std::sqrt(2.0);
  } else if (lattice == "sc") {
    // 6 nearest (2 along z) and 12 next-nearest of length sqrt(2) r0 (8 with n_z^2 = 1/2).
    // k = M r0 / 3, Omega = r0^3.
    for (int b = 0; b < 2; ++b) l.bonds.push_back({1.0, 1.0, 0.0});
    for (int b = 0; b < 4; ++b) l.bonds.push_back({1.0, 0.0, 1.0});
    for (int b = 0; b < 8; ++b) l.bonds.push_back({std::sqrt(2.0), 0.5, 0.5});
    for (int b = 0; b < 4; ++b) l.bonds.push_back({std::sqrt(2.0), 0.0, 1.0});
    l.volume = 1.0;
    l.stiffness = 1.0 / 3.0;
  } else {
    throw InputError("unknown lattice '" + lattice + "' (fcc, sc)");
  }
  return l;
}

// sigma_zz / M at the stretch lambda = 1 - strain along z (lateral stretch 1): Cauchy-Born,
// W = (1/(2 Omega)) sum_b U(r_b), sigma = -dW/dlambda with r_b = l_b sqrt(n_xy^2 + lambda^2 n_z^2)
// and dr_b/dlambda = l_b^2 lambda n_z^2 / r_b (lengths in r0, stiffness in M r0).
double lattice_stress(const LatticeBonds& l, double beta, double strain) {
  const double lambda = 1.0 - strain;
  double sum = 0;
  for (const auto& b : l.bonds) {
    if (b.nz2 == 0) continue;
    double r = b.length * std::sqrt(b.nxy2 + lambda * lambda * b.nz2);
    double tension = bond_response(l.stiffness, b.length, r, beta).tension;
    sum += tension * b.length * b.length * lambda * b.nz2 / r;
  }
  return -sum / (2.0 * l.volume);
}

ShockState state(const LatticeBonds& l, double wave_speed, double beta, double strain) {
  ShockState st;
  st.strain = strain;
  st.stress = lattice_stress(l, beta, strain);
  st.shock_speed = wave_speed * std::sqrt(st.stress / strain);
  st.particle_velocity = strain * st.shock_speed;
  return st;
}

ShockState state_at(const LatticeBonds& l, double wave_speed, double beta, double particle_velocity) {
  // u_p grows monotonically with the strain; the strain stays below 1 (full collapse).
  double lo = 0, hi = max_strain;
  if (state(l, wave_speed, beta, hi).particle_velocity < particle_velocity)
    throw InputError("lattice_shock_at: u_p beyond the lattice's range");
  for (int it = 0; it < 100; ++it) {
    double mid = 0.5 * (lo + hi);
    (state(l, wave_speed, beta, mid).particle_velocity < particle_velocity ? lo : hi) = mid;
  }
  return state(l, wave_speed, beta, 0.5 * (lo + hi));
}

}  // namespace

Hugoniot material_hugoniot(const Material& material) {
  if (material.mie_gruneisen && material.mie_gruneisen->c0 > 0) return {material.mie_gruneisen->c0, material.mie_gruneisen->s};
  return {std::sqrt(material.bulk_modulus() / material.density), 1.25};
}

ShockState lattice_shock(const std::string& lattice, double wave_speed, double beta, double strain) {
  return state(lattice_bonds(lattice), wave_speed, beta, strain);
}

ShockState lattice_shock_at(const std::string& lattice, double wave_speed, double beta, double particle_velocity) {
  return state_at(lattice_bonds(lattice), wave_speed, beta, particle_velocity);
}

namespace {

double solve_repulsion_share(const std::string& lattice, double wave_speed, const Hugoniot& hugoniot) {
  const LatticeBonds l = lattice_bonds(lattice);
  if (!(wave_speed > 0) || !(hugoniot.c0 > 0)) return 1.0;
  const double u = hugoniot_match_velocity;
  const double target = hugoniot.c0 + hugoniot.s * u;
  // A share too small for the lattice to reach u_p below 90 % compression is too soft.
  auto speed = [&](double beta) {
    if (state(l, wave_speed, beta, max_strain).particle_velocity < u) return 0.0;
    return state_at(l, wave_speed, beta, u).shock_speed;
  };
  double lo = minimum_repulsion_share, hi = 1.0;
  if (speed(lo) >= target) return lo;
  if (speed(hi) <= target) return hi;
  for (int it = 0; it < 60; ++it) {
    double mid = 0.5 * (lo + hi);
    (speed(mid) < target ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

double repulsion_share(const std::string& lattice, double wave_speed, const Hugoniot& hugoniot) {
  // A pure function of its arguments, solved once per set of them: every construction of the
  // bond and contact effects (repartitions, conversions) asks again.
  if (!std::isfinite(wave_speed) || !std::isfinite(hugoniot.c0) || !std::isfinite(hugoniot.s))
    return solve_repulsion_share(lattice, wave_speed, hugoniot);  // no ordered key
  static std::map<std::tuple<std::string, double, double, double>, double> solved;
  const auto key = std::make_tuple(lattice, wave_speed, hugoniot.c0, hugoniot.s);
  if (auto it = solved.find(key); it != solved.end()) return it->second;
  return solved[key] = solve_repulsion_share(lattice, wave_speed, hugoniot);
}

double repulsion_share(const Model& model, std::int32_t body) {
  const Body& b = model.bodies.at(static_cast<std::size_t>(body));
  const Material& m = model.materials.at(static_cast<std::size_t>(b.material));
  if (b.calibration && b.calibration->wave_speed > 0)
    return repulsion_share(b.calibration->lattice, b.calibration->wave_speed, material_hugoniot(m));
  return repulsion_share("fcc", std::sqrt(m.p_wave_modulus() / m.density), material_hugoniot(m));
}

}  // namespace shard::dem
