// What one sdfcheck run found: the checks in table order with their verdicts, and the
// measurements behind them. The printed table (sdfcheck_table.h) and the JSON report
// (sdfcheck_report.h) are both made from it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sdfgrid/thin_features.h"
#include "tools/sdfcheck/check_item.h"
#include "tools/sdfcheck/level_set_checks.h"
#include "tools/sdfcheck/mesh_comparison.h"

namespace sdfdem {

struct SlicePicture {
    std::string slice;  ///< as given, e.g. "z=0.012"
    std::filesystem::path file;
};

struct SdfCheckFindings {
    double toleranceM = 0;         ///< the distance tolerance against the mesh
    double particleDiameterM = 0;  ///< 0: no DEM particle given
    LevelSetReport levelSet;
    ThinFeatureReport thin;
    std::optional<MeshComparison> comparison;  ///< with --mesh
    std::string meshUnit;                      ///< with --mesh: the unit it was read in
    bool windingReference = false;             ///< the reference sign is the winding number
    std::vector<CheckItem> items;              ///< grid, fitness, mesh: as printed
    std::vector<std::string> notes;
    std::vector<SlicePicture> pictures;
    bool passed = false;  ///< no item failed
};

}  // namespace sdfdem
