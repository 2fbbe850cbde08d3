// The fragment catalogue of a model: bond-connected fragments and their properties
// (DESIGN.md §5, docs/fragments.md), its HDF5 group /fragments, its CSV, and the debris
// cloud /masspoints for shard-plate.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "core/model.hpp"
#include "io/h5.hpp"

namespace shard::fragments {

struct Options {
  // A fragment of fewer particles is below the resolution limit: its shape is set by the
  // lattice, not by the fracture. 27 = a 3×3×3 block, the smallest with an interior particle;
  // its L_c is about 4–5 particle diameters, the resolution limit the seed paper reports
  // (L_c ≈ 2 mm with 0.5 mm particles).
  std::int64_t min_particles = 27;
  // Resolution limit in length: this many mean particle diameters (seed paper, §4).
  double resolution_diameters = 4.0;
  // Catalogue the FEM nodes with the particles; false where no stage has moved the mesh (the
  // output of the DEM stage, whose FEM bodies wait for the plate stage): particles only.
  bool mesh = true;
};

// Columnar fragment properties; fragment k is row k of every column. Fragments are ordered
// by decreasing mass (ties by their smallest member, particles before nodes), so fragment 0 is
// the largest. A fragment holds particles, FEM nodes, or both (components.hpp).
struct Catalogue {
  std::vector<Index> particle_fragment;  // [N] fragment of each particle
  std::vector<Index> node_fragment;      // [FEM nodes] fragment of each node, -1 when not catalogued
  std::vector<std::int64_t> n_particles;
  std::vector<std::int64_t> n_nodes;
  std::vector<std::int64_t> n_elements;  // intact elements
  std::vector<double> mass;            // kg
  std::vector<Vec3> center;            // centre of mass, m
  std::vector<Vec3> velocity;          // centre-of-mass velocity, m/s
  std::vector<double> delta_v;         // |v - v_parent|, m/s (docs/fragments.md)
  std::vector<double> lc;              // NASA characteristic length, m
  std::vector<Vec3> extents;           // X, Y, Z, m
  std::vector<double> lc_mass;         // NASA mass-based L_c, m
  std::vector<double> area;            // average cross-section, m^2
  std::vector<double> area_to_mass;    // m^2/kg
  std::vector<std::int32_t> body;      // body supplying most of the mass
  std::vector<std::int32_t> material;  // material supplying most of the mass
  std::vector<std::uint8_t> resolved;  // n_particles >= min_particles, or an intact element

  std::int64_t min_particles = 0;
  double resolution_lc = 0;                // resolution_diameters × mean particle diameter, m
  std::int64_t approximate_diameters = 0;  // fragments whose X came from the direction search
  double eroded_node_mass = 0;             // kg on nodes left without an intact element (eroded)

  [[nodiscard]] std::size_t size() const { return mass.size(); }
};

// Labels the fragments of the model's particles and FEM nodes and measures them. `source`
// names the input in error messages. InputError for particles or nodes without positive mass
// or with non-finite position or velocity.
Catalogue extract(const Model& model, const Options& options, const std::string& source);

// The debris cloud: one mass point per particle, tagged with its fragment.
MassPoints debris_cloud(const Model& model, const Catalogue& catalogue);
// The debris cloud with each resolved fragment as one mass point that does not deform: a
// sphere of the fragment's volume (the sum of its particles') at its centre of mass, with its
// mass and centre-of-mass velocity; the particles of the unresolved fragments as in
// debris_cloud. The whole fragments come first (in catalogue order), then those particles (in
// particle order).
MassPoints whole_fragment_cloud(const Model& model, const Catalogue& catalogue);

// /fragments: every column of the catalogue, attributes count, min_particles,
// resolution_lc, approximate_diameters, eroded_node_mass.
void write_catalogue(h5::File& file, const Catalogue& catalogue);
// Reads and validates /fragments (rows agree; particle_fragment matches /particles).
Catalogue read_catalogue(const h5::File& file);

// One line per fragment with body and material names, SI units in the header.
void write_csv(const std::filesystem::path& path, const Model& model, const Catalogue& catalogue);

}  // namespace shard::fragments
