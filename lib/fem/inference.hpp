// Which FEM effects a model needs when its scene says `effects: auto` (DESIGN.md §3).
#pragma once

#include <array>
#include <string_view>
#include <vector>

#include "core/model.hpp"

namespace shard::fem {

// The FEM effects, in effect-table order.
inline constexpr std::array<std::string_view, 8> effect_names = {"fem_elastic",          "plasticity", "eos",
                                                                 "artificial_viscosity", "hourglass",  "erosion",
                                                                 "masspoint_contact",    "fem_contact"};

bool needs_fem(const Model& model);                // a mesh with live elements
bool needs_plasticity(const Model& model);         // an element material with Johnson–Cook constants
bool needs_eos(const Model& model);                // an element material with Mie–Grüneisen constants
// Shocks are expected: plasticity or an EOS is active, debris mass points are present, or
// an FEM body starts moving.
bool needs_artificial_viscosity(const Model& model);
// An element material has an erosion strain, or debris can crush elements.
bool needs_erosion(const Model& model);
// A mesh, and particles of a masspoints body or of a DEM body (every DEM particle not tied to
// the mesh meets the exterior FEM faces through `masspoint_contact`, as mass points do).
bool needs_masspoint_contact(const Model& model);
// Live elements of two or more FEM bodies (whose surfaces may meet).
bool needs_fem_contact(const Model& model);

}  // namespace shard::fem
