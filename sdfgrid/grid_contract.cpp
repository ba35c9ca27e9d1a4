#include "sdfgrid/grid_contract.h"

#include <fmt/format.h>

#include <cmath>

namespace sdfdem {

const std::vector<std::string>& gridContractKeys() {
    static const std::vector<std::string> keys = {
        "sdf_contract",        "sdf_generator",  "sdf_source",      "sdf_source_sha256",
        "sdf_source_unit",     "sdf_scale_to_m", "sdf_sign_method", "sdf_exterior_band_m",
        "sdf_interior_band_m", "sdf_triangles",  "sdf_mesh_closed", "sdf_inverted"};
    return keys;
}

void writeGridContract(openvdb::GridBase& grid, const GridContract& c) {
    grid.insertMeta("sdf_contract", openvdb::Int32Metadata(c.contract));
    grid.insertMeta("sdf_generator", openvdb::StringMetadata(c.generator));
    grid.insertMeta("sdf_source", openvdb::StringMetadata(c.source));
    grid.insertMeta("sdf_source_sha256", openvdb::StringMetadata(c.sourceSha256));
    grid.insertMeta("sdf_source_unit", openvdb::StringMetadata(c.sourceUnit));
    grid.insertMeta("sdf_scale_to_m", openvdb::DoubleMetadata(c.scaleToM));
    grid.insertMeta("sdf_sign_method", openvdb::StringMetadata(c.signMethod));
    grid.insertMeta("sdf_exterior_band_m", openvdb::DoubleMetadata(c.exteriorBandM));
    grid.insertMeta("sdf_interior_band_m", openvdb::DoubleMetadata(c.interiorBandM));
    grid.insertMeta("sdf_triangles", openvdb::Int64Metadata(c.triangles));
    grid.insertMeta("sdf_mesh_closed", openvdb::BoolMetadata(c.meshClosed));
    grid.insertMeta("sdf_inverted", openvdb::BoolMetadata(c.inverted));
}

void writeGridOpening(openvdb::GridBase& grid, const GridOpening& o) {
    grid.insertMeta("sdf_opening_search_m", openvdb::DoubleMetadata(o.searchM));
    grid.insertMeta("sdf_narrowest_opening_m", openvdb::DoubleMetadata(o.narrowestM));
    grid.insertMeta("sdf_narrowest_opening_at_m", openvdb::Vec3DMetadata(o.atM));
}

namespace {

// Reads one key, accepting any numeric metadata type for numbers (other tools may write
// floats where we write doubles).
template <typename T>
bool readNumber(const openvdb::GridBase& grid, const std::string& key, T& out,
                std::vector<std::string>& missing, std::vector<std::string>& problems) {
    openvdb::Metadata::ConstPtr meta = grid[key];
    if (!meta) {
        missing.push_back(key);
        return false;
    }
    const std::string type = meta->typeName();
    if (type == "double")
        out = static_cast<T>(grid.metaValue<double>(key));
    else if (type == "float")
        out = static_cast<T>(grid.metaValue<float>(key));
    else if (type == "int32")
        out = static_cast<T>(grid.metaValue<openvdb::Int32>(key));
    else if (type == "int64")
        out = static_cast<T>(grid.metaValue<openvdb::Int64>(key));
    else if (type == "bool")
        out = static_cast<T>(grid.metaValue<bool>(key));
    else {
        problems.push_back(fmt::format("{} has type {}, expected a number", key, type));
        return false;
    }
    return true;
}

void readString(const openvdb::GridBase& grid, const std::string& key, std::string& out,
                std::vector<std::string>& missing, std::vector<std::string>& problems) {
    openvdb::Metadata::ConstPtr meta = grid[key];
    if (!meta) {
        missing.push_back(key);
    } else if (meta->typeName() != "string") {
        problems.push_back(fmt::format("{} has type {}, expected string", key, meta->typeName()));
    } else {
        out = grid.metaValue<std::string>(key);
    }
}

}  // namespace

std::optional<GridOpening> readGridOpening(const openvdb::GridBase& grid,
                                           std::vector<std::string>& problems) {
    if (!grid["sdf_opening_search_m"] && !grid["sdf_narrowest_opening_m"]) return std::nullopt;
    const std::size_t problemsBefore = problems.size();
    GridOpening o;
    std::vector<std::string> missing;
    readNumber(grid, "sdf_opening_search_m", o.searchM, missing, problems);
    readNumber(grid, "sdf_narrowest_opening_m", o.narrowestM, missing, problems);
    const openvdb::Metadata::ConstPtr at = grid["sdf_narrowest_opening_at_m"];
    if (at && at->typeName() == openvdb::Vec3DMetadata::staticTypeName())
        o.atM = grid.metaValue<openvdb::Vec3d>("sdf_narrowest_opening_at_m");
    else
        problems.push_back("sdf_narrowest_opening_at_m is missing or not a vec3d");
    for (const auto& key : missing) problems.push_back(key + " is missing");
    if (!(o.searchM > 0) || !(o.narrowestM > 0) || !(o.narrowestM <= o.searchM) ||
        !std::isfinite(o.searchM))
        problems.push_back(
            fmt::format("sdf_narrowest_opening_m {} and sdf_opening_search_m {} "
                        "are not an opening (0 < narrowest <= search)",
                        o.narrowestM, o.searchM));
    if (problems.size() > problemsBefore) return std::nullopt;
    return o;
}

GridContract readGridContract(const openvdb::GridBase& grid, std::vector<std::string>& missing,
                              std::vector<std::string>& problems) {
    GridContract c;
    c.contract = 0;
    readNumber(grid, "sdf_contract", c.contract, missing, problems);
    readString(grid, "sdf_generator", c.generator, missing, problems);
    readString(grid, "sdf_source", c.source, missing, problems);
    readString(grid, "sdf_source_sha256", c.sourceSha256, missing, problems);
    readString(grid, "sdf_source_unit", c.sourceUnit, missing, problems);
    readNumber(grid, "sdf_scale_to_m", c.scaleToM, missing, problems);
    readString(grid, "sdf_sign_method", c.signMethod, missing, problems);
    readNumber(grid, "sdf_exterior_band_m", c.exteriorBandM, missing, problems);
    readNumber(grid, "sdf_interior_band_m", c.interiorBandM, missing, problems);
    readNumber(grid, "sdf_triangles", c.triangles, missing, problems);
    readNumber(grid, "sdf_mesh_closed", c.meshClosed, missing, problems);
    readNumber(grid, "sdf_inverted", c.inverted, missing, problems);
    if (c.contract != 0 && c.contract != kGridContractVersion) {
        problems.push_back(fmt::format("sdf_contract is {}, this program reads contract {}",
                                       c.contract, kGridContractVersion));
    }
    return c;
}

}  // namespace sdfdem
