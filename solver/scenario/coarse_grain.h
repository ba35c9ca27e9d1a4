// The coarse-grain model's scenario side (docs/coarse_grain.md): a material's coarse-grain
// ratio λ turns the original powder's diameters into the parcels' the solver simulates.
//
// λ is a property of the material, not of an insertion: it says how a powder is represented,
// and the contact law of a pair is scaled by it (solver/engine/contact_table.cpp). Were it on
// the insertion, two insertions of one powder could give parcels of two sizes that touch, and
// no one scaling of their contact would be right.
//
// Example:
//   DiameterSpec original;          // 100 µm iron powder
//   original.value = 100e-6;
//   parcelDiameters(original, 4.0).value;   // 400e-6: each parcel stands for 64 particles
#pragma once

#include "solver/scenario/scenario.h"

namespace sdfdem {

/// The distribution of λ d for d drawn from `original` (every length scaled by λ; a scaled
/// normal or log-normal diameter is again one, with mean and std scaled). λ = 1 returns it
/// unchanged.
DiameterSpec parcelDiameters(const DiameterSpec& original, double lambda);

/// λ of the material named `name` (1 when there is none of that name).
double coarseGrainOf(const Scenario& s, const std::string& name);

/// λ of the run's powder: that of the materials particles are inserted with (checkCoarseGrain
/// makes them agree); 1 without insertions.
double runCoarseGrain(const Scenario& s);

/// The rules λ must follow across sections: every material that particles are inserted with
/// has the same λ (the contact of two parcels of different λ has no consistent scaling), and a
/// material only walls use has λ = 1 (walls are not coarse-grained). Throws UsageError naming
/// the file, line and key.
void checkCoarseGrain(const Scenario& s);

}  // namespace sdfdem
