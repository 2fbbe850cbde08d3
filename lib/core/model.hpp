// The state of a shard model: what the discretizer builds, the runners advance and every
// stage writes (DESIGN.md §3, §4.2). Plain data, SI units, structure of arrays.
#pragma once

#include <Eigen/Core>
#include <array>
#include <limits>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace shard {

using Vec3 = Eigen::Vector3d;
using Index = std::int64_t;

// Johnson–Cook flow stress sigma_y = (A + B eps_p^n)(1 + C ln eps_dot*)(1 - T*^m).
struct JohnsonCook {
  double A = 0;                   // Pa
  double B = 0;                   // Pa
  double n = 0;
  double C = 0;
  double m = 1;
  double reference_strain_rate = 1.0;  // 1/s
  double melt_temperature = 0;         // K; 0 disables thermal softening
  double room_temperature = 293.0;     // K
};

// Johnson–Cook fracture strain eps_f = [D1 + D2 exp(D3 sigma*)][1 + D4 ln eps_dot*][1 + D5 T*],
// sigma* = -p / sigma_eq the stress triaxiality (Johnson & Cook 1985).
struct JohnsonCookFailure {
  double D1 = 0, D2 = 0, D3 = 0, D4 = 0, D5 = 0;
};

// Mie–Grüneisen EOS on the linear U_s = c0 + s u_p Hugoniot.
struct MieGruneisen {
  double c0 = 0;      // m/s
  double s = 0;
  double gamma0 = 0;
};

// DEM calibration of one body's lattice (docs/dem-calibration.md): the bond stiffness that
// makes the lattice's longitudinal wave speed the continuum c_L, and what E and nu follow.
struct DemCalibration {
  std::string lattice;            // "fcc" or "sc"
  double spacing = 0;             // nearest-neighbour distance, m
  double bond_stiffness = 0;      // N/m
  double wave_speed = 0;          // c_L of the lattice (= continuum c_L), m/s
  double youngs_modulus = 0;      // E of the lattice, Pa
  double poisson_ratio = 0;       // nu of the lattice
};

struct Material {
  std::string name;               // scene name
  std::string library;            // entry of data/materials.yaml it came from
  std::string source;             // where the constants come from
  double density = 0;             // kg/m^3
  double youngs_modulus = 0;      // Pa
  double poisson_ratio = 0;
  double specific_heat = 0;       // J/(kg K); 0 when unknown
  std::optional<double> failure_stretch;  // critical bond stretch (DEM); none: bonds never fail
  std::optional<double> erosion_strain;   // effective plastic strain at which FEM elements erode
  std::optional<double> conversion_strain;  // FEM->DEM conversion strain (shard-couple)
  std::optional<JohnsonCook> johnson_cook;
  std::optional<JohnsonCookFailure> johnson_cook_failure;  // FEM ductile damage (with johnson_cook)
  std::optional<MieGruneisen> mie_gruneisen;

  [[nodiscard]] double bulk_modulus() const { return youngs_modulus / (3.0 * (1.0 - 2.0 * poisson_ratio)); }
  [[nodiscard]] double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
  // Constrained (1D-strain) modulus and longitudinal wave speed c_L.
  [[nodiscard]] double p_wave_modulus() const { return bulk_modulus() + 4.0 / 3.0 * shear_modulus(); }
};

enum class Method { dem, fem, masspoints };

struct Body {
  std::string name;
  Method method = Method::dem;
  std::int32_t material = 0;      // index into Model::materials
  double spacing = 0;             // particle spacing or element size, m
  Vec3 velocity = Vec3::Zero();   // initial, m/s
  double analytic_volume = 0;     // of the shape, m^3
  std::optional<DemCalibration> calibration;  // dem bodies
};

// DEM particles (and mass points) as structure of arrays.
struct Particles {
  std::vector<Index> id;
  std::vector<Vec3> position;     // m
  std::vector<Vec3> velocity;     // m/s
  std::vector<Vec3> force;        // N; runtime only
  std::vector<double> radius;     // m
  std::vector<double> mass;       // kg
  std::vector<double> volume;     // m^3
  std::vector<std::int32_t> material;
  std::vector<std::int32_t> body;

  [[nodiscard]] std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
};

// Bonds as an edge list with i < j (particle indices); the runners build per-particle
// adjacency from it.
struct Bonds {
  std::vector<Index> i, j;
  std::vector<double> rest_length;  // m
  std::vector<double> stiffness;    // N/m
  std::vector<std::uint8_t> broken;

  [[nodiscard]] std::size_t size() const { return i.size(); }
  void resize(std::size_t n);
};

// Hexahedral FEM mesh: nodes are mass points, elements carry their material state.
// Node order of a hex8 is the VTK_HEXAHEDRON order.
struct Mesh {
  std::vector<Index> node_id;
  std::vector<Vec3> node_position;  // m
  std::vector<Vec3> node_velocity;  // m/s
  std::vector<Vec3> node_force;     // N; runtime only
  std::vector<double> node_mass;    // kg (lumped)
  std::vector<std::array<Index, 8>> hex8;
  std::vector<std::int32_t> element_material;
  std::vector<std::int32_t> element_body;
  std::vector<std::uint8_t> eroded;
  std::vector<double> plastic_strain;          // effective plastic strain
  std::vector<double> damage;                  // Johnson–Cook damage, sum of d eps_p / eps_f (fails at 1)
  std::vector<std::array<double, 6>> stress;   // Cauchy, Voigt order xx yy zz yz xz xy, Pa
  std::vector<double> internal_energy;         // J (per element)
  // State of the FEM solid kept for a restart (docs/fem.md); empty / 0 until a solid is built.
  std::vector<double> reference_volume;        // V0 per element, m^3 (undeformed)
  std::vector<double> reference_dt;            // L0 / c0 per element, s (undeformed, elastic wave speed)
  double stable_dt = 0;                        // s, the solid's stable step at the last force evaluation
  // Mass-point contact pairs at the last force evaluation: (particle index, element * 6 +
  // local face), the initial penetration not pushed back on a face that erosion uncovered
  // (m, else 0) and the normal force of the pair's dashpot (N).
  std::vector<std::array<std::int64_t, 2>> contact_pair;
  std::vector<double> contact_offset;
  std::vector<double> contact_dashpot;
  // FEM body contact (fem_contact): (node, element * 6 + local face) of each node behind a face
  // of another body at the last force evaluation, sorted, and the part of its depth not pushed
  // back (m).
  std::vector<std::array<std::int64_t, 2>> node_contact_pair;
  std::vector<double> node_contact_offset;
  // Stiffness-form hourglass control (docs/fem.md): per element the hourglass generalized
  // forces Q_a of the four modes (Q_a,x Q_a,y Q_a,z for a = 0..3, N) and the energy they store
  // (J); empty under the viscous form.
  std::vector<std::array<double, 12>> hourglass_force;
  std::vector<double> hourglass_energy;

  [[nodiscard]] std::size_t node_count() const { return node_position.size(); }
  [[nodiscard]] std::size_t element_count() const { return hex8.size(); }
  void resize_nodes(std::size_t n);
  void resize_elements(std::size_t n);
  // Takes element e's stored energies out of the mesh (erosion, conversion): returns its
  // internal energy plus its stored hourglass energy (J) and zeroes them, its stress and its
  // hourglass forces.
  double take_element_energy(std::size_t e);
  // Sorts node_contact_pair (and the offsets with it) by (node, face).
  void sort_node_contact_pairs();
};

// Debris as free mass points (shard-fragments output, shard-plate input).
struct MassPoints {
  std::vector<Vec3> position, velocity;
  std::vector<double> mass, radius;
  std::vector<Index> fragment;

  [[nodiscard]] std::size_t size() const { return position.size(); }
  void resize(std::size_t n);
};

// Prescribed velocity components on a set of particles and nodes; NaN leaves a component free.
struct BoundaryCondition {
  std::string name;
  std::vector<Index> particles;
  std::vector<Index> nodes;
  Vec3 velocity = Vec3::Constant(std::numeric_limits<double>::quiet_NaN());
};

// A probe attached to the particle or node nearest to its requested position.
struct Tracer {
  enum class Target { particle, node };
  std::string name;
  Vec3 requested_position = Vec3::Zero();
  Target target = Target::particle;
  Index index = 0;
};

// FEM–DEM coupling (seed §2, docs/coupling.md). Variant (a): hybrid mass points, an FEM node
// and a DEM particle that move as one point; (b): support particles on the interface placed
// from the FEM shape functions, their bond forces fed back to the nodes; (c): virtual
// particles embedded in the elements of an overlap zone, forces fed back to all 8 nodes.
enum class CouplingVariant { a, b, c };

struct CouplingInterface {
  std::string name;
  std::int32_t fem_body = 0;        // index into Model::bodies
  std::int32_t dem_body = 0;
  CouplingVariant variant = CouplingVariant::a;
  double overlap = 0;               // variant (c): depth of the overlap zone into the FEM, m
  bool conversion = false;          // elements of fem_body may convert into particles (on the fly)
  Vec3 conversion_min = Vec3::Constant(-std::numeric_limits<double>::infinity());  // where, m
  Vec3 conversion_max = Vec3::Constant(std::numeric_limits<double>::infinity());
  std::int32_t conversion_seeds = 2;  // particles per element edge when an element converts
};

// Slaved particles are columns: particle index, embedding element, natural coordinates xi in
// [-1, 1]^3 of that element (x = sum_a N_a(xi) x_a), and the interface they belong to.
struct SlavedParticles {
  std::vector<Index> particle;
  std::vector<Index> element;
  std::vector<std::array<double, 3>> xi;
  std::vector<std::int32_t> interface;
  [[nodiscard]] std::size_t size() const { return particle.size(); }
};

struct Coupling {
  std::vector<CouplingInterface> interfaces;
  std::vector<Index> hybrid_particle, hybrid_node;  // variant (a) pairs
  std::vector<std::int32_t> hybrid_interface;
  SlavedParticles support;                          // variant (b)
  SlavedParticles virtuals;                         // variant (c) and conversion ties
  std::vector<Vec3> node_reference;                 // reference node positions (conversion strain), m
  std::vector<std::uint8_t> converted;              // per element: converted into particles
  std::int64_t revision = 0;                        // runtime: bumped whenever the sets above change
  [[nodiscard]] bool empty() const { return interfaces.empty(); }
};

// Run settings from the scene's `run:` and `effects:` keys.
struct RunSettings {
  double t_end = 0;                 // s
  double dt_safety = 0.5;           // fraction of the stable time step
  double output_every = 0;          // s; 0: only the final state
  double probe_every = 0;           // s, /history rows and tracer samples; 0: output_every / 10
  std::optional<double> dt;         // user time step, s (refused if above stable)
  std::vector<std::string> effects; // empty: infer ("auto")
  // With `effects` empty: names added to and removed from the inferred set.
  std::vector<std::string> effects_add, effects_remove;
  std::string hourglass = "viscous";            // FEM hourglass control form: viscous | stiffness
  std::optional<double> hourglass_coefficient;  // Q_hg; none: the form's default (docs/fem.md)
  double masspoint_damping = 1;     // damping ratio of the debris-wall contact; 0: elastic (docs/fem.md)
  // Share of the debris-wall dashpot's work that heats the struck element (0: none); no value:
  // the shock partition Z_p / (Z_p + Z_t) of the two materials (docs/fem.md, "Impact heating").
  std::optional<double> impact_heating = 0.0;
};

struct Model {
  std::string scene_text;           // the YAML the model was built from
  std::string scene_name;
  std::map<std::string, std::string> scene_parameters;  // the scene's parameters as discretized (after --set)
  RunSettings run;
  std::vector<Material> materials;
  std::vector<Body> bodies;
  Particles particles;
  Bonds bonds;
  Mesh mesh;
  MassPoints masspoints;
  std::vector<BoundaryCondition> boundary;
  std::vector<Tracer> tracers;
  Coupling coupling;
  double time = 0;                  // s
  std::int64_t step = 0;
};

}  // namespace shard
