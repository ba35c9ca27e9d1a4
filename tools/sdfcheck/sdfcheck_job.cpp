#include "tools/sdfcheck/sdfcheck_job.h"

#include <cmath>
#include <memory>
#include <ostream>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/length_spec.h"
#include "core/output_paths.h"
#include "sdfgrid/grid_io.h"
#include "sdfgrid/grid_validation.h"
#include "sdfgrid/thin_features.h"
#include "tools/sdfcheck/fitness_checks.h"
#include "tools/sdfcheck/level_set_checks.h"
#include "tools/sdfcheck/mesh_checks.h"
#include "tools/sdfcheck/mesh_comparison.h"
#include "tools/sdfcheck/mesh_reference.h"
#include "tools/sdfcheck/sdfcheck_findings.h"
#include "tools/sdfcheck/sdfcheck_report.h"
#include "tools/sdfcheck/sdfcheck_table.h"
#include "tools/sdfcheck/slice_image.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

// What sdfcheck reads and the report it writes: no output may be an input or another output.
OutputPaths inputsAndReport(const SdfCheckOptions& o) {
    OutputPaths paths;
    paths.addInput(o.grid, "the grid");
    paths.addInput(o.mesh, "--mesh");
    paths.addOutput(o.report, "--report");
    return paths;
}

// The slices asked for, once the report and the picture directory are known to be writable.
std::vector<SliceSpec> checkDestinations(const SdfCheckOptions& o) {
    inputsAndReport(o).check();
    std::vector<SliceSpec> slices;
    for (const auto& s : o.slices) slices.push_back(parseSlice(s));
    if (!slices.empty()) createOutputDirectory(o.pngDir, "--png-dir");
    return slices;
}

// The pictures' names depend on the grid's name, known once the grid is read: they are checked
// then, still before any check runs (two slices may name one file, or a file may be an input).
std::vector<fs::path> checkSliceDestinations(const SdfCheckOptions& o, const WallGrid& wall,
                                             const std::vector<SliceSpec>& slices) {
    OutputPaths paths = inputsAndReport(o);
    std::vector<fs::path> files;
    for (const SliceSpec& s : slices) {
        files.push_back(o.pngDir / sliceFileName(wall.name, s));
        paths.addOutput(files.back(), "--slice " + s.text);
    }
    paths.check();
    return files;
}

// --particle-diameter in metres; 0 when not given.
double particleDiameter(const SdfCheckOptions& o, double voxel) {
    if (o.particleDiameter.empty()) return 0;
    const LengthSpec d = parseLength(o.particleDiameter, "--particle-diameter");
    const double diameter = d.resolve(voxel);
    if (!(diameter > 0))
        throw UsageError(
            fmt::format("--particle-diameter '{}' must be positive", o.particleDiameter));
    return diameter;
}

void append(std::vector<CheckItem>& to, const std::vector<CheckItem>& items) {
    to.insert(to.end(), items.begin(), items.end());
}

// The grid against the exact distance of its mesh, made as mesh2sdf made it.
void compareWithReference(const SdfCheckOptions& o, const WallGrid& wall, bool keepErrors,
                          Progress& progress, SdfCheckFindings& f) {
    const ReferenceMesh reference = referenceMeshForGrid(o, wall, f.notes);
    checkReferenceFitsGrid(reference, wall, o.mesh);
    MeshComparisonOptions mo;
    mo.sample = o.sample;
    mo.seed = o.seed;
    mo.toleranceM = f.toleranceM;
    mo.signIgnoreM = 1e-3 * wall.voxelM;
    mo.worst = o.worst;
    mo.windingSign = reference.winding;
    mo.keepErrors = keepErrors;
    f.comparison = compareWithMesh(wall, reference.mesh, mo, progress);
    f.meshUnit = reference.unit;
    f.windingReference = reference.winding;
    append(f.items, meshCheckItems(*f.comparison, wall.voxelM, f.toleranceM));
}

using Outputs = std::vector<std::unique_ptr<AtomicFile>>;

// Each picture into its temporary file; renamed with the report once everything is written.
std::vector<SlicePicture> writeSlices(const WallGrid& wall, const std::vector<SliceSpec>& slices,
                                      const std::vector<fs::path>& files, const SdfCheckFindings& f,
                                      Outputs& outputs) {
    std::vector<SlicePicture> pictures;
    for (std::size_t k = 0; k < slices.size(); ++k) {
        outputs.push_back(std::make_unique<AtomicFile>(files[k]));
        writeSlicePng(wall, slices[k], f.comparison ? &*f.comparison : nullptr, f.toleranceM,
                      *outputs.back());
        pictures.push_back({slices[k].text, files[k]});
    }
    return pictures;
}

// The pictures and the report appear together or not at all.
void commitOutputs(const Outputs& outputs) {
    std::vector<AtomicFile*> files;
    for (const auto& file : outputs) files.push_back(file.get());
    AtomicFile::commitAll(files);
}

/// The length of a tolerance or margin flag, checked before the grid is read: a negative one
/// cannot be met or is not meant, so it is refused as a bad flag rather than failing a check.
LengthSpec nonNegativeLength(const std::string& text, const char* flag) {
    const LengthSpec spec = parseLength(text, flag);
    if (!(spec.value >= 0.0))
        throw UsageError(fmt::format("{} {}: must be 0 or more", flag, spec.text),
                         fmt::format("e.g. {} 1e-3vox or {} 0.01mm", flag, flag));
    return spec;
}

}  // namespace

SdfCheckResult runSdfCheck(const SdfCheckOptions& o, Progress& progress, std::ostream& out) {
    const std::vector<SliceSpec> slices = checkDestinations(o);
    const LengthSpec marginSpec = nonNegativeLength(o.bandMargin, "--band-margin");
    const LengthSpec toleranceSpec = nonNegativeLength(o.toleranceDistance, "--tolerance-distance");
    if (!(o.toleranceEikonal >= 0.0 && std::isfinite(o.toleranceEikonal)))
        throw UsageError(fmt::format("--tolerance-eikonal {}: must be a finite number, 0 or more",
                                     o.toleranceEikonal));
    const WallGrid wall = loadWallGrid(o.grid, o.gridName);
    const std::vector<fs::path> sliceFiles = checkSliceDestinations(o, wall, slices);
    const double h = wall.voxelM;
    SdfCheckFindings f;
    f.toleranceM = toleranceSpec.resolve(h);
    f.particleDiameterM = particleDiameter(o, h);
    f.notes = wall.warnings;

    LevelSetTolerances lt;
    lt.eikonalP99 = o.toleranceEikonal;
    f.levelSet = checkLevelSet(wall, lt, progress);
    f.items = f.levelSet.items;
    ThinFeatureOptions thin;
    thin.particleDiameterM = f.particleDiameterM;
    f.thin = findThinFeatures(wall, thin, progress);
    append(f.items, fitnessCheckItems(wall, f.thin, f.particleDiameterM, marginSpec.resolve(h)));
    if (!o.mesh.empty()) compareWithReference(o, wall, !slices.empty(), progress, f);
    // Nothing is written once a stop signal has come: the checks are not all done.
    if (progress.wasInterrupted()) throw Interrupted();
    Outputs outputs;
    f.pictures = writeSlices(wall, slices, sliceFiles, f, outputs);
    f.passed = true;
    for (const CheckItem& c : f.items) f.passed = f.passed && c.verdict != Verdict::Fail;

    SdfCheckResult result;
    result.passed = f.passed;
    for (const SlicePicture& p : f.pictures) result.pictures.push_back(p.file);
    if (!o.quiet) printSdfCheckTable(out, o.grid, wall, f);
    result.report = sdfCheckReport(o, wall, f);
    if (!o.report.empty()) {
        outputs.push_back(std::make_unique<AtomicFile>(o.report));
        outputs.back()->write(result.report.dump(2) + "\n");
    }
    commitOutputs(outputs);
    return result;
}

}  // namespace sdfdem
