// Connected components of a model: the fragments of DESIGN.md §5. A fragment is a connected
// component of the graph whose vertices are the particles and the FEM nodes and whose edges are
// the intact bonds, the intact elements and the coupling ties (docs/fragments.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/model.hpp"

namespace shard::fragments {

// Union–find with union by size and path halving: amortised O(α(N)) per operation,
// so labelling N particles and M bonds costs O(N + M α(N)), linear in practice.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n);
  [[nodiscard]] Index find(Index x);
  // Joins the sets of a and b; returns false when they were already one set.
  bool unite(Index a, Index b);
  [[nodiscard]] std::size_t size() const { return parent_.size(); }

 private:
  std::vector<Index> parent_;
  std::vector<Index> set_size_;
};

// Fragment label of every particle and node (0 .. F-1) and F. Labels are numbered in order of
// the smallest member, particles before nodes (particle k is member k, node n member N + n), so
// the result does not depend on the order in which bonds or elements are stored (and therefore
// not on how many ranks wrote the file).
struct Labels {
  std::vector<Index> particle_fragment;  // [N]
  std::vector<Index> node_fragment;      // [FEM nodes]
  std::size_t count = 0;                 // F
};

// The fragments of a model: particles joined by their intact bonds (broken == 0), the nodes of
// every intact element (neither eroded nor converted into particles) joined to each other, and
// every particle tied to the mesh (coupling: hybrid pairs, supports, virtuals) joined to its
// node or to its element's nodes while that element is intact. A particle without intact bonds
// or ties, or a node without an intact element, is a fragment of its own. A node without mass
// (its mass moved to particles by a hybrid pair or a conversion) belongs to its component's
// fragment but makes none: alone, or with other such nodes only, it is labelled -1. Bond, tie
// and element indices must be in range. Without `mesh` (a model whose mesh no stage has
// moved, see moves_mesh) only the particles and their bonds count, and every node's label is -1.
Labels label_components(const Model& model, bool mesh = true);

// A run of these effects moves the FEM mesh (fem_elastic is among them), so its nodes are
// members of the fragments; the DEM stage's FEM bodies wait for the plate stage and are not.
[[nodiscard]] bool moves_mesh(const std::vector<std::string>& effects);

// An element counts as intact: not eroded and not converted.
[[nodiscard]] bool intact_element(const Model& model, std::size_t element);

}  // namespace shard::fragments
