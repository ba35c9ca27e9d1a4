// Exact nearest triangles for the voxels of one OpenVDB leaf (8³ voxels), fast: the
// candidate-list search that mesh2sdf's narrow band and sdfcheck's mesh comparison share.
//
// For a leaf with centre c and half-diagonal h, every voxel p with d(p) < cap has its nearest
// triangle t within d(c, t) < min(d₀ + 2h, cap + h) (d₀ ≥ d(c), any upper bound). Those are
// gathered once per leaf through CGAL's AABB tree, narrowed the same way for each 4³ sub-block,
// and every voxel scans its sub-block's list sorted by a lower bound of the distance,
// starting from a seed triangle, until no remaining triangle can be nearer. The exact
// point–triangle distance decides.
//
// Example:
//   LeafNearest search(distance, voxel);
//   search.beginLeaf(origin, d0, cap);
//   search.beginSubBlock(origin.offsetBy(0, 0, 4), seed);
//   MeshNearest n = search.nearest(p, seed);   // n.distance >= cap: "farther than the cap"
#pragma once

#include <cstdint>
#include <vector>

#include <openvdb/openvdb.h>

#include "mesh/mesh_distance.h"

namespace sdfdem {

class LeafNearest {
  public:
    static constexpr int kLeafDim = 8;
    static constexpr int kSubDim = 4;

    /// @param distance  the mesh's search tree; it must outlive this object
    /// @param voxelM    voxel size: voxel (i, j, k) is centred at (i, j, k) × voxelM
    LeafNearest(const MeshDistance& distance, double voxelM);

    /// Gathers the candidates of the leaf at `origin` for voxels nearer than `cap`.
    /// @param centreDistance  an upper bound of the leaf centre's distance to the mesh
    void beginLeaf(const openvdb::Coord& origin, double centreDistance, double cap);
    /// Narrows the leaf's list to the sub-block (kSubDim³ voxels) at `subOrigin`.
    void beginSubBlock(const openvdb::Coord& subOrigin, std::uint32_t seed);
    /// The nearest triangle of voxel centre p in the current sub-block, exact when its
    /// distance is below the cap; a distance at or beyond the cap only says "farther".
    MeshNearest nearest(const Eigen::Vector3d& p, std::uint32_t seed) const;

    Eigen::Vector3d voxelCentre(const openvdb::Coord& ijk) const {
        return Eigen::Vector3d(ijk.x(), ijk.y(), ijk.z()) * voxel_;
    }

  private:
    struct Candidate {
        double bound;            // a lower bound of the distance from the list's centre
        Eigen::Vector3d sphere;  // bounding sphere: centroid and max corner distance
        double sphereRadius;
        Eigen::Vector3d normal;  // unit normal and plane offset: |n·p − n·a| ≤ d(p, t)
        double planeOffset;
        std::uint32_t index;
    };
    MeshNearest scan(const std::vector<Candidate>& list, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& centre, std::uint32_t seed, double cap) const;
    static void sortByBound(std::vector<Candidate>& list);
    Eigen::Vector3d blockCentre(const openvdb::Coord& origin, int dim) const;

    const MeshDistance& distance_;
    const TriangleMesh& mesh_;
    const double voxel_, leafHalf_, subHalf_;
    double cap_ = 0.0;
    Eigen::Vector3d leafCentre_, subCentre_;
    std::vector<std::uint32_t> indices_;
    std::vector<Candidate> leaf_, sub_;
};

}  // namespace sdfdem
