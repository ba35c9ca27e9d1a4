// Thin solid walls and narrow gaps of a wall grid, found and located.
//
// From every voxel of the surface layer (0 < s·φ < h, s the side it is on) a ray leaves the
// wall along s∇φ/|∇φ| through its own material and is marched by sphere tracing — each step
// the sampled s·φ, a lower bound of the distance to any surface (the band's clamp beyond it), so
// no surface is stepped over — until it crosses a surface that faces it (s∇φ·direction < −0.7:
// walls facing each other, not a corner). The crossing's distance plus s·φ at the start is the
// feature's width, found whatever the band; the ray's midpoint locates it. A sheet thinner than
// a voxel holds no voxel of its own: it shows as two neighbours of the same sign, nearer to each
// other's surface than a voxel (s φ(x) + s φ(x+e) < h), with opposite gradients.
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
    std::string kind;  ///< "thin wall", "unresolved gap", "narrow gap"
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
