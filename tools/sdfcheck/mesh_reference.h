// The mesh sdfcheck --mesh compares a grid with, made as mesh2sdf made it for that grid: read in
// the grid's source unit, a STEP/IGES part tessellated as the grid's sdf_cad_* metadata say
// (the same deflection gives the same triangles, which the grid's distances are exact for),
// repaired the same way (prepareMesh), inverted when the grid was (--invert), and signed by the
// winding number when it is not watertight. And the check that mesh and grid are of one part in
// one unit, which names the --unit that would fit when they are not.
//
// Example:
//   std::vector<std::string> notes;
//   ReferenceMesh ref = referenceMeshForGrid(options, wall, notes);
//   checkReferenceFitsGrid(ref, wall, options.mesh);
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "mesh/triangle_mesh.h"
#include "sdfgrid/grid_validation.h"
#include "tools/sdfcheck/sdfcheck_job.h"

namespace sdfdem {

struct ReferenceMesh {
    TriangleMesh mesh;     ///< metres, repaired as mesh2sdf repaired it
    std::string unit;      ///< the unit it was read in
    bool winding = false;  ///< not watertight: the reference sign is the winding number
};

/// Reads options.mesh; what was assumed, repaired or measured (the chord error) is added to
/// `notes`. Throws as importMesh does.
ReferenceMesh referenceMeshForGrid(const SdfCheckOptions& options, const WallGrid& wall,
                                   std::vector<std::string>& notes);

/// Throws UsageError when the mesh is not about the size of the grid's surface or misses it:
/// read in the wrong unit (by 10, 1000 or 25.4), or another part.
void checkReferenceFitsGrid(const ReferenceMesh& reference, const WallGrid& wall,
                            const std::filesystem::path& meshPath);

}  // namespace sdfdem
