// Nearest-triangle queries on a mesh through CGAL's AABB tree.
//
// CGAL does the geometric search; the exact point–triangle distance of
// point_triangle_distance.h decides the value and the closest feature, so that every caller
// gets the same answer whichever search found the triangle. Queries are thread-safe.
//
// Example:
//   MeshDistance distance(mesh);
//   MeshNearest n = distance.nearest(p);                 // from scratch
//   MeshNearest m = distance.nearest(q, n.triangle);     // seeded with a neighbour's answer
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "mesh/point_triangle_distance.h"
#include "mesh/triangle_mesh.h"

namespace sdfdem {

struct MeshNearest {
    std::uint32_t triangle = 0;
    Eigen::Vector3d point;  ///< closest point on the mesh
    double distance = 0.0;  ///< unsigned, metres
    TriangleFeature feature = TriangleFeature::Face;
};

class MeshDistance {
  public:
    /// Builds the AABB tree; `mesh` must outlive this object.
    explicit MeshDistance(const TriangleMesh& mesh);
    ~MeshDistance();
    MeshDistance(const MeshDistance&) = delete;
    MeshDistance& operator=(const MeshDistance&) = delete;

    /// The nearest triangle of the whole mesh.
    MeshNearest nearest(const Eigen::Vector3d& p) const;
    /// The same, with the search seeded by a triangle known to be near (a neighbour's answer),
    /// which prunes most of the tree at once.
    MeshNearest nearest(const Eigen::Vector3d& p, std::uint32_t hintTriangle) const;

    /// Appends the indices of the triangles whose bounding boxes overlap the box.
    void trianglesInBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                        std::vector<std::uint32_t>& out) const;

    const TriangleMesh& mesh() const { return mesh_; }
    /// Bytes the tree holds, for memory estimates.
    static std::size_t bytesPerTriangle();

  private:
    MeshNearest exact(const Eigen::Vector3d& p, std::uint32_t triangle) const;

    struct Tree;
    const TriangleMesh& mesh_;
    std::unique_ptr<Tree> tree_;
};

}  // namespace sdfdem
