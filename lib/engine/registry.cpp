// The table of every effect shard knows (DESIGN.md §3). One row per effect:
// {name, summary, needed-by-model inference, factory}. Rows are in force order.
#include "engine/registry.hpp"

#include <algorithm>
#include <sstream>

#include "core/error.hpp"
#include "coupling/conversion.hpp"
#include "coupling/coupling_effect.hpp"
#include "dem/bond_failure.hpp"
#include "dem/bonds.hpp"
#include "dem/contact.hpp"
#include "dem/damping.hpp"
#include "dem/gravity.hpp"
#include "dem/inference.hpp"
#include "fem/artificial_viscosity.hpp"
#include "fem/eos.hpp"
#include "fem/erosion.hpp"
#include "fem/fem_contact.hpp"
#include "fem/fem_elastic.hpp"
#include "fem/hourglass.hpp"
#include "fem/inference.hpp"
#include "fem/masspoint_contact.hpp"
#include "fem/plasticity.hpp"

namespace shard {

const std::vector<EffectEntry>& effect_table() {
  static const std::vector<EffectEntry> table = {
      // DEM (lib/dem, docs/dem.md). bond_failure precedes bonds: failure is decided on the
      // state before the bond forces of that state are summed.
      {"bond_failure", "irreversible bond failure at the material's critical stretch", dem::needs_bond_failure,
       [](Model& m) { return std::make_unique<dem::BondFailureEffect>(m); }, {"bonds"}},
      {"bonds", "bonded-particle springs, stiffening repulsion in compression", dem::needs_bonds,
       [](Model& m) { return std::make_unique<dem::BondsEffect>(m); }},
      {"contact", "repulsive contact between unbonded particles (neighbour grid)", dem::needs_contact,
       [](Model& m) { return std::make_unique<dem::ContactEffect>(m); }},
      {"damping", "dashpots along intact bonds (only when listed)", [](const Model&) { return false; },
       [](Model& m) { return std::make_unique<dem::DampingEffect>(m); }, {"bonds"}},
      {"gravity", "uniform gravity -9.80665 m/s^2 along z (only when listed)", [](const Model&) { return false; },
       [](Model& m) { return std::make_unique<dem::GravityEffect>(m); }},
      // FEM (lib/fem, docs/fem.md). fem_elastic runs the one element loop; plasticity, eos,
      // artificial_viscosity, hourglass and erosion switch on their part of it.
      {"fem_elastic", "explicit hex8 solid: one-point FB element, Jaumann hypoelastic stress, lumped mass",
       fem::needs_fem, [](Model& m) { return std::make_unique<fem::FemElastic>(m); }},
      {"plasticity", "J2 radial return onto the Johnson-Cook flow stress", fem::needs_plasticity,
       [](Model& m) { return std::make_unique<fem::Plasticity>(m); }, {"fem_elastic"}},
      {"eos", "pressure from Mie-Grueneisen (or linear bulk) EOS", fem::needs_eos,
       [](Model& m) { return std::make_unique<fem::Eos>(m); }, {"fem_elastic"}},
      {"artificial_viscosity", "linear + quadratic bulk viscosity for shocks", fem::needs_artificial_viscosity,
       [](Model& m) { return std::make_unique<fem::ArtificialViscosity>(m); }, {"fem_elastic"}},
      {"hourglass", "Flanagan-Belytschko hourglass control (stiffness or viscous form, run.hourglass)", fem::needs_fem,
       [](Model& m) { return std::make_unique<fem::Hourglass>(m); }, {"fem_elastic"}},
      {"erosion", "element erosion by plastic strain, inversion or crushing; mass and energy booked",
       fem::needs_erosion, [](Model& m) { return std::make_unique<fem::Erosion>(m); }, {"fem_elastic"}},
      {"masspoint_contact", "penalty contact of debris mass points with exterior element faces",
       fem::needs_masspoint_contact, [](Model& m) { return std::make_unique<fem::MasspointContact>(m); },
       {"fem_elastic"}},
      {"fem_contact", "penalty contact between the exterior faces of different FEM bodies (node to face, both ways)",
       fem::needs_fem_contact, [](Model& m) { return std::make_unique<fem::FemContact>(m); }, {"fem_elastic"}},
      // Coupling (lib/coupling, docs/coupling.md). Last among the force effects: it moves the
      // bond forces of tied particles onto the FEM nodes after everything else has added its own.
      {"coupling", "FEM-DEM ties: hybrid points (a), support (b) and virtual (c) particles", coupling::needs_coupling,
       [](Model& m) { return std::make_unique<coupling::CouplingEffect>(m); }, {"fem_elastic"}},
      {"conversion", "on-the-fly FEM->DEM conversion of strained elements into pre-stretched bonded particles",
       coupling::needs_conversion, [](Model& m) { return std::make_unique<coupling::ConversionEffect>(m); },
       {"fem_elastic", "bonds"}},
  };
  return table;
}

namespace {

const EffectEntry* find_effect(const std::string& name) {
  const auto& table = effect_table();
  auto known = std::find_if(table.begin(), table.end(), [&](const EffectEntry& e) { return e.name == name; });
  return known == table.end() ? nullptr : &*known;
}

bool contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

}  // namespace

void check_effect_names(const std::vector<std::string>& names, const std::string& where) {
  for (const auto& name : names)
    if (!find_effect(name)) {
      std::ostringstream msg;
      msg << where << ": unknown effect '" << name << "'; known effects:";
      for (const auto& e : effect_table()) msg << ' ' << e.name;
      throw InputError(msg.str());
    }
}

void adjust_effects(Model& model, const std::vector<std::string>& add, const std::vector<std::string>& remove) {
  check_effect_names(add, "--add-effect");
  check_effect_names(remove, "--remove-effect");
  auto& run = model.run;
  auto erase = [](std::vector<std::string>& list, const std::string& name) {
    list.erase(std::remove(list.begin(), list.end(), name), list.end());
  };
  for (const auto& name : add) {
    if (!run.effects.empty() && !contains(run.effects, name)) run.effects.push_back(name);
    if (run.effects.empty() && !contains(run.effects_add, name)) run.effects_add.push_back(name);
    erase(run.effects_remove, name);
  }
  for (const auto& name : remove) {
    if (!run.effects.empty()) {
      erase(run.effects, name);
      if (run.effects.empty()) throw InputError("--remove-effect " + name + ": the scene's effect list would be empty");
    } else if (!contains(run.effects_remove, name)) {
      run.effects_remove.push_back(name);
    }
    erase(run.effects_add, name);
  }
}

std::vector<std::string> select_effects(const Model& model) {
  const auto& run = model.run;
  check_effect_names(run.effects, "effects");
  check_effect_names(run.effects_add, "effects.add");
  check_effect_names(run.effects_remove, "effects.remove");
  for (const auto& name : run.effects_add)
    if (contains(run.effects_remove, name)) throw InputError("effects: '" + name + "' is both added and removed");
  std::vector<std::string> chosen;
  for (const auto& entry : effect_table()) {  // table order, so forces always add in the same order
    const bool inferred = (entry.needed(model) || contains(run.effects_add, entry.name)) &&
                          !contains(run.effects_remove, entry.name);
    const bool on = run.effects.empty() ? inferred : contains(run.effects, entry.name);
    if (on) chosen.push_back(entry.name);
  }
  for (const auto& name : chosen)
    for (const auto& needed : find_effect(name)->requires_effects)
      if (!contains(chosen, needed))
        throw InputError("effects: '" + name + "' needs '" + needed + "', which the set (" +
                         (run.effects.empty() ? "inferred, with its additions and removals" : "listed") +
                         ") leaves out");
  return chosen;
}

std::vector<std::unique_ptr<Effect>> create_effects(Model& model, const std::vector<std::string>& names) {
  std::vector<std::unique_ptr<Effect>> effects;
  // With both active, `bonds` decides failure in its own pass over the bonds (dem/bonds.hpp):
  // it is built knowing `bond_failure`, which precedes it in the table.
  dem::BondFailureEffect* failure = nullptr;
  for (const auto& entry : effect_table()) {
    if (std::find(names.begin(), names.end(), entry.name) == names.end()) continue;
    if (failure && entry.name == "bonds")
      effects.push_back(std::make_unique<dem::BondsEffect>(model, failure));
    else
      effects.push_back(entry.create(model));
    if (auto* f = dynamic_cast<dem::BondFailureEffect*>(effects.back().get())) failure = f;
  }
  return effects;
}

}  // namespace shard
