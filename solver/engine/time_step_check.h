// The explicit scheme is stable and resolves a contact only if the time step is a small
// fraction of the contact duration of the stiffest, lightest pair:
//   t_c = π / √(k_n/m* − (η_n / 2m*)²)
// evaluated for the smallest particle against an equal one (m* = m/2, the shortest contact) and
// against every wall material (m* = m). sdfdem refuses Δt > t_c/5 and warns above t_c/20.
// For coarse-grained parcels it is the parcels' contact (mass λ³ m, k_n' = λ k_n: t_c' = λ t_c).
#pragma once

#include <string>

#include "solver/engine/contact_table.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

struct TimeStepReport {
    double contactTime = 0.0;  ///< the shortest t_c, s
    std::string pair;          ///< which contact gives it, for messages
    double smallestDiameter = 0.0;
    double normalStiffness = 0.0;  ///< k_n of that pair (λ k_n for coarse-grained parcels)
};

/// Contact duration of a linear spring–dashpot with reduced mass m*; +∞ when overdamped.
double contactDuration(const PairLaw& law, double mEff);

/// Throws UsageError (naming [simulation] time_step's line) when Δt > t_c/5; `warn` gets a
/// message when Δt > t_c/20. Scenarios without particles report t_c = +∞.
TimeStepReport checkTimeStep(const Scenario& scenario, const ContactTable& table,
                             const std::function<void(const std::string&)>& warn);

}  // namespace sdfdem
