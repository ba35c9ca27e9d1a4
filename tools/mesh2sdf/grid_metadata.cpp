#include "tools/mesh2sdf/grid_metadata.h"

#include "core/build_info.h"
#include "core/sha256.h"

namespace sdfdem {

GridContract gridContractFor(const Mesh2SdfOptions& o, const ImportedMesh& imported,
                             const std::string& signMethod, const GridLengths& lengths,
                             const MeshDiagnosis& diagnosis) {
    GridContract contract;
    contract.generator = versionLine("mesh2sdf");
    contract.source = o.input.filename().string();
    contract.sourceSha256 = sha256OfFile(o.input);
    contract.sourceUnit = imported.unit;
    contract.scaleToM = imported.scaleToM;
    contract.signMethod = signMethod;
    contract.exteriorBandM = lengths.exterior;
    contract.interiorBandM = lengths.interior;
    contract.triangles = static_cast<std::int64_t>(diagnosis.triangles);
    contract.meshClosed = diagnosis.closed();
    contract.inverted = o.invert;
    return contract;
}

void writeCadMetadata(openvdb::GridBase& grid, const CadReport& cad, const std::string& solid) {
    grid.insertMeta("sdf_cad_format", openvdb::StringMetadata(cad.format));
    grid.insertMeta("sdf_cad_solid", openvdb::StringMetadata(solid));
    grid.insertMeta("sdf_cad_linear_deflection_m", openvdb::DoubleMetadata(cad.linearDeflectionM));
    grid.insertMeta("sdf_cad_angular_deflection_rad",
                    openvdb::DoubleMetadata(cad.angularDeflectionRad));
    grid.insertMeta("sdf_cad_chord_error_m", openvdb::DoubleMetadata(cad.chordErrorM));
}

}  // namespace sdfdem
