// A grid against the exact signed distance of its mesh: every active voxel (or a seeded
// sample) gets the exact distance — CGAL's AABB tree and the exact point–triangle distance,
// through the same leaf candidate search mesh2sdf uses (leaf_nearest.h), falling back to a
// seeded tree query beyond the band — and the exact sign (pseudonormals for a watertight mesh,
// the generalized winding number otherwise). Reported: the error statistics overall and by
// distance band, sign errors, the angle between ∇φ and the exact closest-point direction, and
// the worst voxels.
#pragma once

#include <cstdint>
#include <vector>

#include "core/progress.h"
#include "mesh/triangle_mesh.h"
#include "sdfgrid/grid_validation.h"
#include "tools/sdfcheck/check_item.h"

namespace sdfdem {

struct MeshComparisonOptions {
    std::size_t sample = 0;  ///< 0: every active voxel
    std::uint64_t seed = 1;
    double toleranceM = 0;   ///< |error| above this counts as a distance error
    double signIgnoreM = 0;  ///< sign errors are ignored where |d| is below this
    std::size_t worst = 10;
    bool windingSign = false;  ///< the mesh is not watertight
    bool keepErrors = false;   ///< keep every voxel's error (for slice overlays)
};

struct ErrorStats {
    std::size_t voxels = 0;
    double max = 0, mean = 0, rms = 0, p99 = 0;  ///< |error|, metres
};

struct MeshComparison {
    std::size_t compared = 0;
    std::size_t skippedNonFinite = 0;
    std::size_t signErrors = 0;
    std::size_t distanceErrors = 0;  ///< right sign, |error| above tolerance
    ErrorStats overall;
    std::vector<ErrorStats> byBand;  ///< |d| in [k, k+1) voxels
    ErrorStats angleDegrees;         ///< ∇φ against the exact direction, where defined
    std::vector<VoxelFinding> worst, signErrorAt, distanceErrorAt;
    /// With keepErrors, per compared voxel: index and error (value − exact), metres.
    std::vector<std::pair<openvdb::Coord, float>> errors;
};

MeshComparison compareWithMesh(const WallGrid& wall, const TriangleMesh& mesh,
                               const MeshComparisonOptions& options, Progress& progress);

}  // namespace sdfdem
