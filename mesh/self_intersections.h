// Self-intersecting triangle pairs of a mesh, found with CGAL's Polygon Mesh Processing
// (PMP::self_intersections, exact predicates). Costly on large meshes, so mesh2sdf runs it
// only with --check-self-intersections.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace sdfdem {

struct SelfIntersectionReport {
    std::size_t pairs = 0;
    /// Up to 10 intersecting pairs (triangle indices) with a point between their centroids.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> samplePairs;
    std::vector<Eigen::Vector3d> sampleLocations;
};

SelfIntersectionReport findSelfIntersections(const TriangleMesh& mesh);

}  // namespace sdfdem
