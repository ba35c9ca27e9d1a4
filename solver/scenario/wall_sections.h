// The walls: each [[wall]] is a level-set grid or an analytic plane with a material, an initial
// pose and a prescribed motion. Internal to sdfdem_scenario.
#pragma once

#include <vector>

#include <toml++/toml.h>

#include "solver/scenario/scenario.h"
#include "solver/scenario/scenario_names.h"
#include "solver/scenario/toml_section.h"

namespace sdfdem::scenario_toml {

/// Every [[wall]] of `root`, with unique names and defined materials; grid paths are resolved
/// against the scenario file's folder and must exist.
std::vector<WallSpec> readWalls(const SourceFile& f, const toml::table& root,
                                const Names& materials);

}  // namespace sdfdem::scenario_toml
