// What touches what: [contact] (the spring–dashpot law), [[material]] (density, restitution,
// friction) and [[pair]] (overrides for two materials). Internal to sdfdem_scenario.
#pragma once

#include <vector>

#include <toml++/toml.h>

#include "solver/scenario/scenario.h"
#include "solver/scenario/scenario_names.h"
#include "solver/scenario/toml_section.h"

namespace sdfdem::scenario_toml {

/// [contact]
ContactSpec readContact(const SourceFile& f, const toml::table& t);
/// Every [[material]] of `root`, their names added to `names`; at least one is required.
std::vector<MaterialSpec> readMaterials(const SourceFile& f, const toml::table& root, Names& names);
/// Every [[pair]] of `root`; each names two defined materials, each pair at most once.
std::vector<PairSpec> readPairs(const SourceFile& f, const toml::table& root,
                                const Names& materials);

}  // namespace sdfdem::scenario_toml
