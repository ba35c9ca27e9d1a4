// The generalized winding number of a triangle mesh (Jacobson, Kavan & Sorkine-Hornung,
// "Robust inside-outside segmentation using generalized winding numbers", SIGGRAPH 2013):
//
//     w(p) = (1 / 4π) Σ_t Ω_t(p),
//
// Ω_t the signed solid angle of triangle t seen from p. w = 1 inside and 0 outside a closed
// oriented surface, and it degrades gracefully across holes and overlaps: inside is w > 1/2.
// It is the sign for open or messy meshes, where pseudonormals fail.
//
// Evaluation is hierarchical (Barill, Dickson, Schmidt, Levin & Jacobson, "Fast winding
// numbers for soups and clouds", SIGGRAPH 2018): a binary tree over the triangles; a node
// farther than β times its radius from p contributes through a second-order Taylor expansion
// of its dipole field, nearer nodes are opened, leaves are summed exactly with the solid angle
// of Van Oosterom & Strackee (IEEE TBME 30(2), 1983).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mesh/triangle_mesh.h"

namespace sdfdem {

class WindingNumber {
  public:
    /// @param mesh  any triangle soup; it must outlive this object
    /// @param beta  far-field acceptance ratio (distance / node radius); Barill et al. use 2,
    ///              which errs by up to 0.04 on the bunny; 3 keeps it below 0.02
    explicit WindingNumber(const TriangleMesh& mesh, double beta = 3.0);

    /// w(p): about 1 inside, 0 outside.
    double operator()(const Eigen::Vector3d& p) const;
    /// Σ over all triangles, no tree: the reference the hierarchy is tested against.
    double exactSum(const Eigen::Vector3d& p) const;

  private:
    struct Node {
        Eigen::Vector3d centre;              ///< area-weighted centroid of the node's triangles
        double radius = 0;                   ///< max distance from centre to a corner
        Eigen::Vector3d dipole;              ///< Σ a_t n_t (area-weighted normals)
        Eigen::Matrix3d secondMoment;        ///< Σ a_t n_t (c_t − centre)ᵀ
        std::uint32_t first = 0, count = 0;  ///< triangle range (leaves)
        std::uint32_t left = 0, right = 0;   ///< children (0: leaf)
    };
    std::uint32_t build(std::uint32_t first, std::uint32_t count);
    double solidAngle(std::uint32_t t, const Eigen::Vector3d& p) const;

    const TriangleMesh& mesh_;
    double beta_;
    std::vector<std::uint32_t> order_;  ///< triangle indices, grouped by leaf
    std::vector<Eigen::Vector3d> centroid_;
    std::vector<Eigen::Vector3d> areaNormal_;  ///< a_t n_t = (b − a) × (c − a) / 2
    std::vector<Node> nodes_;
};

}  // namespace sdfdem
