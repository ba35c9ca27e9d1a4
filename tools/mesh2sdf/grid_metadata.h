// What a mesh2sdf grid says about itself: the grid file contract (sdfgrid/grid_contract.h)
// filled from the run, and for STEP/IGES input how the CAD surfaces were tessellated
// (sdf_cad_* keys), so that sdfcheck --mesh can tessellate them alike and compare the grid
// with the very triangles it was made from.
//
// Example:
//   GridContract c = gridContractFor(options, imported, "pseudonormal", lengths, diagnosis);
//   writeGridContract(*grid, c);
//   if (imported.cad) writeCadMetadata(*grid, *imported.cad, options.solid);
#pragma once

#include <string>

#include <openvdb/openvdb.h>

#include "mesh/cad_import.h"
#include "mesh/mesh_diagnosis.h"
#include "mesh/mesh_import.h"
#include "sdfgrid/grid_contract.h"
#include "tools/mesh2sdf/mesh2sdf_job.h"
#include "tools/mesh2sdf/mesh2sdf_settings.h"

namespace sdfdem {

/// The contract of the grid this run makes (reads the input file for its SHA-256).
GridContract gridContractFor(const Mesh2SdfOptions& options, const ImportedMesh& imported,
                             const std::string& signMethod, const GridLengths& lengths,
                             const MeshDiagnosis& diagnosis);

/// sdf_cad_format, sdf_cad_solid, sdf_cad_linear_deflection_m, sdf_cad_angular_deflection_rad,
/// sdf_cad_chord_error_m.
void writeCadMetadata(openvdb::GridBase& grid, const CadReport& cad, const std::string& solid);

}  // namespace sdfdem
