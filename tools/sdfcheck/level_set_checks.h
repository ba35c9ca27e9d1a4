// The checks of a level-set grid that need no mesh: those of OpenVDB's level-set definition
// (background against the band, no active tiles, finite values, active values within the band,
// inactive values equal to the band's clamps), the eikonal residual |∇φ| − 1, sign consistency
// between neighbours, and the contract's metadata.
//
// Example:
//   WallGrid wall = loadWallGrid("die.vdb", "");
//   LevelSetReport r = checkLevelSet(wall, {}, progress);
#pragma once

#include <vector>

#include "core/progress.h"
#include "sdfgrid/grid_validation.h"
#include "tools/sdfcheck/check_item.h"

namespace sdfdem {

struct LevelSetTolerances {
    /// 99th percentile of | |∇φ| − 1 | away from kinks. Central differences of an exact
    /// distance to a surface of curvature radius ρ err by about h²/(6ρ²), 0.1 at ρ ≈ 1.3 h:
    /// a grid above that has features it cannot resolve, or wrong values.
    double eikonalP99 = 0.1;
    std::size_t maxListed = 20;  ///< locations listed per finding
};

struct LevelSetReport {
    std::vector<CheckItem> items;
    std::size_t activeVoxels = 0;
    std::size_t nonFinite = 0;
    std::size_t badInactive = 0;
    std::size_t outOfBand = 0;
    std::size_t activeTiles = 0;
    std::size_t signInconsistent = 0;
    std::vector<VoxelFinding> nonFiniteAt, badInactiveAt, outOfBandAt, signInconsistentAt;
};

LevelSetReport checkLevelSet(const WallGrid& wall, const LevelSetTolerances& tolerances,
                             Progress& progress);

/// Quantile q ∈ [0, 1] of `values` (sorted in place).
double quantile(std::vector<float>& values, double q);

}  // namespace sdfdem
