#include "tools/sdfcheck/fitness_checks.h"

#include <fmt/format.h>

namespace sdfdem {

namespace {

// ", largest N voxels at (x, y, z) mm, W mm wide" for the first (largest) region of a kind.
std::string largestRegion(const ThinFeatureReport& thin, const std::string& kind) {
    for (const ThinRegion& t : thin.regions)
        if (t.kind == kind)
            return fmt::format(", largest {} voxels at ({:.4g}, {:.4g}, {:.4g}) mm, {:.3g} mm wide",
                               t.voxels, t.centroid.x() * 1e3, t.centroid.y() * 1e3,
                               t.centroid.z() * 1e3, t.minWidthM * 1e3);
    return "";
}

std::size_t regionCount(const ThinFeatureReport& thin, const std::string& kind) {
    std::size_t n = 0;
    for (const ThinRegion& t : thin.regions) n += t.kind == kind;
    return n;
}

}  // namespace

std::vector<CheckItem> fitnessCheckItems(const WallGrid& wall, const ThinFeatureReport& thin,
                                         double diameter, double bandMarginM) {
    std::vector<CheckItem> items;
    const double h = wall.voxelM;
    if (diameter > 0) {
        const double r = 0.5 * diameter;
        const double margin = bandMarginM;
        const double need = r + margin;
        items.push_back(
            {"fitness",
             "exterior band ≥ radius + margin",
             wall.exteriorBandM >= need * (1 - 1e-9) ? Verdict::Pass : Verdict::Fail,
             fmt::format("{:.4g} mm", wall.exteriorBandM * 1e3),
             fmt::format("{:.4g} mm = {:.4g} + {:.4g}", need * 1e3, r * 1e3, margin * 1e3),
             {{"band_m", wall.exteriorBandM}, {"needed_m", need}}});
        items.push_back({"fitness",
                         "voxel ≤ radius / 2",
                         h <= 0.5 * r * (1 + 1e-9) ? Verdict::Pass : Verdict::Warn,
                         fmt::format("{:.4g} mm", h * 1e3),
                         fmt::format("{:.4g} mm", 0.5 * r * 1e3),
                         {{"voxel_m", h}, {"radius_m", r}}});
    }
    items.push_back({"fitness",
                     "thin walls (< 2 voxels)",
                     thin.thinWallVoxels ? Verdict::Fail : Verdict::Pass,
                     fmt::format("{} voxels in {} regions{}", thin.thinWallVoxels,
                                 regionCount(thin, "thin wall"), largestRegion(thin, "thin wall")),
                     "0",
                     {{"voxels", thin.thinWallVoxels}}});
    items.push_back(
        {"fitness",
         "unresolved gaps (< 2 voxels)",
         thin.unresolvedGapVoxels ? Verdict::Fail : Verdict::Pass,
         fmt::format("{} voxels in {} regions{}", thin.unresolvedGapVoxels,
                     regionCount(thin, "unresolved gap"), largestRegion(thin, "unresolved gap")),
         "0",
         {{"voxels", thin.unresolvedGapVoxels}}});
    if (diameter > 0)
        items.push_back(
            {"fitness",
             "narrow gaps (< particle diameter)",
             thin.narrowGapVoxels ? Verdict::Warn : Verdict::Pass,
             fmt::format("{} voxels in {} regions{}", thin.narrowGapVoxels,
                         regionCount(thin, "narrow gap"), largestRegion(thin, "narrow gap")),
             fmt::format("{:.4g} mm", diameter * 1e3),
             {{"voxels", thin.narrowGapVoxels}}});
    return items;
}

nlohmann::json thinRegionsJson(const ThinFeatureReport& thin) {
    nlohmann::json regions = nlohmann::json::array();
    for (const ThinRegion& t : thin.regions) {
        regions.push_back(
            {{"kind", t.kind},
             {"voxels", t.voxels},
             {"min_width_m", t.minWidthM},
             {"centroid_m", {t.centroid.x(), t.centroid.y(), t.centroid.z()}},
             {"bbox_m",
              {{"min", {t.lo.x(), t.lo.y(), t.lo.z()}}, {"max", {t.hi.x(), t.hi.y(), t.hi.z()}}}}});
    }
    return regions;
}

}  // namespace sdfdem
