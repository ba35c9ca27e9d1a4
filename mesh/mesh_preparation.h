// Readying an imported mesh for a signed distance, the same way wherever one is computed
// (mesh2sdf building a grid, sdfcheck checking one): diagnose it, make inconsistent face
// orientation consistent, flip an inverted mesh (negative enclosed volume), and flip on purpose
// for a mesh that bounds the cavity (--invert). Each repair is reported as a warning.
//
// Example:
//   MeshPreparation prep = prepareMesh(mesh, /*invert=*/false);
//   for (auto& w : prep.warnings) log(w);
//   bool pseudonormals = prep.diagnosis.watertight();
#pragma once

#include <string>
#include <vector>

#include "mesh/mesh_diagnosis.h"

namespace sdfdem {

struct MeshPreparation {
    MeshDiagnosis original;   ///< as imported
    MeshDiagnosis diagnosis;  ///< after the repairs: what the sign is computed on
    std::size_t reorientedFaces = 0;
    bool flippedInverted = false;
    std::vector<std::string> warnings;
};

/// @param mesh    repaired in place
/// @param invert  the mesh bounds the cavity (free space), not the solid
/// @param source  the file it came from, for messages
/// @throws InputError when no face has an area: there is no surface to take a distance to
MeshPreparation prepareMesh(TriangleMesh& mesh, bool invert, const std::string& source);

}  // namespace sdfdem
