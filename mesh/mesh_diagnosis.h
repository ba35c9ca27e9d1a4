// What is wrong with a mesh, before a distance field is built from it.
//
// The diagnosis decides how the sign of the distance can be computed: angle-weighted
// pseudonormals need a closed, manifold, consistently oriented mesh without degenerate faces;
// anything else needs the generalized winding number. It also finds an inverted mesh (its
// enclosed volume is negative: every normal points inwards).
//
// Example:
//   MeshDiagnosis d = diagnoseMesh(mesh);
//   if (d.signedVolume < 0) flipOrientation(mesh);
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace sdfdem {

struct MeshEdgeSample {
    std::uint32_t a, b;      ///< vertex indices
    Eigen::Vector3d pa, pb;  ///< their coordinates (metres)
    int faces;               ///< how many faces share the edge
};

struct MeshDiagnosis {
    std::size_t triangles = 0;
    std::size_t vertices = 0;
    BoundingBox bbox;                             ///< metres
    std::size_t edges = 0;                        ///< distinct undirected edges
    std::size_t boundaryEdges = 0;                ///< used by one face: holes
    std::size_t nonManifoldEdges = 0;             ///< used by three or more faces
    std::size_t inconsistentEdges = 0;            ///< two faces traverse it in the same direction
    std::size_t degenerateFaces = 0;              ///< zero area (repeated or collinear corners)
    std::size_t duplicateFaces = 0;               ///< same three vertices as an earlier face
    double signedVolume = 0.0;                    ///< m³, positive when normals point outwards
    double surfaceArea = 0.0;                     ///< m²
    std::vector<MeshEdgeSample> boundarySamples;  ///< up to 10, for messages
    std::vector<MeshEdgeSample> nonManifoldSamples;  ///< up to 10
    std::vector<std::uint32_t> degenerateSamples;    ///< face indices, up to 10

    bool closed() const { return boundaryEdges == 0 && nonManifoldEdges == 0; }
    bool consistentlyOriented() const { return inconsistentEdges == 0 && nonManifoldEdges == 0; }
    /// Closed, consistently oriented, no degenerate faces: pseudonormals give the exact sign.
    bool watertight() const { return closed() && consistentlyOriented() && degenerateFaces == 0; }
};

/// @param mesh  any triangle soup with welded vertices
MeshDiagnosis diagnoseMesh(const TriangleMesh& mesh);

}  // namespace sdfdem
