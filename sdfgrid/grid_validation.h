// Loading a wall grid under the contract, with the checks every consumer needs before it
// trusts the grid: a float level set with uniform voxels, the contract metadata (a warning
// when absent: grids of other tools are usable), and an exterior band at least as wide as the
// caller needs (the solver needs the largest particle radius plus its neighbour skin).
//
// Example:
//   WallGridRequirements need;
//   need.minExteriorBandM = 0.5e-3 + 0.1e-3;
//   WallGrid wall = loadWallGrid("die.vdb", "die", need);
//   for (auto& w : wall.warnings) log(w);
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

#include "sdfgrid/grid_contract.h"

namespace sdfdem {

struct WallGridRequirements {
    double minExteriorBandM = 0.0;  ///< refuse a grid whose exterior band is narrower
    std::string purpose;            ///< e.g. "particles of radius 0.5 mm + skin 0.1 mm"
};

struct WallGrid {
    openvdb::FloatGrid::Ptr grid;
    std::string file;
    std::string name;
    GridContract contract;
    bool hasContract = false;
    std::vector<std::string> missingKeys;
    std::vector<std::string> warnings;
    double voxelM = 0.0;
    double exteriorBandM = 0.0;          ///< from the contract, else the background value
    double interiorBandM = 0.0;          ///< from the contract, else the background value
    std::optional<GridOpening> opening;  ///< the narrowest opening mesh2sdf recorded, if any
};

/// Throws (what, where, how to fix) when the grid is not a usable wall: FileError when it is
/// not a float level set at all, InputError when it is one that cannot serve.
WallGrid loadWallGrid(const std::filesystem::path& path, const std::string& gridName,
                      const WallGridRequirements& requirements = {});

/// The same checks on a grid already in memory; `where` names it in messages.
WallGrid validateWallGrid(openvdb::GridBase::Ptr grid, const std::string& where,
                          const WallGridRequirements& requirements = {});

}  // namespace sdfdem
