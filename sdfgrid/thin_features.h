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
// The narrowest opening is the least free-space width any ray measured, up to a search width
// (mesh2sdf records it in the grid, so that the solver knows the largest particle that passes).
//
// Example:
//   ThinFeatureOptions o;
//   o.particleDiameterM = 1e-3;
//   o.openingSearchM = 3.2e-3;
//   ThinFeatureReport r = findThinFeatures(wall, o, progress);
//   if (r.narrowestOpeningM < o.openingSearchM) ...   // an opening narrower than the search
#pragma once

#include <limits>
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

struct ThinFeatureOptions {
    double particleDiameterM = 0;  ///< 0: only features thinner than 2 voxels are flagged
    double openingSearchM = 0;     ///< free space is measured up to this width; 0: not beyond
                                   ///< what the flags need
};

struct ThinFeatureReport {
    std::vector<ThinRegion> regions;  ///< largest first
    std::size_t thinWallVoxels = 0, unresolvedGapVoxels = 0, narrowGapVoxels = 0;
    /// The narrowest free-space width measured, and where (world, metres: the midpoint of the
    /// ray across it); infinite when no opening is narrower than the search.
    double narrowestOpeningM = std::numeric_limits<double>::infinity();
    Eigen::Vector3d narrowestOpeningAt = Eigen::Vector3d::Zero();
};

ThinFeatureReport findThinFeatures(const WallGrid& wall, const ThinFeatureOptions& options,
                                   Progress& progress);

}  // namespace sdfdem
