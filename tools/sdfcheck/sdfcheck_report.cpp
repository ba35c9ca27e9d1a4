#include "tools/sdfcheck/sdfcheck_report.h"

#include "core/build_info.h"
#include "tools/sdfcheck/fitness_checks.h"
#include "tools/sdfcheck/mesh_checks.h"

namespace sdfdem {

using nlohmann::json;

namespace {

json itemJson(const CheckItem& c) {
    return {{"section", c.section},   {"name", c.name},   {"verdict", verdictName(c.verdict)},
            {"measured", c.measured}, {"limit", c.limit}, {"details", c.details}};
}

json gridJson(const SdfCheckOptions& o, const WallGrid& wall, const LevelSetReport& ls) {
    return {{"file", o.grid.string()},
            {"name", wall.name},
            {"voxel_m", wall.voxelM},
            {"active_voxels", ls.activeVoxels},
            {"background_m", wall.grid->background()},
            {"exterior_band_m", wall.exteriorBandM},
            {"interior_band_m", wall.interiorBandM},
            {"has_contract", wall.hasContract},
            {"missing_metadata", wall.missingKeys},
            {"generator", wall.contract.generator}};
}

json countsJson(const SdfCheckFindings& f) {
    const LevelSetReport& ls = f.levelSet;
    const bool withMesh = f.comparison.has_value();
    return {{"non_finite", ls.nonFinite},
            {"bad_inactive", ls.badInactive},
            {"out_of_band", ls.outOfBand},
            {"active_tiles", ls.activeTiles},
            {"sign_inconsistent", ls.signInconsistent},
            {"sign_errors", withMesh ? json(f.comparison->signErrors) : json(nullptr)},
            {"distance_errors", withMesh ? json(f.comparison->distanceErrors) : json(nullptr)},
            {"thin_wall_voxels", f.thin.thinWallVoxels},
            {"unresolved_gap_voxels", f.thin.unresolvedGapVoxels},
            {"narrow_gap_voxels", f.thin.narrowGapVoxels}};
}

}  // namespace

json sdfCheckReport(const SdfCheckOptions& o, const WallGrid& wall, const SdfCheckFindings& f) {
    json checks = json::array();
    for (const CheckItem& c : f.items) checks.push_back(itemJson(c));
    json pictures = json::array();
    for (const SlicePicture& p : f.pictures)
        pictures.push_back({{"slice", p.slice}, {"file", p.file.string()}});
    const json mesh = f.comparison
                          ? meshComparisonJson(*f.comparison, o.mesh, f.meshUnit,
                                               f.windingReference, o.sample > 0, wall.voxelM)
                          : json(nullptr);
    const double diameter = f.particleDiameterM;
    return {{"schema", "sdfcheck-report/1"},
            {"build",
             {{"program", "sdfcheck"}, {"version", buildVersion()}, {"commit", buildCommit()}}},
            {"grid", gridJson(o, wall, f.levelSet)},
            {"tolerances", {{"distance_m", f.toleranceM}, {"eikonal_p99", o.toleranceEikonal}}},
            {"particle_diameter_m", diameter > 0 ? json(diameter) : json(nullptr)},
            {"counts", countsJson(f)},
            {"checks", checks},
            {"thin_features", thinRegionsJson(f.thin)},
            {"mesh", mesh},
            {"pictures", pictures},
            {"notes", f.notes},
            {"passed", f.passed}};
}

}  // namespace sdfdem
