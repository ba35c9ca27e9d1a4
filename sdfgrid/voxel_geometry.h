// Where a voxel is, and the central-difference gradient of a level set at it (where both
// neighbours along each axis hold distances: active, finite).
//
// Example:
//   Eigen::Vector3d g;
//   if (centralGradient(grid.getConstAccessor(), ijk, voxelM, g)) normal = g.normalized();
//   Eigen::Vector3d x = voxelWorld(grid, ijk);
#pragma once

#include <cmath>

#include <openvdb/openvdb.h>
#include <Eigen/Core>

namespace sdfdem {

/// World position of a voxel centre of a grid.
inline Eigen::Vector3d voxelWorld(const openvdb::GridBase& grid, const openvdb::Coord& ijk) {
    const openvdb::Vec3d w = grid.indexToWorld(ijk);
    return Eigen::Vector3d(w.x(), w.y(), w.z());
}

/// Central-difference gradient of φ at a voxel, in world units (per metre). False when a
/// neighbour is inactive (its value is a clamp, not a distance) or not finite.
template <typename Accessor>
bool centralGradient(const Accessor& acc, const openvdb::Coord& ijk, double voxel,
                     Eigen::Vector3d& gradient) {
    for (int a = 0; a < 3; ++a) {
        openvdb::Coord up = ijk, down = ijk;
        up[a] += 1;
        down[a] -= 1;
        float fu, fd;
        if (!acc.probeValue(up, fu) || !acc.probeValue(down, fd)) return false;
        if (!std::isfinite(fu) || !std::isfinite(fd)) return false;
        gradient[a] = (static_cast<double>(fu) - fd) / (2.0 * voxel);
    }
    return true;
}

}  // namespace sdfdem
