// Coarse-grained parcels against the die's narrowest opening (docs/coarse_grain.md, "Limits").
//
// A parcel is λ times the powder's diameter: where a die feature is narrower than the parcel,
// the powder would fill it and the parcels cannot, and the die fill would be wrong without a
// word. mesh2sdf measures the narrowest opening of a grid's free space and records it in the
// grid (docs/grid-contract.md), so the run can refuse parcels at least as wide as it. Fewer
// than three parcels across an opening is allowed with a warning: the coarse-grain model
// matches the bulk behaviour of many parcels, and a feature a few parcels wide is filled by a
// few (Sakai et al. 2012). A grid without the record (another tool's, an older mesh2sdf's)
// gets a warning. At λ = 1 there is nothing to check: the powder is what it is.
//
// Example:
//   checkParcelsPassDieOpening(scenario, sim, warn);
//   // UsageError: "diefill.toml:31: [[material]] 'iron' key coarse_grain: parcels up to
//   //  2.6 mm (λ = 13 × 0.2 mm) cannot pass the die's narrowest opening, 2.416 mm wide ..."
#pragma once

#include <functional>
#include <string>

#include "solver/engine/simulation.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

/// Throws UsageError at the powder's coarse_grain key when the largest parcel is not narrower
/// than the recorded narrowest opening of the [die_fill] die's grid; `warn` gets a line when
/// fewer than 3 parcels fit across it, or when the grid records none. Does nothing at λ = 1.
void checkParcelsPassDieOpening(const Scenario& scenario, const Simulation& sim,
                                const std::function<void(const std::string&)>& warn);

}  // namespace sdfdem
