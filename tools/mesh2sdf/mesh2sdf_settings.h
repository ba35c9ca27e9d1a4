// What the options of a mesh2sdf run say once they are parsed and checked: all of them before
// any work is done (a run that could not write its result computes nothing), and the grid's
// lengths once the mesh's extent is known (--voxel auto, bands in voxels).
//
// Example:
//   Mesh2SdfSettings s = checkMesh2SdfOptions(options);     // UsageError for a bad flag
//   double voxel = resolveVoxel(options, box);              // box: metres
//   GridLengths lengths = resolveBands(options, voxel);
#pragma once

#include <cstddef>
#include <string>

#include "core/length_spec.h"
#include "mesh/triangle_mesh.h"
#include "tools/mesh2sdf/mesh2sdf_job.h"

namespace sdfdem {

struct Mesh2SdfSettings {
    LengthSpec deflection;            ///< STEP/IGES: the chord error allowed
    LengthSpec maxChordError;         ///< STEP/IGES: warn above this chord error
    double angularDeflectionRad = 0;  ///< STEP/IGES: BRepMesh's angular deflection
    std::size_t memoryLimit = 0;      ///< bytes
};

/// Checks every option (destinations writable and neither the input nor each other, names
/// known, lengths and sizes parsable); throws UsageError naming the flag.
Mesh2SdfSettings checkMesh2SdfOptions(const Mesh2SdfOptions& options);

/// --deflection as given, or its default, 0.1vox.
std::string deflectionText(const Mesh2SdfOptions& options);

/// The voxel size in metres: --voxel, or auto, the longest extent of `box` (metres) / 200.
double resolveVoxel(const Mesh2SdfOptions& options, const BoundingBox& box);

struct GridLengths {
    double voxel, exterior, interior;  ///< metres
};

/// The bands of --band and --interior-band for this voxel; each must be a voxel at least.
GridLengths resolveBands(const Mesh2SdfOptions& options, double voxel);

}  // namespace sdfdem
