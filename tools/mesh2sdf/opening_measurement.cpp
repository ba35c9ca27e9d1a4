// The narrowest opening of a new grid (opening_measurement.h).
#include "tools/mesh2sdf/opening_measurement.h"

#include <fmt/format.h>

#include "sdfgrid/grid_validation.h"
#include "sdfgrid/thin_features.h"

namespace sdfdem {

namespace {

// "1234 voxels in 3 regions, largest at (x, y, z) mm" for the regions of one kind.
std::string regionsOfKind(const ThinFeatureReport& thin, const std::string& kind,
                          std::size_t voxels) {
    std::size_t regions = 0;
    const ThinRegion* largest = nullptr;
    for (const ThinRegion& r : thin.regions) {
        if (r.kind != kind) continue;
        ++regions;
        if (!largest) largest = &r;  // the regions come largest first
    }
    if (!largest) return fmt::format("{} voxels", voxels);
    return fmt::format("{} voxels in {} regions, the largest at ({:.4g}, {:.4g}, {:.4g}) mm",
                       voxels, regions, largest->centroid.x() * 1e3, largest->centroid.y() * 1e3,
                       largest->centroid.z() * 1e3);
}

}  // namespace

GridOpening measureOpening(const openvdb::FloatGrid::Ptr& grid, double searchM, Progress& progress,
                           std::vector<std::string>& warnings) {
    const WallGrid wall = validateWallGrid(grid, "the new grid");
    ThinFeatureOptions options;
    options.openingSearchM = searchM;
    const ThinFeatureReport thin = findThinFeatures(wall, options, progress);
    GridOpening opening;
    opening.searchM = searchM;
    opening.narrowestM = std::min(thin.narrowestOpeningM, searchM);
    if (opening.found())
        opening.atM = openvdb::Vec3d(thin.narrowestOpeningAt.x(), thin.narrowestOpeningAt.y(),
                                     thin.narrowestOpeningAt.z());
    if (thin.thinWallVoxels)
        warnings.push_back(
            fmt::format("walls thinner than 2 voxels ({:.4g} mm): {}; the grid cannot resolve them "
                        "(a finer --voxel can)",
                        2e3 * wall.voxelM, regionsOfKind(thin, "thin wall", thin.thinWallVoxels)));
    if (thin.unresolvedGapVoxels)
        warnings.push_back(fmt::format(
            "gaps narrower than 2 voxels ({:.4g} mm): {}; the grid cannot resolve them "
            "(a finer --voxel can)",
            2e3 * wall.voxelM, regionsOfKind(thin, "unresolved gap", thin.unresolvedGapVoxels)));
    return opening;
}

nlohmann::json openingJson(const GridOpening& o) {
    nlohmann::json j = {{"search_m", o.searchM}, {"width_m", nullptr}, {"at_m", nullptr}};
    if (o.found()) {
        j["width_m"] = o.narrowestM;
        j["at_m"] = {o.atM.x(), o.atM.y(), o.atM.z()};
    }
    return j;
}

}  // namespace sdfdem
