// The grid file contract's metadata (docs/grid-contract.md).
//
// Every wall grid mesh2sdf writes carries these sdf_ keys. A grid made by another tool lacks
// them; readers then say which keys are missing and fall back to what the grid itself tells
// (the background value for the exterior band, and so on).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <openvdb/openvdb.h>

namespace sdfdem {

constexpr int kGridContractVersion = 1;

struct GridContract {
    int contract = kGridContractVersion;
    std::string generator;       ///< e.g. "mesh2sdf 0.1.0"
    std::string source;          ///< file name of the mesh it was made from
    std::string sourceSha256;    ///< SHA-256 of that file's bytes
    std::string sourceUnit;      ///< the unit the mesh was read in: mm, cm, m, in
    double scaleToM = 1.0;       ///< factor applied to mesh coordinates to get metres
    std::string signMethod;      ///< pseudonormal or winding
    double exteriorBandM = 0.0;  ///< active band width outside the solid, metres
    double interiorBandM = 0.0;  ///< active band width inside the solid, metres
    std::int64_t triangles = 0;
    bool meshClosed = false;
    bool inverted = false;  ///< true when --invert turned a cavity mesh into a solid
};

/// The narrowest opening of the grid's free space, as mesh2sdf measured it
/// (sdfgrid/thin_features.h): the solver refuses parcels that cannot pass it. Optional keys
/// sdf_opening_search_m, sdf_narrowest_opening_m, sdf_narrowest_opening_at_m: grids of other
/// tools and of older mesh2sdf versions lack them.
struct GridOpening {
    double searchM = 0.0;     ///< free space was measured up to this width
    double narrowestM = 0.0;  ///< the narrowest opening; equal to searchM when none is narrower
    openvdb::Vec3d atM{0.0};  ///< where (world, metres), when one is narrower than the search

    bool found() const { return narrowestM < searchM; }
};

/// The metadata keys of the contract, in the order they are written.
const std::vector<std::string>& gridContractKeys();

/// Writes the contract as grid metadata (replacing existing sdf_ keys).
void writeGridContract(openvdb::GridBase& grid, const GridContract& contract);

/// Writes the opening's three keys.
void writeGridOpening(openvdb::GridBase& grid, const GridOpening& opening);

/// The opening, when the grid has its keys; nullopt without them. A key of the wrong type or
/// a value out of range is reported in `problems` (and the opening is then nullopt).
std::optional<GridOpening> readGridOpening(const openvdb::GridBase& grid,
                                           std::vector<std::string>& problems);

/// Reads the contract. Keys that are absent are listed in `missing` and keep their defaults;
/// a key of the wrong type is reported in `problems`.
GridContract readGridContract(const openvdb::GridBase& grid, std::vector<std::string>& missing,
                              std::vector<std::string>& problems);

}  // namespace sdfdem
