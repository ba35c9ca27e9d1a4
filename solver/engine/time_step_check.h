// The explicit scheme is stable and resolves a contact only if the time step is a small
// fraction of the contact duration of the stiffest, lightest pair, evaluated for the smallest
// particle against an equal one (m* = m/2, the shortest contact) and against every wall
// material (m* = m). sdfdem refuses Δt > t_c/5 and warns above t_c/20.
//   linear  t_c = π / √(k_n/m* − (η_n / 2m*)²), whatever the impact speed
//   Hertz   t_c = 2.9432 δ_max / v with δ_max = (15 m* v² / (16 Y* √R*))^{2/5}: the undamped
//           Hertz impact at speed v (Johnson 1985, Contact Mechanics §11.4), the shortest
//           contact of that speed; faster impacts are shorter, so v is the fastest the run
//           can see: [contact] impact_speed, or the fastest insertion speed plus free fall
//           through the domain's height plus the fastest wall.
// With Hertz it also warns above 0.4 of the Rayleigh time t_R = π r √(ρ/G) / (0.1631 ν +
// 0.8766), G = Y / 2(1 + ν), of the smallest particle: the surface waves that Hertz–Mindlin
// neglects travel one radius in t_R (Li, Xu & Thornton 2005, Powder Technol. 160:219).
// For coarse-grained parcels it is the parcels' contact (linear: mass λ³ m, k_n' = λ k_n,
// t_c' = λ t_c; Hertz: t_c' = λ t_c with Y unchanged).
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
    double impactSpeed = 0.0;      ///< m/s, for Hertz pairs; 0 when every pair is linear
    double rayleighTime = 0.0;     ///< s, of the smallest Hertz particle; 0 when none
};

/// Contact duration of a linear spring–dashpot with reduced mass m*; +∞ when overdamped.
/// For a Hertz law, the undamped Hertz impact of reduced radius R* at `impactSpeed`.
double contactDuration(const PairLaw& law, double mEff, double rEff = 0.0,
                       double impactSpeed = 0.0);

/// The impact speed of the Hertz check: [contact] impact_speed, or the fastest insertion
/// speed + √(2 |g| H) (H the domain's height along g) + the fastest wall translation.
double hertzImpactSpeed(const Scenario& scenario);

/// Throws UsageError (naming [simulation] time_step's line) when Δt > t_c/5; `warn` gets a
/// message when Δt > t_c/20. Scenarios without particles report t_c = +∞.
TimeStepReport checkTimeStep(const Scenario& scenario, const ContactTable& table,
                             const std::function<void(const std::string&)>& warn);

}  // namespace sdfdem
