#include "mesh/leaf_nearest.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

namespace sdfdem {

namespace {
constexpr double kNoCap = std::numeric_limits<double>::infinity();
}

LeafNearest::LeafNearest(const MeshDistance& distance, double voxelM)
    : distance_(distance),
      mesh_(distance.mesh()),
      voxel_(voxelM),
      leafHalf_(0.5 * (kLeafDim - 1) * std::sqrt(3.0) * voxelM),
      subHalf_(0.5 * (kSubDim - 1) * std::sqrt(3.0) * voxelM) {}

Eigen::Vector3d LeafNearest::blockCentre(const openvdb::Coord& origin, int dim) const {
    const double o = 0.5 * (dim - 1);
    return Eigen::Vector3d(origin.x() + o, origin.y() + o, origin.z() + o) * voxel_;
}

// Every voxel p of the leaf has |p − c| ≤ h (half-diagonal) and d(p) ≤ d₀ + h, so its nearest
// triangle t has d(c, t) ≤ d(p) + |p − c| ≤ d₀ + 2h; and only voxels with d(p) < cap need it,
// whose t has d(c, t) < cap + h. The list is sorted by the lower bound d(c, t).
void LeafNearest::beginLeaf(const openvdb::Coord& origin, double centreDistance, double cap) {
    cap_ = cap;
    leafCentre_ = blockCentre(origin, kLeafDim);
    const double radius = std::min(centreDistance + 2.0 * leafHalf_, cap + leafHalf_);
    const Eigen::Vector3d r = Eigen::Vector3d::Constant(radius);
    indices_.clear();
    distance_.trianglesInBox(leafCentre_ - r, leafCentre_ + r, indices_);
    leaf_.clear();
    for (std::uint32_t t : indices_) {
        const Eigen::Vector3d &a = mesh_.corner(t, 0), &b = mesh_.corner(t, 1),
                              &c = mesh_.corner(t, 2);
        const double dc = std::sqrt(closestPointOnTriangle(leafCentre_, a, b, c).squaredDistance);
        if (dc > radius) continue;
        const Eigen::Vector3d g = (a + b + c) / 3.0;
        const double sr = std::sqrt(
            std::max({(a - g).squaredNorm(), (b - g).squaredNorm(), (c - g).squaredNorm()}));
        Eigen::Vector3d n = (b - a).cross(c - a);
        const double length = n.norm();
        n = length > 0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
        leaf_.push_back({dc, g, sr, n, n.dot(a), t});
    }
    sortByBound(leaf_);
}

// The same argument one level down, for a sub-block with centre s: its voxels' nearest
// triangles satisfy d(s, t) ≤ min(d(s) + 2h_s, cap + h_s). The bound of each is
// max(d(c, t) − |s − c|, |s − g_t| − r_t) ≤ d(s, t), taken from the leaf list without an exact
// distance; the sub-block list is sorted by it.
void LeafNearest::beginSubBlock(const openvdb::Coord& subOrigin, std::uint32_t seed) {
    subCentre_ = blockCentre(subOrigin, kSubDim);
    const double offset = (subCentre_ - leafCentre_).norm();
    const double limit =
        std::min(scan(leaf_, subCentre_, leafCentre_, seed, kNoCap).distance + 2.0 * subHalf_,
                 cap_ + subHalf_);
    sub_.clear();
    for (const Candidate& t : leaf_) {
        if (t.bound - offset > limit) break;
        const double bound =
            std::max(t.bound - offset, (subCentre_ - t.sphere).norm() - t.sphereRadius);
        if (bound > limit) continue;
        Candidate u = t;
        u.bound = bound;
        sub_.push_back(u);
    }
    sortByBound(sub_);
}

MeshNearest LeafNearest::nearest(const Eigen::Vector3d& p, std::uint32_t seed) const {
    return scan(sub_, p, subCentre_, seed, cap_);
}

void LeafNearest::sortByBound(std::vector<Candidate>& list) {
    std::sort(list.begin(), list.end(), [](const Candidate& x, const Candidate& y) {
        return x.bound < y.bound || (x.bound == y.bound && x.index < y.index);
    });
}

// With a cap, the scan stops once no triangle can be nearer than the cap; a result below the
// cap is exact, since every break test then compared with the true best.
MeshNearest LeafNearest::scan(const std::vector<Candidate>& list, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& centre, std::uint32_t seed, double cap) const {
    const TriangleClosestPoint first = closestPointOnTriangle(
        p, mesh_.corner(seed, 0), mesh_.corner(seed, 1), mesh_.corner(seed, 2));
    MeshNearest best{seed, first.point, std::sqrt(first.squaredDistance), first.feature};
    double best2 = first.squaredDistance;
    const double offset = (p - centre).norm();
    for (const Candidate& t : list) {
        // d(p, t) ≥ d(centre, t) − |p − centre| ≥ bound − offset, and bounds ascend.
        if (t.bound - offset >= std::min(best.distance, cap)) break;
        if (std::abs(t.normal.dot(p) - t.planeOffset) >= best.distance) continue;
        if ((p - t.sphere).norm() - t.sphereRadius >= best.distance) continue;
        if (t.index == best.triangle) continue;
        const TriangleClosestPoint c = closestPointOnTriangle(
            p, mesh_.corner(t.index, 0), mesh_.corner(t.index, 1), mesh_.corner(t.index, 2));
        if (c.squaredDistance < best2) {
            best2 = c.squaredDistance;
            best = {t.index, c.point, std::sqrt(c.squaredDistance), c.feature};
        }
    }
    return best;
}

}  // namespace sdfdem
