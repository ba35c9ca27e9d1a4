#include "tools/mesh2sdf/mesh2sdf_job.h"

#include <tbb/parallel_invoke.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <ostream>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/length_spec.h"
#include "core/sha256.h"
#include "sdfgrid/grid_contract.h"
#include "sdfgrid/grid_io.h"
#include "mesh/angle_spec.h"
#include "mesh/mesh_import.h"
#include "mesh/mesh_preparation.h"
#include "mesh/pseudonormal_sign.h"
#include "mesh/self_intersections.h"
#include "mesh/winding_number.h"

namespace sdfdem {
namespace fs = std::filesystem;
using nlohmann::json;

std::size_t parseByteSize(const std::string& text, const std::string& what) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double number = std::strtod(begin, &end);
    std::string unit(end);
    double scale = 0;
    if (unit.empty() || unit == "B") scale = 1;
    else if (unit == "K" || unit == "KiB" || unit == "k") scale = 1024.0;
    else if (unit == "M" || unit == "MiB") scale = 1024.0 * 1024;
    else if (unit == "G" || unit == "GiB") scale = 1024.0 * 1024 * 1024;
    else if (unit == "T" || unit == "TiB") scale = 1024.0 * 1024 * 1024 * 1024;
    if (end == begin || scale == 0 || !(number > 0)) {
        throw UsageError(fmt::format("{}: '{}' is not a memory size", what, text),
                         "write e.g. 8GiB, 512MiB or 2G");
    }
    return static_cast<std::size_t>(number * scale);
}

std::size_t defaultMemoryLimit() {
    const long pages = ::sysconf(_SC_PHYS_PAGES);
    const long pageSize = ::sysconf(_SC_PAGE_SIZE);
    if (pages <= 0 || pageSize <= 0) return std::size_t(8) << 30;
    return static_cast<std::size_t>(0.8 * static_cast<double>(pages) * pageSize);
}

namespace {

json boxJson(const BoundingBox& box, double scale) {
    return {{"min", {box.min.x() * scale, box.min.y() * scale, box.min.z() * scale}},
            {"max", {box.max.x() * scale, box.max.y() * scale, box.max.z() * scale}}};
}

json edgeSamples(const std::vector<MeshEdgeSample>& samples) {
    json list = json::array();
    for (const auto& e : samples) {
        list.push_back({{"vertices", {e.a, e.b}},
                        {"from_m", {e.pa.x(), e.pa.y(), e.pa.z()}},
                        {"to_m", {e.pb.x(), e.pb.y(), e.pb.z()}},
                        {"faces", e.faces}});
    }
    return list;
}

json diagnosisJson(const MeshDiagnosis& d, double scaleToM) {
    return {{"triangles", d.triangles},
            {"vertices", d.vertices},
            {"bbox_m", boxJson(d.bbox, 1.0)},
            {"bbox_unit", boxJson(d.bbox, 1.0 / scaleToM)},
            {"edges", d.edges},
            {"boundary_edges", d.boundaryEdges},
            {"non_manifold_edges", d.nonManifoldEdges},
            {"inconsistent_edges", d.inconsistentEdges},
            {"degenerate_faces", d.degenerateFaces},
            {"duplicate_faces", d.duplicateFaces},
            {"closed", d.closed()},
            {"consistently_oriented", d.consistentlyOriented()},
            {"enclosed_volume_m3", d.signedVolume},
            {"surface_area_m2", d.surfaceArea},
            {"boundary_edge_samples", edgeSamples(d.boundarySamples)},
            {"non_manifold_edge_samples", edgeSamples(d.nonManifoldSamples)}};
}

std::string formatBox(const BoundingBox& b, double scale, const std::string& unit) {
    return fmt::format("[{:.6g}, {:.6g}, {:.6g}] – [{:.6g}, {:.6g}, {:.6g}] {}", b.min.x() * scale,
                       b.min.y() * scale, b.min.z() * scale, b.max.x() * scale, b.max.y() * scale,
                       b.max.z() * scale, unit);
}

void printDiagnosis(std::ostream& out, const MeshDiagnosis& d, const std::string& unit,
                    double scaleToM) {
    out << fmt::format("  triangles          {}\n", d.triangles);
    out << fmt::format("  vertices           {}\n", d.vertices);
    out << fmt::format("  bounding box       {}\n", formatBox(d.bbox, 1.0 / scaleToM, unit));
    out << fmt::format("                     {}\n", formatBox(d.bbox, 1.0, "m"));
    out << fmt::format("  boundary edges     {}{}\n", d.boundaryEdges,
                       d.boundaryEdges ? "  (holes: the mesh is open)" : "");
    out << fmt::format("  non-manifold edges {}\n", d.nonManifoldEdges);
    out << fmt::format("  degenerate faces   {}\n", d.degenerateFaces);
    out << fmt::format("  duplicate faces    {}\n", d.duplicateFaces);
    out << fmt::format("  orientation        {}\n",
                       d.consistentlyOriented()
                           ? "consistent"
                           : fmt::format("inconsistent on {} edges", d.inconsistentEdges));
    out << fmt::format("  enclosed volume    {:.6g} m³ ({:.6g} {}³){}\n", d.signedVolume,
                       d.signedVolume / (scaleToM * scaleToM * scaleToM), unit,
                       d.signedVolume < 0 ? "  (negative: normals point inwards)" : "");
}

struct ResolvedLengths {
    double voxel, exterior, interior;
};

// The voxel size in metres: --voxel, or auto from the extent of `box`.
double resolveVoxel(const Mesh2SdfOptions& o, const BoundingBox& box) {
    double voxel = 0;
    if (o.voxel == "auto") {
        voxel = box.extent().maxCoeff() / 200.0;
    } else {
        const LengthSpec v = parseLength(o.voxel, "--voxel");
        if (v.inVoxels)
            throw UsageError(fmt::format("--voxel '{}': the voxel size cannot be given in voxels",
                                         o.voxel),
                             "give a length, e.g. --voxel 0.05mm");
        voxel = v.value;
    }
    if (!(voxel > 0) || !std::isfinite(voxel)) {
        throw UsageError(fmt::format("--voxel '{}': the voxel size must be positive", o.voxel),
                         "give a positive length, e.g. --voxel 0.05mm");
    }
    // OpenVDB refuses a linear transform whose determinant is below 3e-15 (ScaleMap), so
    // grids in metres cannot have voxels finer than about 14.4 µm.
    if (voxel * voxel * voxel < 3.0e-15) {
        throw UsageError(fmt::format("--voxel {:.4g} m is finer than the 14.4 µm OpenVDB can "
                                     "represent in a grid of metres",
                                     voxel),
                         "choose --voxel 0.015mm or coarser");
    }
    return voxel;
}

ResolvedLengths resolveLengths(const Mesh2SdfOptions& o, const BoundingBox& box,
                               std::ostream& out, bool quiet) {
    ResolvedLengths r{};
    r.voxel = resolveVoxel(o, box);
    if (o.voxel == "auto" && !quiet)
        out << fmt::format("  voxel              {:.6g} m (auto: longest extent / 200; set "
                           "--voxel to choose)\n",
                           r.voxel);
    const LengthSpec ext = parseLength(o.band, "--band");
    const LengthSpec in = parseLength(o.interiorBand, "--interior-band");
    r.exterior = ext.resolve(r.voxel);
    r.interior = in.resolve(r.voxel);
    for (const auto& [spec, value, flag] :
         {std::tuple{ext, r.exterior, "--band"}, std::tuple{in, r.interior, "--interior-band"}}) {
        if (value < r.voxel * (1.0 - 1e-12)) {
            throw UsageError(
                fmt::format("{} '{}' is {:.4g} voxels, narrower than one voxel ({:.6g} m)", flag,
                            spec.text, value / r.voxel, r.voxel),
                fmt::format("a narrow band needs at least one voxel on each side; use {} 3vox", flag));
        }
    }
    return r;
}

json cadJson(const CadReport& c, double voxel, double maxChordError) {
    json bodies = json::array();
    for (const auto& b : c.bodies) {
        bodies.push_back({{"number", b.number},
                          {"kind", b.kind},
                          {"name", b.name},
                          {"item_name", b.itemName},
                          {"faces", b.faces},
                          {"free_edges", b.freeEdges},
                          {"used", b.used}});
    }
    return {{"format", c.format},
            {"schema", c.schema},
            {"originating_system", c.originatingSystem},
            {"file_unit", c.fileUnit},
            {"file_unit_to_m", c.fileUnitToM},
            {"unit_overridden", c.unitOverridden},
            {"bodies", bodies},
            {"curves_ignored", c.curves},
            {"faces", c.faces},
            {"failed_faces", c.failedFaces},
            {"collapsed_triangles", c.collapsedTriangles},
            {"linear_deflection_m", c.linearDeflectionM},
            {"angular_deflection_rad", c.angularDeflectionRad},
            {"chord_error_m", c.chordErrorM},
            {"chord_error_voxels", c.chordErrorM / voxel},
            {"max_chord_error_m", maxChordError},
            {"exact_bbox_m", boxJson(c.exactBoxM, 1.0)},
            {"seconds", {{"read", c.readSeconds}, {"tessellate", c.tessellateSeconds}}}};
}

void printCad(std::ostream& out, const CadReport& c, const std::string& unit, double scaleToM,
              double voxel, double maxChordError) {
    std::size_t shown = 0;
    for (const auto& b : c.bodies) {
        if (shown == 8) {
            out << fmt::format("                     ... and {} more bodies\n",
                               c.bodies.size() - shown);
            break;
        }
        out << fmt::format("  {:<18} {}: {} faces, {}{}\n", shown ? "" : "bodies", b.label(),
                           b.faces,
                           b.freeEdges ? fmt::format("open ({} free edges)", b.freeEdges)
                                       : std::string("closed"),
                           b.used ? "" : "  (not used: --solid)");
        ++shown;
    }
    out << fmt::format("  tessellation       deflection {:.4g} {} ({:.3g} voxel), angular "
                       "{:.3g}°, {:.2f} s\n",
                       c.linearDeflectionM / scaleToM, unit, c.linearDeflectionM / voxel,
                       c.angularDeflectionRad * 180.0 / M_PI, c.tessellateSeconds);
    out << fmt::format("  chord error        {:.4g} {} ({:.3g} voxel), allowed {:.4g} {} ({:.3g} "
                       "voxel){}\n",
                       c.chordErrorM / scaleToM, unit, c.chordErrorM / voxel,
                       maxChordError / scaleToM, unit, maxChordError / voxel,
                       c.chordErrorM > maxChordError ? "  (exceeded)" : "");
}

}  // namespace

Mesh2SdfResult runMesh2Sdf(const Mesh2SdfOptions& o, Progress& progress, std::ostream& out) {
    const auto start = std::chrono::steady_clock::now();
    Mesh2SdfResult result;
    auto warn = [&](const std::string& text) {
        result.warnings.push_back(text);
        progress.message("mesh2sdf: warning: " + text);
    };
    const bool quiet = o.quiet;

    // Usage first: nothing is computed for a run that could not write its result.
    if (o.output.empty()) throw UsageError("no output file given", "add -o OUT.vdb");
    checkWritableDestination(o.output, "-o");
    if (!o.report.empty()) checkWritableDestination(o.report, "--report");
    if (o.sign != "auto" && o.sign != "pseudonormal" && o.sign != "winding")
        throw UsageError(fmt::format("--sign '{}' is not a sign method", o.sign),
                         "use auto, pseudonormal or winding");
    if (o.search != "leaf" && o.search != "tree")
        throw UsageError(fmt::format("--search '{}' is not a search method", o.search),
                         "use leaf or tree");
    if (!o.unit.empty()) unitToMetres(o.unit, "--unit");
    if (o.voxel != "auto") parseLength(o.voxel, "--voxel");
    parseLength(o.band, "--band");
    parseLength(o.interiorBand, "--interior-band");
    const LengthSpec deflection =
        parseLength(o.deflection.empty() ? std::string("0.1vox") : o.deflection, "--deflection");
    const LengthSpec maxChordError = parseLength(o.maxChordError, "--max-chord-error");
    const double angularDeflection = parseAngle(o.angularDeflection, "--angular-deflection");
    const std::size_t memoryLimit =
        o.maxMemory.empty() ? defaultMemoryLimit() : parseByteSize(o.maxMemory, "--max-memory");

    progress.beginStage("import", 1);
    MeshImportOptions importOptions;
    importOptions.unit = o.unit;
    importOptions.meshName = o.meshName;
    // STEP/IGES: the chord error allowed is a length or a fraction of the voxel, which auto
    // sizes from the exact extent of the CAD surfaces.
    importOptions.cad.solid = o.solid;
    importOptions.cad.angularDeflectionRad = angularDeflection;
    importOptions.cad.linearDeflection = [&](const BoundingBox& box) {
        return deflection.resolve(resolveVoxel(o, box));
    };
    ImportedMesh imported = importMesh(o.input, importOptions);
    progress.endStage();
    for (const auto& note : imported.notes) progress.message("mesh2sdf: " + note);
    for (const auto& w : imported.warnings) warn(w);
    if (!imported.cad && (!o.deflection.empty() || o.angularDeflection != "0.5rad" ||
                          o.maxChordError != "0.1vox"))
        warn("--deflection, --angular-deflection and --max-chord-error apply to STEP and IGES "
             "input only; this mesh is used as it is");
    TriangleMesh& mesh = imported.mesh;
    // The grid is sized from the CAD surfaces themselves when there are any.
    const BoundingBox sizingBox = imported.cad ? imported.cad->exactBoxM : boundingBox(mesh);

    MeshPreparation prep = prepareMesh(mesh, o.invert);
    double maxChordErrorM = 0;
    if (imported.cad) {
        const CadReport& cad = *imported.cad;
        const double voxel = resolveVoxel(o, sizingBox);
        maxChordErrorM = maxChordError.resolve(voxel);
        if (!quiet) {
            out << fmt::format("mesh {} ({} {}{}, unit {})\n", o.input.string(), imported.format,
                               cad.schema,
                               cad.originatingSystem.empty()
                                   ? std::string()
                                   : " from '" + cad.originatingSystem + "'",
                               imported.unit);
            printCad(out, cad, imported.unit, imported.scaleToM, voxel, maxChordErrorM);
        }
        // 1e-9: the default deflection and the default limit are the same number.
        if (cad.chordErrorM > maxChordErrorM * (1 + 1e-9)) {
            const double u = imported.scaleToM;
            warn(fmt::format(
                "the tessellation's chord error is {:.4g} {} ({:.3g} voxel), more than the {:.4g} "
                "{} ({:.3g} voxel) --max-chord-error allows: the grid is exact for the "
                "triangles, but they miss the CAD surfaces by up to that; lower --deflection "
                "(now {}) to {:.3g}vox or less{}",
                cad.chordErrorM / u, imported.unit, cad.chordErrorM / voxel, maxChordErrorM / u,
                imported.unit, maxChordErrorM / voxel,
                o.deflection.empty() ? std::string("0.1vox") : o.deflection,
                maxChordErrorM / voxel,
                cad.chordErrorM > cad.linearDeflectionM * 1.5
                    ? " (BRepMesh did not reach the deflection asked for: check the part for "
                      "tiny or broken faces)"
                    : ", or accept it with a larger --max-chord-error"));
        }
    } else if (!quiet) {
        out << fmt::format("mesh {} ({}, unit {})\n", o.input.string(), imported.format,
                           imported.unit);
    }
    if (!quiet) printDiagnosis(out, prep.original, imported.unit, imported.scaleToM);
    for (const auto& w : prep.warnings) warn(w);
    const MeshDiagnosis& diagnosis = prep.diagnosis;
    const bool flippedInverted = prep.flippedInverted;
    result.diagnosis = diagnosis;

    json selfIntersectionJson = nullptr;
    if (o.checkSelfIntersections) {
        progress.beginStage("self-intersections", 1);
        const SelfIntersectionReport si = findSelfIntersections(mesh);
        progress.endStage();
        json samples = json::array();
        for (std::size_t i = 0; i < si.samplePairs.size(); ++i) {
            const auto& at = si.sampleLocations[i];
            samples.push_back({{"triangles", {si.samplePairs[i].first, si.samplePairs[i].second}},
                               {"near_m", {at.x(), at.y(), at.z()}}});
        }
        selfIntersectionJson = {{"pairs", si.pairs}, {"samples", samples}};
        if (!quiet) out << fmt::format("  self-intersections {} triangle pairs\n", si.pairs);
        if (si.pairs > 0) {
            const auto& at = si.sampleLocations.front();
            warn(fmt::format("{} pairs of triangles intersect, e.g. near ({:.6g}, {:.6g}, {:.6g}) "
                             "m; distances stay exact, the sign near them may not be",
                             si.pairs, at.x(), at.y(), at.z()));
        }
    }

    // The sign method: pseudonormals are exact and fast, but only on a watertight mesh.
    std::string reason;
    std::string method = o.sign;
    if (method == "auto") {
        if (diagnosis.watertight()) {
            method = "pseudonormal";
            reason = "the mesh is closed, manifold, consistently oriented and has no degenerate "
                     "faces";
        } else {
            method = "winding";
            reason = fmt::format("the mesh is not watertight ({} boundary, {} non-manifold edges, "
                                 "{} degenerate faces)",
                                 diagnosis.boundaryEdges, diagnosis.nonManifoldEdges,
                                 diagnosis.degenerateFaces);
        }
    } else {
        reason = "--sign " + method;
        if (method == "pseudonormal" && !diagnosis.watertight())
            warn("--sign pseudonormal on a mesh that is not watertight: expect sign errors near "
                 "its holes and defects (auto would choose winding)");
    }
    result.signMethod = method;
    if (!quiet) out << fmt::format("  sign               {}: {}\n", method, reason);

    const ResolvedLengths lengths = resolveLengths(o, sizingBox, out, quiet);
    result.voxelM = lengths.voxel;
    result.exteriorBandM = lengths.exterior;
    result.interiorBandM = lengths.interior;

    NarrowBandOptions band;
    band.voxelM = lengths.voxel;
    band.exteriorBandM = lengths.exterior;
    band.interiorBandM = lengths.interior;
    band.search = o.search == "tree" ? NearestSearch::SeededTree : NearestSearch::LeafCandidates;
    band.gridName = o.gridName.empty() ? o.input.stem().string() : o.gridName;

    const bool winding = method == "winding";
    result.estimatedBytes = estimateNarrowBandBytes(diagnosis, band, winding);
    if (!quiet)
        out << fmt::format("  grid               voxel {:.6g} m, band +{:.6g}/−{:.6g} m ({:.3g}/{:.3g} "
                           "voxels), memory estimate {:.1f} MiB\n",
                           lengths.voxel, lengths.exterior, lengths.interior,
                           lengths.exterior / lengths.voxel, lengths.interior / lengths.voxel,
                           result.estimatedBytes / 1048576.0);
    if (result.estimatedBytes > memoryLimit) {
        throw UsageError(fmt::format("the grid would need about {:.1f} GiB, more than the limit "
                                     "of {:.1f} GiB",
                                     result.estimatedBytes / 1073741824.0,
                                     memoryLimit / 1073741824.0),
                         fmt::format("choose a larger --voxel (twice the voxel needs a quarter of "
                                     "the memory), or raise --max-memory"));
    }
    // Checked again once the band's leaves are known: they alone must fit under the limit.
    band.maxLeafBytes = memoryLimit;

    progress.beginStage("search tree", 1);
    // The search tree and the sign structure are independent: build them side by side.
    std::unique_ptr<MeshDistance> distancePtr;
    std::unique_ptr<PseudonormalSign> pseudo;
    std::unique_ptr<WindingNumber> windingNumber;
    tbb::parallel_invoke([&] { distancePtr = std::make_unique<MeshDistance>(mesh); },
                         [&] {
                             if (winding) windingNumber = std::make_unique<WindingNumber>(mesh);
                             else pseudo = std::make_unique<PseudonormalSign>(mesh);
                         });
    const MeshDistance& distance = *distancePtr;
    progress.endStage();

    openvdb::FloatGrid::Ptr grid =
        buildNarrowBand(distance, pseudo.get(), windingNumber.get(), band, progress, &result.stats);

    GridContract contract;
    contract.generator = std::string("mesh2sdf ") + SDFDEM_VERSION;
    contract.source = o.input.filename().string();
    contract.sourceSha256 = sha256OfFile(o.input);
    contract.sourceUnit = imported.unit;
    contract.scaleToM = imported.scaleToM;
    contract.signMethod = method;
    contract.exteriorBandM = lengths.exterior;
    contract.interiorBandM = lengths.interior;
    contract.triangles = static_cast<std::int64_t>(diagnosis.triangles);
    contract.meshClosed = diagnosis.closed();
    contract.inverted = o.invert;
    writeGridContract(*grid, contract);
    if (imported.cad) {
        // How the CAD surfaces were tessellated, so that sdfcheck --mesh can do it alike.
        const CadReport& cad = *imported.cad;
        grid->insertMeta("sdf_cad_format", openvdb::StringMetadata(cad.format));
        grid->insertMeta("sdf_cad_solid", openvdb::StringMetadata(o.solid));
        grid->insertMeta("sdf_cad_linear_deflection_m",
                         openvdb::DoubleMetadata(cad.linearDeflectionM));
        grid->insertMeta("sdf_cad_angular_deflection_rad",
                         openvdb::DoubleMetadata(cad.angularDeflectionRad));
        grid->insertMeta("sdf_cad_chord_error_m", openvdb::DoubleMetadata(cad.chordErrorM));
    }

    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    result.report = {
        {"generator", contract.generator},
        {"input", {{"file", o.input.string()},
                   {"format", imported.format},
                   {"unit", imported.unit},
                   {"scale_to_m", imported.scaleToM},
                   {"meshes", imported.meshNames},
                   {"mesh", o.meshName},
                   {"sha256", contract.sourceSha256}}},
        {"cad", imported.cad ? cadJson(*imported.cad, lengths.voxel, maxChordErrorM)
                             : json(nullptr)},
        {"diagnosis", diagnosisJson(diagnosis, imported.scaleToM)},
        {"self_intersections", selfIntersectionJson},
        {"inverted_normals_fixed", flippedInverted},
        {"invert", o.invert},
        {"sign", {{"method", method}, {"reason", reason}}},
        {"grid", {{"file", o.output.string()},
                  {"name", band.gridName},
                  {"voxel_m", lengths.voxel},
                  {"exterior_band_m", lengths.exterior},
                  {"interior_band_m", lengths.interior},
                  {"active_voxels", result.stats.activeVoxels},
                  {"leaves", result.stats.leaves},
                  {"search", o.search},
                  {"estimated_bytes", result.estimatedBytes}}},
        {"seconds", {{"total", result.seconds},
                     {"topology", result.stats.topologySeconds},
                     {"distances", result.stats.distanceSeconds}}},
        {"warnings", result.warnings}};

    progress.beginStage("write", 1);
    writeGridFile(o.output, {grid});
    progress.endStage();
    if (!o.report.empty()) {
        AtomicFile file(o.report);
        std::ofstream(file.tempPath()) << result.report.dump(2) << "\n";
        file.commit();
    }
    if (!quiet)
        out << fmt::format("wrote {}: grid '{}', {} active voxels in {} leaves, {:.2f} s\n",
                           o.output.string(), band.gridName, result.stats.activeVoxels,
                           result.stats.leaves, result.seconds);
    return result;
}

}  // namespace sdfdem
