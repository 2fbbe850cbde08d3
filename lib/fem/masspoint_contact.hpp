// Effect `masspoint_contact`: penalty contact between mass points (the particles of a
// `masspoints` body and every DEM particle not tied to the mesh, spheres of their radius) and
// the exterior faces of the FEM mesh.
//
// The particles of a DEM body that a coupling interface ties to an FEM body do not meet that
// FEM body's faces: the two are one material, joined at the interface and through the
// conversions that move it (a converted element's particles start against the faces of its
// live neighbours). They meet every other FEM body as any point does, so a piece that breaks
// off a coupled part hits the rest of the structure. (Which of its own FEM body's faces a
// broken-off piece could meet without meeting the interface is not decided: it passes them.)
//
// The exterior surface is the set of faces of non-eroded elements that no other non-eroded
// element shares; it is rebuilt whenever an element erodes, so debris reaches the faces that
// erosion uncovers. Each quadrilateral face is split into two triangles; a sphere of radius r
// whose centre lies at signed distance d (along the outward normal) from the closest point of
// a triangle, with -r < d < r, is pushed out along the normal with f = k (r - d) when that point
// is inside the triangle, and along the line from it with f = k (r - |gap|) when it is on an
// edge or corner (on either side of the plane, so the depth is continuous there); the reaction
// is spread over the triangle's nodes by the barycentric weights of the closest point. A mass
// point whose centre has passed more than r behind every face it meets is not held back: it
// keeps flying. The face stiffness follows the LS-DYNA segment form k = f_s K A^2 / V
// (Hallquist, LS-DYNA Theory Manual §23.8) with f_s = 1, K the element's bulk modulus and
// A^2 / V taken on the reference element as V0^(1/3).
// The stored penalty energy sum k (r - d)^2 / 2 is the ledger term `masspoint_contact`.
// Debris at hypervelocity does not bounce: it is destroyed on the wall and lines its crater,
// the impact perfectly inelastic (the coefficient of restitution of metals falls with the
// impact speed, Johnson, "Contact Mechanics", 1985, §11.4, and is near zero where the
// pressures exceed the strength many times over). A normal dashpot c = 2 z sqrt(k m*) on the
// approach speed (m* the reduced mass of the point and the face's closest point) gives each
// pair a damping ratio z (`run.masspoint_damping`, default 1); the total normal force never
// pulls (k (r - d) + c v_approach >= 0), so at z = 1 a point leaves a resting face at e^-2 =
// 0.135 of its approach speed, at z = 0 the contact is elastic. The dashpot's work is the
// dissipated term `masspoint_impact`: the heat, melt and cratering of debris and wall below
// the scale of the elements, of which the wall may keep a share h (`run.impact_heating`, off
// unless set): each pair's dashpot work, times h, heats the element of its face (its internal
// energy, so its temperature and EOS pressure), and `masspoint_impact` keeps the rest; h may be
// the shock partition Z_p / (Z_p + Z_t), Z = sqrt(rho K) of the point's and the element's
// material (1/2 when the point has no elastic constants); docs/fem.md, "Impact heating".
// A face that erosion uncovers under a sphere is already penetrated: its pair starts with an
// offset, the part of that penetration beyond the depth the sphere had against the surface at
// the previous evaluation (f = k (depth - offset), the offset shrinking with the depth), so the
// sphere goes on pushing the uncovered layer as hard as the eroded one and the exposure
// injects no penalty energy.
// A contact can also end with the sphere inside the surface: the face erodes or the point
// passes more than r behind it. The penalty energy such a jump removes is booked in the dissipated term
// `masspoint_contact_released`: per step, minus the work of the penalty forces on points and
// nodes minus the change of the stored energy. The work is that of the two half kicks, exact
// for any sequence of steps: dt/4 (f_n . (v_n + v_n+1/2) + f_n+1 . (v_n+1/2 + v_n+1)); the
// dashpot's is booked the same way. For a contact that comes and goes smoothly the released
// term stays at the integrator's error; with it the ledger closes through erosion and perforation.
// (Pairs, offsets and dashpot forces: Mesh::contact_pair, contact_offset, contact_dashpot.)
// Order and scope (for a decomposed run, docs/parallel.md): each point meets its faces in
// surface order, so a node or point adds its contact terms in the same order whatever else
// the model holds; energies, work and counts are exact sums over the booked points (pairs,
// point terms) and nodes (node terms); the time-step bounds come from the pairs and points
// themselves, not from a property of the whole mesh.
#pragma once

#include <array>
#include <limits>
#include <memory>
#include <vector>

#include "dem/neighbour_grid.hpp"
#include "engine/effect.hpp"
#include "fem/solid.hpp"
#include "fem/surface.hpp"

namespace shard::fem {

class MasspointContact : public Effect {
 public:
  explicit MasspointContact(Model& model);
  [[nodiscard]] std::string_view name() const override { return "masspoint_contact"; }
  void add_forces(Model& model) override;
  // min of the penalty bound over the points in contact (each point's and each of its nodes'
  // row of the contact stiffness and damping, see find_contacts), the bound of the pair each
  // point about to touch a face would make, and the kinematic bound: a mass point that could reach a
  // face within two of that face's element time steps (the reference L0 / c0) at its speed
  // relative to the face moves at most a quarter of its radius per step relative to it, so no
  // face is stepped over.
  [[nodiscard]] double stable_dt(const Model& model) const override;
  // Books the released penalty energy of the step (see above). When elements eroded in the
  // step (the effect `erosion` runs before this one), the surface is rebuilt and the contact
  // forces of the next half kick re-evaluated on it; the energy of the pairs whose face went
  // is released at once.
  bool after_step(Model& model, double dt) override;
  void report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const override;
  void restore(const std::vector<EnergyTerm>& terms, const std::vector<Counter>& counters) override;

  [[nodiscard]] std::size_t exterior_faces() const { return surface_.faces().size(); }
  [[nodiscard]] const std::vector<std::size_t>& masspoints() const { return points_; }

 private:
  void rebuild_surface(const Model& model);
  // The sphere-face penetrations at the current positions: forces, pair_energy_, contacts_, pushes_.
  void find_contacts(Model& model);
  // points_, for the present particles and coupling ties.
  void select_points(const Model& model);
  // The point's body and the element's body are coupled (see above).
  [[nodiscard]] bool blocked(const Model& model, std::size_t point, std::size_t element) const;
  // The step's released energy (see above), exact, and its impact heat into the elements.
  void book_released(Model& model, double dt);

  std::shared_ptr<Solid> solid_;
  std::vector<std::size_t> points_;  // particle indices of the mass points
  std::size_t selected_particles_ = 0;                // particles when points_ was selected
  std::int64_t selected_revision_ = -1;               // Coupling::revision then
  std::vector<std::array<std::int32_t, 2>> coupled_;  // sorted (DEM body, FEM body) of the interfaces
  ExteriorSurface surface_;
  std::int64_t surface_version_ = -1;
  dem::NeighbourGrid grid_;
  std::vector<Vec3> centroid_;        // of the faces near mass points, for the grid
  std::vector<std::size_t> near_face_;
  std::vector<std::size_t> candidates_;  // faces near one point, in surface order
  std::vector<Vec3> face_centroid_;   // per face of the surface, last evaluation
  std::vector<double> face_extent_;   // m, per face: centroid to farthest corner
  double pair_dt_ = std::numeric_limits<double>::infinity();  // s, penalty bound of the booked points
  Vec3 mesh_lo_ = Vec3::Zero(), mesh_hi_ = Vec3::Zero();  // bounding box of the surface, last evaluation
  double face_radius_ = 0;            // m, largest centroid-to-corner distance of a face, last evaluation
  std::int64_t contacts_ = 0;         // sphere-face contacts of booked points at the last evaluation
  // Contact forces of the last and the previous evaluation on the points and nodes they act
  // on (index into particles or nodes), for the work of the step.
  struct Push {
    std::size_t index;
    bool node;
    Vec3 force;    // N
    Vec3 dashpot = Vec3::Zero();  // N, the dashpot's share of force
  };
  std::vector<Push> pushes_, previous_pushes_;
  // The dashpot force of each heating pair (share > 0) of the last and the previous evaluation
  // (on the point; its nodes take -w times it), for the heat its work puts into the face's element.
  struct PairDashpot {
    std::size_t element, point;
    std::array<std::size_t, 3> node;
    std::array<double, 3> weight;
    Vec3 force;    // N
    double share;  // of the work that heats the element
  };
  std::vector<PairDashpot> pair_dashpots_, previous_pair_dashpots_;
  // The forces of points and nodes before this effect added its pushes (once per index), so
  // that a rebuild of the surface after erosion gives the bits a fresh evaluation would.
  std::vector<Push> before_;
  std::vector<std::int64_t> node_seen_, point_seen_;  // evaluation that saved the index
  std::int64_t evaluation_ = 0;
  // The power of the booked pushes' penalty and dashpot parts at some velocities, term by term.
  // heating: per pair, its element and the share of its dashpot's power that heats it.
  struct Power {
    std::vector<double> penalty, dashpot;  // W
    std::vector<std::pair<std::size_t, double>> heating;
    void clear() {
      penalty.clear();
      dashpot.clear();
      heating.clear();
    }
    void append(const Power& other) {
      penalty.insert(penalty.end(), other.penalty.begin(), other.penalty.end());
      dashpot.insert(dashpot.end(), other.dashpot.begin(), other.dashpot.end());
      heating.insert(heating.end(), other.heating.begin(), other.heating.end());
    }
  };
  void append_power(const Model& model, const std::vector<Push>& pushes, const std::vector<PairDashpot>& pairs,
                    Power& out) const;
  Power start_power_;  // the present pushes at the velocities of the step's start
  Power step_power_;   // the previous and present pushes at the half-step velocities
  std::vector<double> pair_energy_, accounted_energy_;  // J, booked pairs now (the stored energy) and at the last booked step
  bool evaluated_ = false;            // accounted_energy_ holds a state
  ExactSum released_;                 // J, ledger term masspoint_contact_released
  ExactSum impact_;                   // J, ledger term masspoint_impact
  ExactSum heat_;                     // J, what the impacts put into the booked elements (counter impact_heat)
  std::vector<double> point_impedance_;  // sqrt(rho K) per model material, 0 without elastic constants
  // Share of a pair's dashpot work that heats the element: run.impact_heating or the partition.
  [[nodiscard]] double heating_share(const Model& model, std::size_t point, std::size_t element) const;
  double damping_ratio_;              // z of the normal dashpot, run.masspoint_damping
  std::vector<double> depth_, previous_depth_;  // m, deepest pair of each particle, last evaluations
};

}  // namespace shard::fem
