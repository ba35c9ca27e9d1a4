#include "tools/sdfcheck/mesh_checks.h"

#include <fmt/format.h>

namespace sdfdem {

using nlohmann::json;

json errorStatsJson(const ErrorStats& s, double scale) {
    return {{"voxels", s.voxels},
            {"max", s.max * scale},
            {"mean", s.mean * scale},
            {"rms", s.rms * scale},
            {"p99", s.p99 * scale}};
}

std::vector<CheckItem> meshCheckItems(const MeshComparison& comparison, double h,
                                      double tolerance) {
    std::vector<CheckItem> items;
    items.push_back({"mesh",
                     "distance error",
                     comparison.distanceErrors ? Verdict::Fail : Verdict::Pass,
                     fmt::format("{} above tolerance; max {:.3g} vox, RMS {:.3g} vox",
                                 comparison.distanceErrors, comparison.overall.max / h,
                                 comparison.overall.rms / h),
                     fmt::format("{:.3g} vox", tolerance / h),
                     {{"count", comparison.distanceErrors},
                      {"at", findingsJson(comparison.distanceErrorAt, true)}}});
    items.push_back(
        {"mesh",
         "sign errors (|d| > 1e-3 voxel)",
         comparison.signErrors ? Verdict::Fail : Verdict::Pass,
         fmt::format("{}", comparison.signErrors),
         "0",
         {{"count", comparison.signErrors}, {"at", findingsJson(comparison.signErrorAt, true)}}});
    items.push_back({"mesh", "∇φ against the exact direction", Verdict::Info,
                     fmt::format("p99 {:.3g}°, max {:.3g}°", comparison.angleDegrees.p99,
                                 comparison.angleDegrees.max),
                     "", errorStatsJson(comparison.angleDegrees, 1.0)});
    return items;
}

json meshComparisonJson(const MeshComparison& comparison, const std::filesystem::path& mesh,
                        const std::string& unit, bool winding, bool sampled, double h) {
    json bands = json::array();
    for (std::size_t b = 0; b < comparison.byBand.size(); ++b) {
        json j = errorStatsJson(comparison.byBand[b], 1.0 / h);
        j["band_voxels"] = {b, b + 1};
        bands.push_back(j);
    }
    return {{"file", mesh.string()},
            {"unit", unit},
            {"reference_sign", winding ? "winding" : "pseudonormal"},
            {"compared", comparison.compared},
            {"sampled", sampled},
            {"skipped_non_finite", comparison.skippedNonFinite},
            {"error_voxels", errorStatsJson(comparison.overall, 1.0 / h)},
            {"error_by_band_voxels", bands},
            {"angle_degrees", errorStatsJson(comparison.angleDegrees, 1.0)},
            {"sign_errors", comparison.signErrors},
            {"distance_errors", comparison.distanceErrors},
            {"worst", findingsJson(comparison.worst, true)}};
}

}  // namespace sdfdem
