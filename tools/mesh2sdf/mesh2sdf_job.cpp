#include "tools/mesh2sdf/mesh2sdf_job.h"

#include <tbb/parallel_invoke.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <vector>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "mesh/mesh_import.h"
#include "mesh/mesh_preparation.h"
#include "mesh/pseudonormal_sign.h"
#include "mesh/self_intersections.h"
#include "mesh/winding_number.h"
#include "sdfgrid/grid_io.h"
#include "tools/mesh2sdf/grid_metadata.h"
#include "tools/mesh2sdf/memory_limit.h"
#include "tools/mesh2sdf/mesh2sdf_report.h"
#include "tools/mesh2sdf/mesh2sdf_settings.h"
#include "tools/mesh2sdf/mesh2sdf_summary.h"
#include "tools/mesh2sdf/opening_measurement.h"
#include "tools/mesh2sdf/sign_choice.h"

namespace sdfdem {
using nlohmann::json;

namespace {

// A warning goes to the user at once and into the result (and so the report).
using Warn = std::function<void(const std::string&)>;

ImportedMesh importInput(const Mesh2SdfOptions& o, const Mesh2SdfSettings& settings,
                         Progress& progress, const Warn& warn) {
    progress.beginStage("import", 1);
    MeshImportOptions importOptions;
    importOptions.unit = o.unit;
    importOptions.meshName = o.meshName;
    // STEP/IGES: the chord error allowed is a length or a fraction of the voxel, which auto
    // sizes from the exact extent of the CAD surfaces.
    importOptions.cad.solid = o.solid;
    importOptions.cad.angularDeflectionRad = settings.angularDeflectionRad;
    importOptions.cad.linearDeflection = [&](const BoundingBox& box) {
        return settings.deflection.resolve(resolveVoxel(o, box));
    };
    ImportedMesh imported = importMesh(o.input, importOptions);
    progress.endStage();
    for (const auto& note : imported.notes) progress.message("mesh2sdf: " + note);
    for (const auto& w : imported.warnings) warn(w);
    if (!imported.cad &&
        (!o.deflection.empty() || o.angularDeflection != "0.5rad" || o.maxChordError != "0.1vox"))
        warn(
            "--deflection, --angular-deflection and --max-chord-error apply to STEP and IGES "
            "input only; this mesh is used as it is");
    return imported;
}

// The triangles are exact for the grid; the CAD surfaces are within the chord error of them,
// which should not exceed --max-chord-error.
void warnOfChordError(const Mesh2SdfOptions& o, const ImportedMesh& imported, double voxel,
                      double maxChordErrorM, const Warn& warn) {
    const CadReport& cad = *imported.cad;
    // 1e-9: the default deflection and the default limit are the same number.
    if (!(cad.chordErrorM > maxChordErrorM * (1 + 1e-9))) return;
    const double u = imported.scaleToM;
    warn(fmt::format(
        "the tessellation's chord error is {:.4g} {} ({:.3g} voxel), more than the {:.4g} "
        "{} ({:.3g} voxel) --max-chord-error allows: the grid is exact for the "
        "triangles, but they miss the CAD surfaces by up to that; lower --deflection "
        "(now {}) to {:.3g}vox or less{}",
        cad.chordErrorM / u, imported.unit, cad.chordErrorM / voxel, maxChordErrorM / u,
        imported.unit, maxChordErrorM / voxel, deflectionText(o), maxChordErrorM / voxel,
        cad.chordErrorM > cad.linearDeflectionM * 1.5
            ? " (BRepMesh did not reach the deflection asked for: check the part for "
              "tiny or broken faces)"
            : ", or accept it with a larger --max-chord-error"));
}

// --check-self-intersections: the pairs (printed, and a warning when any) as the report has them.
json checkSelfIntersections(const TriangleMesh& mesh, bool quiet, Progress& progress,
                            std::ostream& out, const Warn& warn) {
    progress.beginStage("self-intersections", 1);
    const SelfIntersectionReport si = findSelfIntersections(mesh);
    progress.endStage();
    if (!quiet) printSelfIntersections(out, si.pairs);
    if (si.pairs > 0) {
        const auto& at = si.sampleLocations.front();
        warn(
            fmt::format("{} pairs of triangles intersect, e.g. near ({:.6g}, {:.6g}, {:.6g}) "
                        "m; distances stay exact, the sign near them may not be",
                        si.pairs, at.x(), at.y(), at.z()));
    }
    return selfIntersectionsJson(si);
}

NarrowBandOptions bandOptions(const Mesh2SdfOptions& o, const GridLengths& lengths) {
    NarrowBandOptions band;
    band.voxelM = lengths.voxel;
    band.exteriorBandM = lengths.exterior;
    band.interiorBandM = lengths.interior;
    band.search = o.search == "tree" ? NearestSearch::SeededTree : NearestSearch::LeafCandidates;
    band.gridName = o.gridName.empty() ? o.input.stem().string() : o.gridName;
    return band;
}

// The search tree and the sign structure, then the narrow band over them.
openvdb::FloatGrid::Ptr computeGrid(const TriangleMesh& mesh, bool winding,
                                    const NarrowBandOptions& band, Progress& progress,
                                    NarrowBandStats* stats) {
    progress.beginStage("search tree", 1);
    // The search tree and the sign structure are independent: build them side by side.
    std::unique_ptr<MeshDistance> distancePtr;
    std::unique_ptr<PseudonormalSign> pseudo;
    std::unique_ptr<WindingNumber> windingNumber;
    tbb::parallel_invoke([&] { distancePtr = std::make_unique<MeshDistance>(mesh); },
                         [&] {
                             if (winding)
                                 windingNumber = std::make_unique<WindingNumber>(mesh);
                             else
                                 pseudo = std::make_unique<PseudonormalSign>(mesh);
                         });
    const MeshDistance& distance = *distancePtr;
    progress.endStage();
    return buildNarrowBand(distance, pseudo.get(), windingNumber.get(), band, progress, stats);
}

// The grid and the report appear together or not at all: each is written to its temporary
// name, and both are renamed only once both are complete.
void writeOutputs(const Mesh2SdfOptions& o, const openvdb::FloatGrid::Ptr& grid,
                  const json& report) {
    AtomicFile vdb(o.output);
    writeGrids(vdb, {grid});
    std::vector<AtomicFile*> files{&vdb};
    std::optional<AtomicFile> reportFile;
    if (!o.report.empty()) {
        reportFile.emplace(o.report);
        reportFile->write(report.dump(2) + "\n");
        files.push_back(&*reportFile);
    }
    AtomicFile::commitAll(files);
}

// The narrowest opening, measured and written into the grid (opening_measurement.h).
void recordOpening(const Mesh2SdfOptions& o, const GridLengths& lengths,
                   const openvdb::FloatGrid::Ptr& grid, Progress& progress, std::ostream& out,
                   const Warn& warn, Mesh2SdfResult& result) {
    if (o.openingSearch == "0") return;
    const double searchM = parseLength(o.openingSearch, "--opening-search").resolve(lengths.voxel);
    if (!(searchM > 0)) return;
    std::vector<std::string> warnings;
    const GridOpening opening = measureOpening(grid, searchM, progress, warnings);
    for (const std::string& w : warnings) warn(w);
    writeGridOpening(*grid, opening);
    result.opening = opening;
    if (o.quiet) return;
    if (opening.found())
        out << fmt::format("narrowest opening {:.4g} mm, at ({:.4g}, {:.4g}, {:.4g}) mm\n",
                           opening.narrowestM * 1e3, opening.atM.x() * 1e3, opening.atM.y() * 1e3,
                           opening.atM.z() * 1e3);
    else
        out << fmt::format("no opening narrower than {:.4g} mm (--opening-search)\n",
                           searchM * 1e3);
}

}  // namespace

Mesh2SdfResult runMesh2Sdf(const Mesh2SdfOptions& o, Progress& progress, std::ostream& out) {
    const auto start = std::chrono::steady_clock::now();
    Mesh2SdfResult result;
    const Warn warn = [&](const std::string& text) {
        result.warnings.push_back(text);
        progress.warning("mesh2sdf: warning: " + text);
    };
    const bool quiet = o.quiet;

    // Usage first: nothing is computed for a run that could not write its result.
    const Mesh2SdfSettings settings = checkMesh2SdfOptions(o);
    ImportedMesh imported = importInput(o, settings, progress, warn);
    TriangleMesh& mesh = imported.mesh;
    // The grid is sized from the CAD surfaces themselves when there are any.
    const BoundingBox sizingBox = imported.cad ? imported.cad->exactBoxM : boundingBox(mesh);

    const MeshPreparation prep = prepareMesh(mesh, o.invert, o.input.string());
    double maxChordErrorM = 0;
    if (imported.cad) {
        const double voxel = resolveVoxel(o, sizingBox);
        maxChordErrorM = settings.maxChordError.resolve(voxel);
        if (!quiet) {
            printMeshSource(out, o.input, imported);
            printCad(out, *imported.cad, imported.unit, imported.scaleToM, voxel, maxChordErrorM);
        }
        warnOfChordError(o, imported, voxel, maxChordErrorM, warn);
    } else if (!quiet) {
        printMeshSource(out, o.input, imported);
    }
    if (!quiet) printDiagnosis(out, prep.original, imported.unit, imported.scaleToM);
    for (const auto& w : prep.warnings) warn(w);
    result.diagnosis = prep.diagnosis;
    const json selfIntersections = o.checkSelfIntersections
                                       ? checkSelfIntersections(mesh, quiet, progress, out, warn)
                                       : json(nullptr);

    const SignChoice sign = chooseSign(o.sign, prep.diagnosis);
    if (!sign.warning.empty()) warn(sign.warning);
    result.signMethod = sign.method;
    if (!quiet) printSign(out, sign);

    const double voxel = resolveVoxel(o, sizingBox);
    if (o.voxel == "auto" && !quiet) printAutoVoxel(out, voxel);
    const double across = sizingBox.extent().maxCoeff();
    if (across < 4.0 * voxel)
        warn(
            fmt::format("the voxel, {:.4g} m, is larger than a quarter of the part ({:.4g} m "
                        "across): the grid cannot represent its shape; was --voxel meant in "
                        "other units?",
                        voxel, across));
    const GridLengths lengths = resolveBands(o, voxel);
    result.voxelM = lengths.voxel;
    result.exteriorBandM = lengths.exterior;
    result.interiorBandM = lengths.interior;

    NarrowBandOptions band = bandOptions(o, lengths);
    const bool winding = sign.method == "winding";
    result.estimatedBytes = estimateNarrowBandBytes(prep.diagnosis, band, winding);
    if (!quiet) printGridPlan(out, lengths, result.estimatedBytes);
    checkMemoryNeed(result.estimatedBytes, settings.memoryLimit);
    // Checked again once the band's leaves are known: they alone must fit under the limit.
    band.maxLeafBytes = settings.memoryLimit;
    openvdb::FloatGrid::Ptr grid = computeGrid(mesh, winding, band, progress, &result.stats);

    const GridContract contract =
        gridContractFor(o, imported, sign.method, lengths, prep.diagnosis);
    writeGridContract(*grid, contract);
    // How the CAD surfaces were tessellated, so that sdfcheck --mesh can do it alike.
    if (imported.cad) writeCadMetadata(*grid, *imported.cad, o.solid);
    recordOpening(o, lengths, grid, progress, out, warn, result);

    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.report = mesh2sdfReport(o, imported, contract, prep.flippedInverted, selfIntersections,
                                   sign, band.gridName, maxChordErrorM, result);
    if (result.opening) result.report["narrowest_opening"] = openingJson(*result.opening);
    progress.beginStage("write", 1);
    writeOutputs(o, grid, result.report);
    progress.endStage();
    if (!quiet) printWritten(out, o.output, band.gridName, result.stats, result.seconds);
    return result;
}

}  // namespace sdfdem
