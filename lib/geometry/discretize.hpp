// Scene -> Model (DESIGN.md §1, shard-discretize): materials from the library with the
// scene's overrides, DEM lattices with calibrated bonds, FEM hex meshes with lumped mass,
// mass-point bodies, boundary sets, tracers and run settings.
//
// Bodies joined through `joined_with` form one group: they must share method (dem), lattice
// and spacing, are filled with one lattice (a point belongs to the first body of the group in
// scene order that contains it) and are bonded across their interfaces. Bodies of different
// groups must not overlap: a particle or element centre of one lying inside another's solid
// is an InputError naming both.
#pragma once

#include <string>
#include <vector>

#include "core/model.hpp"
#include "io/scene.hpp"
#include "materials/library.hpp"

namespace shard::geometry {

struct BodyReport {
  std::string name;
  Method method = Method::dem;
  std::size_t particles = 0;            // dem and masspoints
  std::size_t elements = 0, nodes = 0;  // fem
  double analytic_volume = 0;           // m^3
  double analytic_mass = 0;             // kg
  double volume = 0;                    // discretized: sum of particle volumes or element volumes
  double mass = 0;                      // discretized, kg
  double min_jacobian_ratio = 1;        // fem: smallest corner Jacobian over the element's mean (check_quality)
  double max_aspect_ratio = 1;          // fem: largest edge over the shortest
};

struct DiscretizeReport {
  std::vector<BodyReport> bodies;
  std::size_t bonds = 0;
  std::size_t interior_particles = 0;  // dem particles with the full coordination number
  std::size_t lattice_candidates = 0;  // grid points tested against the solids
  double seconds = 0;                  // wall time of discretize()
  double cpu_seconds = 0;              // CPU time of discretize() (the figure on a busy machine)
  std::size_t model_bytes = 0;         // memory of the model's arrays
};

// Run-time memory a model is planned with, per DEM particle (its bonds and contact lists
// included: 808 B measured on the DEM benchmark, 902 B on the satellite's spreading cloud;
// docs/benchmarks.md) and per hex8 element with its nodes (279 B measured on the FEM benchmark).
inline constexpr double planned_bytes_per_particle = 1000;
inline constexpr double planned_bytes_per_element = 400;

// max_bytes > 0: before any body is filled, the particle and element counts are estimated
// from the shapes' volumes, and a scene whose run would need more memory than that is refused
// (InputError naming the largest body, its count and the memory).
Model discretize(const io::Scene& scene, const materials::Library& library, DiscretizeReport* report = nullptr,
                 double max_bytes = 0);

// The FEM bodies of a model's scene meshed again at element size `element_size` (m): the
// plate stage's own resolution, independent of the model's DEM bodies. The scene is the
// model's text with the parameters it was discretized with; materials and run settings are the
// model's (no library is read); DEM and mass-point bodies, their boundary sets and tracers and
// the coupling are left out. InputError if the scene has no FEM body.
Model remesh_fem(const Model& model, double element_size);

// Memory held by the per-particle, per-bond and per-element arrays of a model.
std::size_t model_bytes(const Model& model);

// The closing summary: a table of bodies (counts, analytic and discretized volume and mass),
// bonds, memory and speed.
std::string format_report(const DiscretizeReport& report);

}  // namespace shard::geometry
