// The particles: each [[insertion]] says when, with which material and diameters, and where
// (a random packing or a lattice in a box, or a list of positions). Internal to
// sdfdem_scenario.
#pragma once

#include <vector>

#include <toml++/toml.h>

#include "solver/scenario/scenario.h"
#include "solver/scenario/scenario_names.h"
#include "solver/scenario/toml_section.h"

namespace sdfdem::scenario_toml {

/// Every [[insertion]] of `root`, named "insertion N" when unnamed, with defined materials.
/// The diameters the file gives are the powder's; each insertion's `diameter` is the parcels'
/// (λ of its material, from `specs`).
std::vector<InsertionSpec> readInsertions(const SourceFile& f, const toml::table& root,
                                          const Names& materials,
                                          const std::vector<MaterialSpec>& specs);

}  // namespace sdfdem::scenario_toml
