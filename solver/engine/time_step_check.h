// The explicit scheme is stable and resolves a contact only if the time step is a small
// fraction of the contact duration of the stiffest, lightest pair:
//   t_c = π / √(k_n/m* − (η_n / 2m*)²)
// evaluated for the smallest particle against an equal one (m* = m/2, the shortest contact) and
// against every wall material (m* = m). sdfdem refuses Δt > t_c/5 and warns above t_c/20.
#pragma once

#include <string>

#include "solver/engine/contact_table.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

struct TimeStepReport {
    double contactTime = 0.0;  ///< the shortest t_c, s
    std::string pair;          ///< which contact gives it, for messages
    double smallestDiameter = 0.0;
};

/// Contact duration of a linear spring–dashpot with reduced mass m*; +∞ when overdamped.
double contactDuration(const PairLaw& law, double mEff);

/// Throws UsageError (naming [simulation] time_step's line) when Δt > t_c/5; `warn` gets a
/// message when Δt > t_c/20. Scenarios without particles report t_c = +∞.
TimeStepReport checkTimeStep(const Scenario& scenario, const ContactTable& table,
                             const std::function<void(const std::string&)>& warn);

}  // namespace sdfdem
