// Tessellating B-rep bodies into one welded TriangleMesh under a stated chord error.
// Internal to the mesh library (cad_import.cpp); only compiled when the build has OpenCASCADE.
//
// BRepMesh_IncrementalMesh meshes every face with the linear deflection (absolute: the largest
// distance allowed between a triangle and its surface, and between a segment and its edge) and
// the angular deflection, sequentially so that the triangles never depend on scheduling. The
// faces are then welded through the B-rep's topology, not by coordinates: the nodes of a shared
// edge's discretization (Poly_PolygonOnTriangulation on each face) become one vertex per
// position along the edge, and a B-rep vertex one mesh vertex, so a closed shell gives a closed
// mesh and a seam closes a cylinder. Triangles collapsed onto a degenerate edge (a pole, an
// apex) are dropped.
//
// The chord error achieved: the largest deviation of a curved face's triangles from its surface,
// BRepMesh's own measure (Poly_Triangulation::Deflection: along the normal, at triangle centres
// and link midpoints) or the distance to the surface point of the same (u, v) sampled at seven
// points of every triangle, whichever is larger; and the largest distance between a curved edge
// and its polygon at every segment's middle. Planar faces and straight edges are exact. A
// sampled measure, not a proof: the tests hold it against exact distances of curved solids.
//
// Example:
//   CadTessellation t = tessellateBodies({solid}, 0.005, 0.5, 1e-3);   // mm in, metres out
#pragma once

#include <cstddef>
#include <vector>

#include <TopoDS_Shape.hxx>

#include "mesh/triangle_mesh.h"

namespace sdfdem {

struct CadTessellation {
    TriangleMesh mesh;        ///< coordinates × scale
    double chordError = 0.0;  ///< achieved, in the bodies' units
    std::size_t faces = 0;
    std::size_t failedFaces = 0;         ///< faces BRepMesh left without triangles
    std::size_t collapsedTriangles = 0;  ///< dropped: two corners on one vertex
};

/// @param linearDeflection  in the bodies' units, > 0
/// @param angularDeflection radians, > 0
/// @param scale             applied to every coordinate of the result (e.g. mm → m)
CadTessellation tessellateBodies(const std::vector<TopoDS_Shape>& bodies, double linearDeflection,
                                 double angularDeflection, double scale);

}  // namespace sdfdem
