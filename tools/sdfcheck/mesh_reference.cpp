#include "tools/sdfcheck/mesh_reference.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/length_spec.h"
#include "mesh/angle_spec.h"
#include "mesh/mesh_import.h"
#include "mesh/mesh_preparation.h"

namespace sdfdem {

namespace {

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

}  // namespace

ReferenceMesh referenceMeshForGrid(const SdfCheckOptions& o, const WallGrid& wall,
                                   std::vector<std::string>& notes) {
    MeshImportOptions io;
    io.unit = !o.unit.empty() ? o.unit
                              : (wall.contract.sourceUnit.empty() ? "" : wall.contract.sourceUnit);
    bool assumedDeflection = false;
    io.cad = cadOptionsForGrid(o, wall, assumedDeflection);
    ImportedMesh imported = importMesh(o.mesh, io);
    ReferenceMesh ref;
    ref.unit = imported.unit;
    for (const auto& w : imported.warnings) notes.push_back("mesh: " + w);
    if (imported.cad) {
        const CadReport& cad = *imported.cad;
        if (assumedDeflection)
            notes.push_back(
                "the grid does not say how its CAD source was tessellated: a tenth of "
                "a voxel assumed (--deflection sets it)");
        notes.push_back(
            fmt::format("{} tessellated with deflection {:.4g} m, angular {:.3g}°: "
                        "chord error {:.4g} m ({:.3g} voxel) against the CAD "
                        "surfaces, not part of the distance error, which is against "
                        "the triangles",
                        cad.format, cad.linearDeflectionM, cad.angularDeflectionRad * 180.0 / M_PI,
                        cad.chordErrorM, cad.chordErrorM / wall.voxelM));
    }
    ref.mesh = std::move(imported.mesh);
    // The mesh as mesh2sdf saw it: the same repairs, and --invert from the contract.
    const MeshPreparation prep = prepareMesh(ref.mesh, wall.contract.inverted, o.mesh.string());
    for (const auto& w : prep.warnings) notes.push_back("mesh: " + w);
    if (wall.contract.inverted)
        notes.push_back("the grid was made with --invert; so is the reference");
    ref.winding = !prep.diagnosis.watertight();
    if (ref.winding)
        notes.push_back("the mesh is not watertight: the reference sign is the winding number");
    return ref;
}

void checkReferenceFitsGrid(const ReferenceMesh& reference, const WallGrid& wall,
                            const std::filesystem::path& meshPath) {
    const BoundingBox mb = boundingBox(reference.mesh);
    const std::string& unit = reference.unit;
    const openvdb::CoordBBox ib = wall.grid->evalActiveVoxelBoundingBox();
    const openvdb::Vec3d lo = wall.grid->indexToWorld(ib.min()),
                         hi = wall.grid->indexToWorld(ib.max());
    const double gridExtent = std::max({hi.x() - lo.x(), hi.y() - lo.y(), hi.z() - lo.z()}) -
                              wall.exteriorBandM - wall.interiorBandM;
    const double meshExtent = mb.extent().maxCoeff();
    if (meshExtent < 2.0 * wall.voxelM)
        throw InputError(fmt::format("the grid's voxel, {:.4g} m, is larger than half the part "
                                     "(--mesh {} is {:.4g} m across): the grid cannot represent "
                                     "it, so it is not compared",
                                     wall.voxelM, meshPath.string(), meshExtent),
                         "make the grid again with a finer --voxel (mesh2sdf --voxel auto takes "
                         "a 200th of the part)");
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
                                 meshPath.string(), unit, meshExtent, gridExtent,
                                 overlap ? "" : ", and they do not overlap"),
                     "give the mesh's unit with --unit" + suggestion);
}

}  // namespace sdfdem
