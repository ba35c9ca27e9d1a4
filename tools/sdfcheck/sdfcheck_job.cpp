#include "tools/sdfcheck/sdfcheck_job.h"

#include <cmath>
#include <fstream>
#include <ostream>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/length_spec.h"
#include "sdfgrid/grid_io.h"
#include "sdfgrid/grid_validation.h"
#include "mesh/angle_spec.h"
#include "mesh/mesh_diagnosis.h"
#include "mesh/mesh_import.h"
#include "mesh/mesh_preparation.h"
#include "tools/sdfcheck/level_set_checks.h"
#include "tools/sdfcheck/mesh_comparison.h"
#include "tools/sdfcheck/slice_image.h"
#include "tools/sdfcheck/thin_features.h"

namespace sdfdem {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json statsJson(const ErrorStats& s, double scale) {
    return {{"voxels", s.voxels}, {"max", s.max * scale}, {"mean", s.mean * scale},
            {"rms", s.rms * scale}, {"p99", s.p99 * scale}};
}

json itemJson(const CheckItem& c) {
    return {{"section", c.section}, {"name", c.name}, {"verdict", verdictName(c.verdict)},
            {"measured", c.measured}, {"limit", c.limit}, {"details", c.details}};
}

// A grid's metadata value of type T, if the grid has it.
template <typename T>
bool gridMeta(const WallGrid& wall, const std::string& key, T& value) {
    openvdb::Metadata::ConstPtr meta = (*wall.grid)[key];
    if (!meta || meta->typeName() != openvdb::TypedMetadata<T>::staticTypeName()) return false;
    value = wall.grid->metaValue<T>(key);
    return true;
}

// A STEP/IGES mesh is tessellated as mesh2sdf did for this grid (the sdf_cad_* metadata): the
// same deflection gives the same triangles, which the grid's distances are exact for.
CadImportOptions cadOptionsForGrid(const SdfCheckOptions& o, const WallGrid& wall,
                                   bool& assumedDeflection) {
    CadImportOptions cad;
    std::string solid;
    cad.solid = !o.solid.empty() ? o.solid : (gridMeta(wall, "sdf_cad_solid", solid) ? solid : "");
    double deflection = 0, angle = 0;
    if (!o.deflection.empty()) {
        deflection = parseLength(o.deflection, "--deflection").resolve(wall.voxelM);
    } else if (!gridMeta(wall, "sdf_cad_linear_deflection_m", deflection)) {
        deflection = 0.1 * wall.voxelM;
        assumedDeflection = true;
    }
    cad.linearDeflection = [deflection](const BoundingBox&) { return deflection; };
    if (!o.angularDeflection.empty())
        cad.angularDeflectionRad = parseAngle(o.angularDeflection, "--angular-deflection");
    else if (gridMeta(wall, "sdf_cad_angular_deflection_rad", angle))
        cad.angularDeflectionRad = angle;
    return cad;
}

// The mesh as mesh2sdf saw it: the same repairs (prepareMesh), and --invert from the contract.
TriangleMesh meshForGrid(const SdfCheckOptions& o, const WallGrid& wall, std::string& unit,
                         bool& winding, std::vector<std::string>& notes) {
    MeshImportOptions io;
    io.unit = !o.unit.empty() ? o.unit : (wall.contract.sourceUnit.empty() ? "" : wall.contract.sourceUnit);
    bool assumedDeflection = false;
    io.cad = cadOptionsForGrid(o, wall, assumedDeflection);
    ImportedMesh imported = importMesh(o.mesh, io);
    unit = imported.unit;
    for (const auto& w : imported.warnings) notes.push_back("mesh: " + w);
    if (imported.cad) {
        const CadReport& cad = *imported.cad;
        if (assumedDeflection)
            notes.push_back("the grid does not say how its CAD source was tessellated: a tenth of "
                            "a voxel assumed (--deflection sets it)");
        notes.push_back(fmt::format("{} tessellated with deflection {:.4g} m, angular {:.3g}°: "
                                    "chord error {:.4g} m ({:.3g} voxel) against the CAD "
                                    "surfaces, not part of the distance error, which is against "
                                    "the triangles",
                                    cad.format, cad.linearDeflectionM,
                                    cad.angularDeflectionRad * 180.0 / M_PI, cad.chordErrorM,
                                    cad.chordErrorM / wall.voxelM));
    }
    TriangleMesh mesh = std::move(imported.mesh);
    const MeshPreparation prep = prepareMesh(mesh, wall.contract.inverted);
    for (const auto& w : prep.warnings) notes.push_back("mesh: " + w);
    if (wall.contract.inverted) notes.push_back("the grid was made with --invert; so is the reference");
    winding = !prep.diagnosis.watertight();
    if (winding) notes.push_back("the mesh is not watertight: the reference sign is the winding number");
    return mesh;
}

// A mesh read in the wrong unit misses the grid by a factor of 10, 1000 or 25.4: say so.
void checkUnits(const TriangleMesh& mesh, const WallGrid& wall, const SdfCheckOptions& o,
                const std::string& unit) {
    const BoundingBox mb = boundingBox(mesh);
    const openvdb::CoordBBox ib = wall.grid->evalActiveVoxelBoundingBox();
    const openvdb::Vec3d lo = wall.grid->indexToWorld(ib.min()), hi = wall.grid->indexToWorld(ib.max());
    const double gridExtent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()}) -
                              wall.exteriorBandM - wall.interiorBandM;
    const double meshExtent = mb.extent().maxCoeff();
    const double ratio = meshExtent / std::max(gridExtent, wall.voxelM);
    bool overlap = true;
    for (int a = 0; a < 3; ++a)
        overlap = overlap && mb.max[a] >= lo[a] - wall.voxelM && mb.min[a] <= hi[a] + wall.voxelM;
    if (ratio > 0.5 && ratio < 2.0 && overlap) return;
    std::string suggestion;
    const double scale = unitToMetres(unit, "--unit");
    for (const char* u : {"mm", "cm", "m", "in"}) {
        const double r = ratio * unitToMetres(u, "--unit") / scale;
        if (r > 0.5 && r < 2.0) suggestion = fmt::format(" (--unit {} would fit)", u);
    }
    throw UsageError(fmt::format("--mesh {} read in {} is {:.4g} m across, the grid's surface "
                                 "{:.4g} m{}: the mesh is in other units than the grid, or is "
                                 "another part",
                                 o.mesh.string(), unit, meshExtent, gridExtent,
                                 overlap ? "" : ", and they do not overlap"),
                     "give the mesh's unit with --unit" + suggestion);
}

void printItem(std::ostream& out, const CheckItem& c) {
    out << fmt::format("  {:<34} {:<5} {}{}\n", c.name, verdictName(c.verdict), c.measured,
                       c.limit.empty() ? "" : "   (limit " + c.limit + ")");
}

}  // namespace

SdfCheckResult runSdfCheck(const SdfCheckOptions& o, Progress& progress, std::ostream& out) {
    if (!o.report.empty()) checkWritableDestination(o.report, "--report");
    std::vector<SliceSpec> slices;
    for (const auto& s : o.slices) slices.push_back(parseSlice(s));
    if (!slices.empty()) {
        std::error_code ec;
        fs::create_directories(o.pngDir, ec);
        checkWritableDestination(o.pngDir / "slice.png", "--png-dir");
    }
    const LengthSpec marginSpec = parseLength(o.bandMargin, "--band-margin");
    const WallGrid wall = loadWallGrid(o.grid, o.gridName);
    const double h = wall.voxelM;
    const LengthSpec tolSpec = parseLength(o.toleranceDistance, "--tolerance-distance");
    const double tolerance = tolSpec.resolve(h);
    double diameter = 0;
    if (!o.particleDiameter.empty()) {
        const LengthSpec d = parseLength(o.particleDiameter, "--particle-diameter");
        diameter = d.resolve(h);
        if (!(diameter > 0))
            throw UsageError(fmt::format("--particle-diameter '{}' must be positive", o.particleDiameter));
    }

    std::vector<CheckItem> items;
    std::vector<std::string> notes = wall.warnings;
    LevelSetTolerances lt;
    lt.eikonalP99 = o.toleranceEikonal;
    const LevelSetReport ls = checkLevelSet(wall, lt, progress);
    items.insert(items.end(), ls.items.begin(), ls.items.end());

    // Fitness for DEM.
    const ThinFeatureReport thin = findThinFeatures(wall, diameter, progress);
    if (diameter > 0) {
        const double r = 0.5 * diameter;
        const double margin = marginSpec.resolve(h);
        const double need = r + margin;
        items.push_back({"fitness", "exterior band ≥ radius + margin",
                         wall.exteriorBandM >= need * (1 - 1e-9) ? Verdict::Pass : Verdict::Fail,
                         fmt::format("{:.4g} mm", wall.exteriorBandM * 1e3),
                         fmt::format("{:.4g} mm = {:.4g} + {:.4g}", need * 1e3, r * 1e3, margin * 1e3),
                         {{"band_m", wall.exteriorBandM}, {"needed_m", need}}});
        items.push_back({"fitness", "voxel ≤ radius / 2", h <= 0.5 * r * (1 + 1e-9) ? Verdict::Pass : Verdict::Warn,
                         fmt::format("{:.4g} mm", h * 1e3), fmt::format("{:.4g} mm", 0.5 * r * 1e3),
                         {{"voxel_m", h}, {"radius_m", r}}});
    }
    json regions = json::array();
    for (const ThinRegion& t : thin.regions) {
        regions.push_back({{"kind", t.kind}, {"voxels", t.voxels}, {"min_width_m", t.minWidthM},
                           {"centroid_m", {t.centroid.x(), t.centroid.y(), t.centroid.z()}},
                           {"bbox_m", {{"min", {t.lo.x(), t.lo.y(), t.lo.z()}},
                                       {"max", {t.hi.x(), t.hi.y(), t.hi.z()}}}}});
    }
    auto largest = [&](const std::string& kind) -> std::string {
        for (const ThinRegion& t : thin.regions)
            if (t.kind == kind)
                return fmt::format(", largest {} voxels at ({:.4g}, {:.4g}, {:.4g}) mm, {:.3g} mm wide",
                                   t.voxels, t.centroid.x() * 1e3, t.centroid.y() * 1e3,
                                   t.centroid.z() * 1e3, t.minWidthM * 1e3);
        return "";
    };
    auto regionCount = [&](const std::string& kind) {
        std::size_t n = 0;
        for (const ThinRegion& t : thin.regions) n += t.kind == kind;
        return n;
    };
    items.push_back({"fitness", "thin walls (< 2 voxels)", thin.thinWallVoxels ? Verdict::Fail : Verdict::Pass,
                     fmt::format("{} voxels in {} regions{}", thin.thinWallVoxels, regionCount("thin wall"), largest("thin wall")),
                     "0", {{"voxels", thin.thinWallVoxels}}});
    items.push_back({"fitness", "unresolved gaps (< 2 voxels)", thin.unresolvedGapVoxels ? Verdict::Fail : Verdict::Pass,
                     fmt::format("{} voxels in {} regions{}", thin.unresolvedGapVoxels, regionCount("unresolved gap"), largest("unresolved gap")),
                     "0", {{"voxels", thin.unresolvedGapVoxels}}});
    if (diameter > 0)
        items.push_back({"fitness", "narrow gaps (< particle diameter)", thin.narrowGapVoxels ? Verdict::Warn : Verdict::Pass,
                         fmt::format("{} voxels in {} regions{}", thin.narrowGapVoxels, regionCount("narrow gap"), largest("narrow gap")),
                         fmt::format("{:.4g} mm", diameter * 1e3), {{"voxels", thin.narrowGapVoxels}}});

    // Against the mesh.
    json meshJson = nullptr;
    MeshComparison comparison;
    const bool withMesh = !o.mesh.empty();
    if (withMesh) {
        std::string unit;
        bool winding = false;
        const TriangleMesh mesh = meshForGrid(o, wall, unit, winding, notes);
        checkUnits(mesh, wall, o, unit);
        MeshComparisonOptions mo;
        mo.sample = o.sample;
        mo.seed = o.seed;
        mo.toleranceM = tolerance;
        mo.signIgnoreM = 1e-3 * h;
        mo.worst = o.worst;
        mo.windingSign = winding;
        mo.keepErrors = !slices.empty();
        comparison = compareWithMesh(wall, mesh, mo, progress);
        items.push_back({"mesh", "distance error", comparison.distanceErrors ? Verdict::Fail : Verdict::Pass,
                         fmt::format("{} above tolerance; max {:.3g} vox, RMS {:.3g} vox", comparison.distanceErrors,
                                     comparison.overall.max / h, comparison.overall.rms / h),
                         fmt::format("{:.3g} vox", tolerance / h),
                         {{"count", comparison.distanceErrors}, {"at", findingsJson(comparison.distanceErrorAt, true)}}});
        items.push_back({"mesh", "sign errors (|d| > 1e-3 voxel)", comparison.signErrors ? Verdict::Fail : Verdict::Pass,
                         fmt::format("{}", comparison.signErrors), "0",
                         {{"count", comparison.signErrors}, {"at", findingsJson(comparison.signErrorAt, true)}}});
        items.push_back({"mesh", "∇φ against the exact direction", Verdict::Info,
                         fmt::format("p99 {:.3g}°, max {:.3g}°", comparison.angleDegrees.p99, comparison.angleDegrees.max),
                         "", statsJson(comparison.angleDegrees, 1.0)});
        json bands = json::array();
        for (std::size_t b = 0; b < comparison.byBand.size(); ++b) {
            json j = statsJson(comparison.byBand[b], 1.0 / h);
            j["band_voxels"] = {b, b + 1};
            bands.push_back(j);
        }
        meshJson = {{"file", o.mesh.string()},
                    {"unit", unit},
                    {"reference_sign", winding ? "winding" : "pseudonormal"},
                    {"compared", comparison.compared},
                    {"sampled", o.sample > 0},
                    {"skipped_non_finite", comparison.skippedNonFinite},
                    {"error_voxels", statsJson(comparison.overall, 1.0 / h)},
                    {"error_by_band_voxels", bands},
                    {"angle_degrees", statsJson(comparison.angleDegrees, 1.0)},
                    {"sign_errors", comparison.signErrors},
                    {"distance_errors", comparison.distanceErrors},
                    {"worst", findingsJson(comparison.worst, true)}};
    }

    SdfCheckResult result;
    json pictures = json::array();
    for (const SliceSpec& s : slices) {
        const fs::path file = o.pngDir / sliceFileName(wall.name, s);
        writeSlicePng(wall, s, withMesh ? &comparison : nullptr, tolerance, file);
        result.pictures.push_back(file);
        pictures.push_back({{"slice", s.text}, {"file", file.string()}});
    }

    result.passed = true;
    for (const CheckItem& c : items) result.passed = result.passed && c.verdict != Verdict::Fail;
    if (!o.quiet) {
        out << fmt::format("sdfcheck {}: grid '{}', voxel {:.6g} m, {} active voxels, band +{:.4g}/−{:.4g} mm\n",
                           o.grid.string(), wall.name, h, ls.activeVoxels, wall.exteriorBandM * 1e3,
                           wall.interiorBandM * 1e3);
        for (const auto& n : notes) out << "  note: " << n << "\n";
        std::string section;
        for (const CheckItem& c : items) {
            if (c.section != section) out << "\n" << (section = c.section) << " checks\n";
            printItem(out, c);
        }
        if (withMesh) {
            out << "\n  error by distance band (voxels)   |d| band    voxels       max       mean        RMS        p99\n";
            for (std::size_t b = 0; b < comparison.byBand.size(); ++b) {
                const ErrorStats& s = comparison.byBand[b];
                out << fmt::format("  {:>38}  [{}, {})  {:>9}  {:>9.3g}  {:>9.3g}  {:>9.3g}  {:>9.3g}\n", "",
                                   b, b + 1, s.voxels, s.max / h, s.mean / h, s.rms / h, s.p99 / h);
            }
            out << "\n  worst voxels (world mm: value, exact)\n";
            for (const auto& w : comparison.worst)
                out << fmt::format("    ({:9.4f}, {:9.4f}, {:9.4f})  {:+.6g}  {:+.6g}  error {:.3g} vox\n",
                                   w.world.x() * 1e3, w.world.y() * 1e3, w.world.z() * 1e3,
                                   w.value * 1e3, w.expected * 1e3, std::abs(w.value - w.expected) / h);
        }
        for (const auto& p : result.pictures) out << "  picture: " << p.string() << "\n";
        out << (result.passed ? "\nPASS: every tolerance holds\n" : "\nFAIL: see the checks marked FAIL\n");
    }

    json checks = json::array();
    for (const CheckItem& c : items) checks.push_back(itemJson(c));
    result.report = {{"schema", "sdfcheck-report/1"},
                     {"grid", {{"file", o.grid.string()},
                               {"name", wall.name},
                               {"voxel_m", h},
                               {"active_voxels", ls.activeVoxels},
                               {"background_m", wall.grid->background()},
                               {"exterior_band_m", wall.exteriorBandM},
                               {"interior_band_m", wall.interiorBandM},
                               {"has_contract", wall.hasContract},
                               {"missing_metadata", wall.missingKeys},
                               {"generator", wall.contract.generator}}},
                     {"tolerances", {{"distance_m", tolerance}, {"eikonal_p99", o.toleranceEikonal}}},
                     {"particle_diameter_m", diameter > 0 ? json(diameter) : json(nullptr)},
                     {"counts", {{"non_finite", ls.nonFinite},
                                 {"bad_inactive", ls.badInactive},
                                 {"out_of_band", ls.outOfBand},
                                 {"active_tiles", ls.activeTiles},
                                 {"sign_inconsistent", ls.signInconsistent},
                                 {"sign_errors", withMesh ? json(comparison.signErrors) : json(nullptr)},
                                 {"distance_errors", withMesh ? json(comparison.distanceErrors) : json(nullptr)},
                                 {"thin_wall_voxels", thin.thinWallVoxels},
                                 {"unresolved_gap_voxels", thin.unresolvedGapVoxels},
                                 {"narrow_gap_voxels", thin.narrowGapVoxels}}},
                     {"checks", checks},
                     {"thin_features", regions},
                     {"mesh", meshJson},
                     {"pictures", pictures},
                     {"notes", notes},
                     {"passed", result.passed}};
    if (!o.report.empty()) {
        AtomicFile file(o.report);
        std::ofstream(file.tempPath()) << result.report.dump(2) << "\n";
        file.commit();
    }
    return result;
}

}  // namespace sdfdem
