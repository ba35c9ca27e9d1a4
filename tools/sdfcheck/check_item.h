// What sdfcheck reports: named checks with a measured value, a limit and a verdict, and the
// voxels behind a finding (index and world coordinates), so that every failure can be found.
#pragma once

#include <string>
#include <vector>

#include <openvdb/openvdb.h>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sdfgrid/voxel_geometry.h"  // voxelWorld, for the findings

namespace sdfdem {

enum class Verdict { Pass, Warn, Fail, Info };

struct CheckItem {
    std::string section;  ///< "grid", "fitness", "mesh"
    std::string name;     ///< e.g. "finite values"
    Verdict verdict = Verdict::Info;
    std::string measured;  ///< human-readable measured value
    std::string limit;     ///< human-readable tolerance, empty when none
    nlohmann::json details = nlohmann::json::object();
};

/// A voxel a check points at.
struct VoxelFinding {
    openvdb::Coord ijk;
    Eigen::Vector3d world;
    double value = 0;     ///< the grid's value
    double expected = 0;  ///< what it should be, when known
};

inline nlohmann::json findingsJson(const std::vector<VoxelFinding>& list, bool withExpected) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& f : list) {
        nlohmann::json j = {
            {"ijk", {f.ijk.x(), f.ijk.y(), f.ijk.z()}},
            {"world_m", {f.world.x(), f.world.y(), f.world.z()}},
            {"value", std::isfinite(f.value) ? nlohmann::json(f.value) : nlohmann::json("nan")}};
        if (withExpected) j["expected"] = f.expected;
        out.push_back(j);
    }
    return out;
}

inline const char* verdictName(Verdict v) {
    switch (v) {
        case Verdict::Pass:
            return "pass";
        case Verdict::Warn:
            return "warn";
        case Verdict::Fail:
            return "FAIL";
        case Verdict::Info:
            return "info";
    }
    return "";
}

}  // namespace sdfdem
