// Making a mesh's face orientation consistent, with CGAL's Polygon Mesh Processing:
// PMP::orient_polygon_soup makes neighbouring faces agree, and for closed meshes
// PMP::orient_to_bound_a_volume then turns each shell so that the mesh bounds a volume
// (outer shells outward, the shells of enclosed cavities inward). Coordinates never change.
#pragma once

#include <cstddef>

#include "mesh/triangle_mesh.h"

namespace sdfdem {

/// @param mesh    reoriented in place
/// @param closed  true when every edge has exactly two faces (MeshDiagnosis::closed())
/// @return how many faces were flipped
std::size_t repairOrientation(TriangleMesh& mesh, bool closed);

}  // namespace sdfdem
