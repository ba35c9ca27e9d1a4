#include "mesh/mesh_preparation.h"

#include <fmt/format.h>

#include "core/error.h"
#include "mesh/orientation_repair.h"

namespace sdfdem {

MeshPreparation prepareMesh(TriangleMesh& mesh, bool invert, const std::string& source) {
    MeshPreparation p;
    p.original = diagnoseMesh(mesh);
    MeshDiagnosis& d = p.diagnosis;
    d = p.original;
    if (!(d.surfaceArea > 0.0))
        throw InputError(fmt::format("'{}' has no surface: each of its {} faces has zero area "
                                     "(repeated or collinear corners)",
                                     source, d.triangles),
                         "export the part again; check the exporter's units and precision");
    if (d.boundaryEdges > 0) {
        std::string where;
        for (std::size_t i = 0; i < d.boundarySamples.size() && i < 3; ++i) {
            const auto& e = d.boundarySamples[i];
            where +=
                fmt::format("{}({:.6g}, {:.6g}, {:.6g})–({:.6g}, {:.6g}, {:.6g}) m", i ? ", " : "",
                            e.pa.x(), e.pa.y(), e.pa.z(), e.pb.x(), e.pb.y(), e.pb.z());
        }
        p.warnings.push_back(fmt::format(
            "the mesh is open: {} boundary edges, e.g. {}; the sign comes from the winding number "
            "and is uncertain within a few voxels of the holes",
            d.boundaryEdges, where));
    }
    if (d.nonManifoldEdges > 0)
        p.warnings.push_back(fmt::format("{} non-manifold edges (shared by three or more faces)",
                                         d.nonManifoldEdges));
    if (d.inconsistentEdges > 0) {
        p.reorientedFaces = repairOrientation(mesh, d.closed());
        p.warnings.push_back(
            fmt::format("inconsistent face orientation on {} edges: {} faces reoriented",
                        d.inconsistentEdges, p.reorientedFaces));
        d = diagnoseMesh(mesh);
    }
    if (d.signedVolume < 0) {
        flipOrientation(mesh);
        p.flippedInverted = true;
        p.warnings.push_back(
            fmt::format("the enclosed volume is negative ({:.6g} m³): the normals "
                        "point inwards; the mesh was flipped",
                        d.signedVolume));
        d = diagnoseMesh(mesh);
    }
    if (invert) {
        flipOrientation(mesh);  // the solid is what lies outside the given surface
        d = diagnoseMesh(mesh);
    }
    return p;
}

}  // namespace sdfdem
