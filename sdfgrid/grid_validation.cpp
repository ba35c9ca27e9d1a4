#include "sdfgrid/grid_validation.h"

#include <fmt/format.h>

#include "core/error.h"
#include "sdfgrid/grid_io.h"

namespace sdfdem {

WallGrid validateWallGrid(openvdb::GridBase::Ptr base, const std::string& where,
                          const WallGridRequirements& requirements) {
    WallGrid wall;
    wall.name = base->getName();
    openvdb::FloatGrid::Ptr grid = openvdb::gridPtrCast<openvdb::FloatGrid>(base);
    if (!grid) {
        throw FileError(fmt::format("{}: grid '{}' holds {} values, not a float signed distance",
                                    where, wall.name, base->valueType()),
                        "wall grids are float level sets, as mesh2sdf writes them");
    }
    if (grid->getGridClass() != openvdb::GRID_LEVEL_SET) {
        throw FileError(fmt::format("{}: grid '{}' is a {}, not a level set", where, wall.name,
                                    openvdb::GridBase::gridClassToString(grid->getGridClass())),
                        "a wall must be a signed distance grid (class level set); make one "
                        "with mesh2sdf");
    }
    if (!grid->hasUniformVoxels()) {
        const openvdb::Vec3d vs = grid->voxelSize();
        throw InputError(fmt::format("{}: grid '{}' has non-uniform voxels ({} x {} x {} m)", where,
                                     wall.name, vs[0], vs[1], vs[2]),
                         "distances are only isotropic on cubic voxels; resample the grid");
    }
    wall.grid = grid;
    wall.voxelM = grid->voxelSize()[0];

    std::vector<std::string> problems;
    wall.contract = readGridContract(*grid, wall.missingKeys, problems);
    wall.hasContract = wall.missingKeys.size() < gridContractKeys().size();
    wall.opening = readGridOpening(*grid, problems);
    for (const auto& p : problems) wall.warnings.push_back(fmt::format("{}: {}", where, p));
    if (!wall.missingKeys.empty()) {
        std::string keys;
        for (const auto& k : wall.missingKeys) keys += (keys.empty() ? "" : ", ") + k;
        wall.warnings.push_back(fmt::format(
            "{}: grid '{}' lacks contract metadata ({}); it is usable, but its source and band "
            "are taken from the grid itself",
            where, wall.name, wall.hasContract ? keys : std::string("all sdf_ keys")));
    }
    const double background = std::abs(static_cast<double>(grid->background()));
    wall.exteriorBandM = wall.contract.exteriorBandM > 0 ? wall.contract.exteriorBandM : background;
    wall.interiorBandM = wall.contract.interiorBandM > 0 ? wall.contract.interiorBandM : background;

    if (requirements.minExteriorBandM > 0 &&
        wall.exteriorBandM < requirements.minExteriorBandM * (1.0 - 1e-9)) {
        throw InputError(
            fmt::format("{}: grid '{}' has an exterior band of {:.4g} mm, narrower than the "
                        "{:.4g} mm needed{}{} — contacts would be missed",
                        where, wall.name, wall.exteriorBandM * 1e3,
                        requirements.minExteriorBandM * 1e3,
                        requirements.purpose.empty() ? "" : " for ", requirements.purpose),
            fmt::format("make the grid again with mesh2sdf --band {:.4g}mm (or wider)",
                        requirements.minExteriorBandM * 1e3));
    }
    return wall;
}

WallGrid loadWallGrid(const std::filesystem::path& path, const std::string& gridName,
                      const WallGridRequirements& requirements) {
    openvdb::GridBase::Ptr base = readGridFile(path, gridName);
    WallGrid wall = validateWallGrid(base, "'" + path.string() + "'", requirements);
    wall.file = path.string();
    return wall;
}

}  // namespace sdfdem
