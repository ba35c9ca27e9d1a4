// The run's frame: [simulation] (time stepping, gravity, threads), [domain] (the box particles
// live in) and [output] (how often to write). Internal to sdfdem_scenario.
#pragma once

#include <filesystem>

#include <toml++/toml.h>

#include "solver/scenario/scenario.h"
#include "solver/scenario/toml_section.h"

namespace sdfdem::scenario_toml {

/// [simulation]; `file` gives the default name (its stem).
SimulationSpec readSimulation(const SourceFile& f, const toml::table& t,
                              const std::filesystem::path& file);
/// [domain]
DomainSpec readDomain(const SourceFile& f, const toml::table& t);
/// [output]
OutputSpec readOutput(const SourceFile& f, const toml::table& t);

}  // namespace sdfdem::scenario_toml
