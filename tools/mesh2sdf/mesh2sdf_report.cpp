#include "tools/mesh2sdf/mesh2sdf_report.h"

namespace sdfdem {

using nlohmann::json;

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

}  // namespace

json selfIntersectionsJson(const SelfIntersectionReport& si) {
    json samples = json::array();
    for (std::size_t i = 0; i < si.samplePairs.size(); ++i) {
        const auto& at = si.sampleLocations[i];
        samples.push_back({{"triangles", {si.samplePairs[i].first, si.samplePairs[i].second}},
                           {"near_m", {at.x(), at.y(), at.z()}}});
    }
    return {{"pairs", si.pairs}, {"samples", samples}};
}

json mesh2sdfReport(const Mesh2SdfOptions& o, const ImportedMesh& imported,
                    const GridContract& contract, bool flippedInverted,
                    const json& selfIntersections, const SignChoice& sign,
                    const std::string& gridName, double maxChordErrorM,
                    const Mesh2SdfResult& result) {
    return {{"generator", contract.generator},
            {"input",
             {{"file", o.input.string()},
              {"format", imported.format},
              {"unit", imported.unit},
              {"scale_to_m", imported.scaleToM},
              {"meshes", imported.meshNames},
              {"mesh", o.meshName},
              {"sha256", contract.sourceSha256}}},
            {"cad",
             imported.cad ? cadJson(*imported.cad, result.voxelM, maxChordErrorM) : json(nullptr)},
            {"diagnosis", diagnosisJson(result.diagnosis, imported.scaleToM)},
            {"self_intersections", selfIntersections},
            {"inverted_normals_fixed", flippedInverted},
            {"invert", o.invert},
            {"sign", {{"method", sign.method}, {"reason", sign.reason}}},
            {"grid",
             {{"file", o.output.string()},
              {"name", gridName},
              {"voxel_m", result.voxelM},
              {"exterior_band_m", result.exteriorBandM},
              {"interior_band_m", result.interiorBandM},
              {"active_voxels", result.stats.activeVoxels},
              {"leaves", result.stats.leaves},
              {"search", o.search},
              {"estimated_bytes", result.estimatedBytes}}},
            {"seconds",
             {{"total", result.seconds},
              {"topology", result.stats.topologySeconds},
              {"distances", result.stats.distanceSeconds}}},
            {"warnings", result.warnings}};
}

}  // namespace sdfdem
