// The die-filling job, [die_fill]: which walls are the die and the shoe, the boxes of the
// cavity and of the shoe's interior, the stroke, and when the powder counts as settled and at
// rest. Internal to sdfdem_scenario.
#pragma once

#include <vector>

#include <toml++/toml.h>

#include "solver/scenario/scenario.h"
#include "solver/scenario/toml_section.h"

namespace sdfdem::scenario_toml {

/// [die_fill]; `walls` are the scenario's walls, which `die` and `shoe` must name.
DieFillSpec readDieFill(const SourceFile& f, const toml::table& t,
                        const std::vector<WallSpec>& walls);

}  // namespace sdfdem::scenario_toml
