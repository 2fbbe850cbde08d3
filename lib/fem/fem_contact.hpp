// Effect `fem_contact`: penalty contact between the exterior surfaces of different FEM bodies,
// node to face and both ways (each body's surface nodes against the other bodies' faces).
//
// A surface node that lies behind a face of another body, at a depth 0 < g <= g_max below the
// plane of one of the face's two triangles (along its outward normal) with its projection on
// that plane inside the triangle, is pushed out along the normal with f = k g; the reaction
// -w_i f goes to the triangle's nodes by the barycentric weights w_i of the projection. Of the
// faces a node is behind, the shallowest acts: one pair per node, so a node under the edge of
// two coplanar faces is pushed once. Every body's nodes meet the others' faces, so no mesh is
// the master and two meshes of different sizes do not interpenetrate at the finer one's nodes
// (the symmetric node-to-segment treatment; Hallquist, LS-DYNA Theory Manual §23.8).
// g_max is half the thickness V0 / A of the face's element under the face: a node deeper than
// that is taken to be inside the other body, not in contact with its surface. A node never
// meets the faces of a body one of its own faces belongs to, so bodies joined by shared nodes
// meet each other away from the joint only through nodes of their own; a body folding onto
// itself is not treated (its nodes pass its own faces).
// A pair that begins deeper than a node can come through a face's front in one step (a quarter
// of g_max, the kinematic bound below) and than the node pushed before (a face that erosion
// uncovered under it, a face it reached from the side or from a neighbouring face) starts with
// an offset, the part of the depth beyond that, which is not pushed back (f = k (g - offset),
// the offset never above the depth): the node goes on pushing as hard as before and the new
// pair injects no energy. The pairs and offsets are state (Mesh::node_contact_pair).
// k is the penalty stiffness of masspoint_contact (fem/surface.hpp). The contact is elastic:
// what colliding structures dissipate, their elements dissipate. The stored energy
// sum k g^2 / 2 is the ledger term `fem_contact`; a pair that ends with the node inside (past
// g_max, or its face eroded) takes its energy with it, which is booked in the dissipated term
// `fem_contact_released`: per step, minus the work of the contact forces minus the change of
// the stored energy, the work being that of the two half kicks, exact for any sequence of
// steps (as masspoint_contact books its own).
// Time step: the rows of each pair's stiffness (the node k, face node i w_i k, summed per node
// over the pairs it takes part in; Gershgorin, fem/surface.hpp); for a node within reach of
// another body's face, the row of the pair it would make; and a kinematic bound: such a node
// moves at most a quarter of that face's g_max per step relative to the face, so no node passes
// the depth window in one step.
// Order and scope (docs/parallel.md): the nodes meet their faces in node order and each node
// its candidate faces in surface order; a rank evaluates every local surface node (its halo
// holds every face an owned node or the faces of its owned nodes can meet), books the pairs of
// the nodes it books and the work on the nodes it books.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "dem/neighbour_grid.hpp"
#include "engine/effect.hpp"
#include "fem/solid.hpp"
#include "fem/surface.hpp"

namespace shard::fem {

class FemContact : public Effect {
 public:
  explicit FemContact(Model& model);
  [[nodiscard]] std::string_view name() const override { return "fem_contact"; }
  void add_forces(Model& model) override;
  [[nodiscard]] double stable_dt(const Model& model) const override;
  // Books the step's released energy; after erosion the surface is rebuilt and the forces of
  // the next half kick evaluated on it.
  bool after_step(Model& model, double dt) override;
  void report(const Model& model, std::vector<EnergyTerm>& terms, std::vector<Counter>& counters) const override;
  void restore(const std::vector<EnergyTerm>& terms, const std::vector<Counter>& counters) override;

 private:
  struct Pair {
    std::size_t node;                   // the surface node behind the face
    std::size_t face;                   // into surface_.faces()
    std::array<std::size_t, 3> corner;  // the triangle's nodes
    std::array<double, 3> weight;       // barycentric weights of the node's projection
    Vec3 force;                         // N, on the node (its corners take -w_i times it)
    double stiffness;                   // N/m
    double depth;                       // m
  };
  void rebuild_surface(const Model& model);
  // Calls f(face) for each face of another body whose centroid (last evaluation) is within its
  // extent and g_max of surface node s at x.
  template <class F>
  void for_each_face_in_reach(const Model& model, std::size_t s, const Vec3& x, F&& f) const;
  void find_contacts(Model& model);
  // Power of the pairs' forces at the present velocities over the booked nodes, term by term.
  void append_power(const Model& model, const std::vector<Pair>& pairs, std::vector<double>& out) const;
  void book_released(double dt);

  std::shared_ptr<Solid> solid_;
  ExteriorSurface surface_;
  std::int64_t surface_version_ = -1;
  std::vector<std::size_t> surface_node_;  // sorted
  std::vector<std::uint32_t> body_start_;  // per surface node: its faces' bodies in node_bodies_
  std::vector<std::int32_t> node_bodies_;
  std::vector<std::array<std::uint32_t, 4>> face_slot_;  // per face: its nodes' places in surface_node_
  std::vector<double> depth_limit_;  // g_max per face, m
  double reach_ = 0;                 // m, largest face extent + g_max
  dem::NeighbourGrid grid_;
  std::vector<Vec3> centroid_;     // per face, last evaluation
  std::vector<Vec3> node_normal_;  // per surface node: the sum of its faces' area vectors
  std::vector<std::uint8_t> near_other_;  // per surface node: within reach of another body's faces
  std::vector<double> extent_;     // per face: centroid to farthest corner, last evaluation
  std::vector<std::size_t> candidates_;
  std::vector<Pair> pairs_, previous_pairs_;
  std::vector<double> pushed_depth_;  // m, per node: the depth its pair pushed at the last evaluation
  double pair_dt_ = std::numeric_limits<double>::infinity();
  std::vector<double> start_power_, step_power_;        // W, as in masspoint_contact
  std::vector<double> pair_energy_, accounted_energy_;  // J, booked pairs now and at the last booked step
  bool evaluated_ = false;
  ExactSum released_;
  std::vector<std::pair<std::size_t, Vec3>> before_;  // node forces before the last evaluation's pushes
  std::vector<std::int64_t> node_seen_;               // evaluation that saved the node
  std::int64_t evaluation_ = 0;
};

}  // namespace shard::fem
