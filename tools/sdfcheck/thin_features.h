// Thin solid walls and narrow gaps of a wall grid, found and located.
//
// Both are ridges of |φ| between two opposite surfaces: along a grid axis e, a voxel x where
// s·φ (s the sign of φ(x)) has a local maximum and the gradients one voxel either side point
// against each other (∇φ(x−e)·∇φ(x+e) < −0.7: walls facing each other, not a corner). With
// the slope c = |∂φ/∂e| of the two flanks, the ridge of a tent-shaped profile peaks at
// P = s(φ(x−e) + φ(x+e))/2 + c h, so the feature is 2P thick. A sheet thinner than a voxel can
// hold no voxel of its own: it shows as two neighbours of the same sign, nearer to each other's
// surface than a voxel (s φ(x) + s φ(x+e) < h) with opposite gradients.
//
// Solid (φ < 0) thinner than 2 voxels is a thin wall: the grid cannot resolve it. Free space
// (φ > 0) thinner than 2 voxels is an unresolved gap; thinner than the particle diameter a
// narrow gap (particles cannot pass). Flagged voxels are grouped into 26-connected regions.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/progress.h"
#include "sdfgrid/grid_validation.h"

namespace sdfdem {

struct ThinRegion {
    std::string kind;          ///< "thin wall", "unresolved gap", "narrow gap"
    std::size_t voxels = 0;
    double minWidthM = 0;      ///< thinnest estimate in the region
    Eigen::Vector3d centroid;  ///< world, metres
    Eigen::Vector3d lo, hi;    ///< world bounding box of the flagged voxels
};

struct ThinFeatureReport {
    std::vector<ThinRegion> regions;  ///< largest first
    std::size_t thinWallVoxels = 0, unresolvedGapVoxels = 0, narrowGapVoxels = 0;
};

/// @param particleDiameterM  0: only features thinner than 2 voxels are sought
ThinFeatureReport findThinFeatures(const WallGrid& wall, double particleDiameterM,
                                   Progress& progress);

}  // namespace sdfdem
