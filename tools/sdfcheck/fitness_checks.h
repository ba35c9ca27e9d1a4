// The "fitness" section of sdfcheck: is the grid fit for DEM particles of a diameter? The
// exterior band must reach the particle radius plus a margin (a sphere's centre must see the
// wall before touching it), the voxel should be at most half the radius, and there must be no
// walls or gaps the grid cannot resolve (thin_features.h); gaps narrower than a particle are
// worth a warning. Without a diameter only the resolution checks are made.
//
// Example:
//   ThinFeatureReport thin = findThinFeatures(wall, 1e-3, progress);
//   std::vector<CheckItem> items = fitnessCheckItems(wall, thin, 1e-3, wall.voxelM);
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "sdfgrid/grid_validation.h"
#include "sdfgrid/thin_features.h"
#include "tools/sdfcheck/check_item.h"

namespace sdfdem {

/// @param particleDiameterM  0: no checks against a particle
/// @param bandMarginM        the exterior band must reach radius + this
std::vector<CheckItem> fitnessCheckItems(const WallGrid& wall, const ThinFeatureReport& thin,
                                         double particleDiameterM, double bandMarginM);

/// The regions found, for the report's "thin_features".
nlohmann::json thinRegionsJson(const ThinFeatureReport& thin);

}  // namespace sdfdem
