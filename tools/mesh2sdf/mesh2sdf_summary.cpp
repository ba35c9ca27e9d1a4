#include "tools/mesh2sdf/mesh2sdf_summary.h"

#include <cmath>
#include <ostream>

#include <fmt/format.h>

namespace sdfdem {

namespace {

std::string formatBox(const BoundingBox& b, double scale, const std::string& unit) {
    return fmt::format("[{:.6g}, {:.6g}, {:.6g}] – [{:.6g}, {:.6g}, {:.6g}] {}", b.min.x() * scale,
                       b.min.y() * scale, b.min.z() * scale, b.max.x() * scale, b.max.y() * scale,
                       b.max.z() * scale, unit);
}

}  // namespace

void printMeshSource(std::ostream& out, const std::filesystem::path& input,
                     const ImportedMesh& imported) {
    if (!imported.cad) {
        out << fmt::format("mesh {} ({}, unit {})\n", input.string(), imported.format,
                           imported.unit);
        return;
    }
    const CadReport& cad = *imported.cad;
    out << fmt::format(
        "mesh {} ({} {}{}, unit {})\n", input.string(), imported.format, cad.schema,
        cad.originatingSystem.empty() ? std::string() : " from '" + cad.originatingSystem + "'",
        imported.unit);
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
        out << fmt::format(
            "  {:<18} {}: {} faces, {}{}\n", shown ? "" : "bodies", b.label(), b.faces,
            b.freeEdges ? fmt::format("open ({} free edges)", b.freeEdges) : std::string("closed"),
            b.used ? "" : "  (not used: --solid)");
        ++shown;
    }
    out << fmt::format(
        "  tessellation       deflection {:.4g} {} ({:.3g} voxel), angular "
        "{:.3g}°, {:.2f} s\n",
        c.linearDeflectionM / scaleToM, unit, c.linearDeflectionM / voxel,
        c.angularDeflectionRad * 180.0 / M_PI, c.tessellateSeconds);
    out << fmt::format(
        "  chord error        {:.4g} {} ({:.3g} voxel), allowed {:.4g} {} ({:.3g} "
        "voxel){}\n",
        c.chordErrorM / scaleToM, unit, c.chordErrorM / voxel, maxChordError / scaleToM, unit,
        maxChordError / voxel, c.chordErrorM > maxChordError ? "  (exceeded)" : "");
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

void printSelfIntersections(std::ostream& out, std::size_t pairs) {
    out << fmt::format("  self-intersections {} triangle pairs\n", pairs);
}

void printSign(std::ostream& out, const SignChoice& sign) {
    out << fmt::format("  sign               {}: {}\n", sign.method, sign.reason);
}

void printAutoVoxel(std::ostream& out, double voxel) {
    out << fmt::format(
        "  voxel              {:.6g} m (auto: longest extent / 200; set "
        "--voxel to choose)\n",
        voxel);
}

void printGridPlan(std::ostream& out, const GridLengths& lengths, std::size_t estimatedBytes) {
    out << fmt::format(
        "  grid               voxel {:.6g} m, band +{:.6g}/−{:.6g} m ({:.3g}/{:.3g} "
        "voxels), memory estimate {:.1f} MiB\n",
        lengths.voxel, lengths.exterior, lengths.interior, lengths.exterior / lengths.voxel,
        lengths.interior / lengths.voxel, estimatedBytes / 1048576.0);
}

void printWritten(std::ostream& out, const std::filesystem::path& output,
                  const std::string& gridName, const NarrowBandStats& stats, double seconds) {
    out << fmt::format("wrote {}: grid '{}', {} active voxels in {} leaves, {:.2f} s\n",
                       output.string(), gridName, stats.activeVoxels, stats.leaves, seconds);
}

}  // namespace sdfdem
