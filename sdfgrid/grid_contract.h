// The grid file contract's metadata (docs/grid-contract.md).
//
// Every wall grid mesh2sdf writes carries these sdf_ keys. A grid made by another tool lacks
// them; readers then say which keys are missing and fall back to what the grid itself tells
// (the background value for the exterior band, and so on).
#pragma once

#include <cstdint>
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

/// The metadata keys of the contract, in the order they are written.
const std::vector<std::string>& gridContractKeys();

/// Writes the contract as grid metadata (replacing existing sdf_ keys).
void writeGridContract(openvdb::GridBase& grid, const GridContract& contract);

/// Reads the contract. Keys that are absent are listed in `missing` and keep their defaults;
/// a key of the wrong type is reported in `problems`.
GridContract readGridContract(const openvdb::GridBase& grid, std::vector<std::string>& missing,
                              std::vector<std::string>& problems);

}  // namespace sdfdem
