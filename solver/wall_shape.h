// The geometry of one wall in its own frame: a signed distance φ (negative inside the wall
// material, positive in free space) and its gradient, either from a level-set grid or from an
// analytic plane (the reference the grids are tested against).
//
// Grid walls are sampled trilinearly in double precision from the eight voxel values around the
// point, and the gradient is the exact derivative of that same trilinear interpolant, so φ and
// ∇φ are consistent (the force −∂U/∂x of U = ½ k (r − φ)² is what the contact applies). The
// lookups go through a read-only NanoVDB copy of the OpenVDB grid.
//
// Example:
//   WallShape shape = WallShape::fromGrid(loadWallGrid("plate.vdb", "plate", need));
//   WallSample s;
//   if (shape.sample(pointInWallFrame, s) && s.phi < radius) { ... }
#pragma once

#include <cstdint>
#include <memory>

#include <Eigen/Core>

namespace sdfdem {

using Vec3 = Eigen::Vector3d;
struct WallGrid;

struct WallSample {
    double phi = 0.0;              ///< signed distance, m
    Vec3 gradient = Vec3::Zero();  ///< ∇φ in the wall frame (|∇φ| ≈ 1 in the band)
};

/// A copy of the 4³ voxel values around a particle's position at a neighbour-list rebuild
/// (WallShape::fillStencil), so that its lookups until the next rebuild read 256 contiguous
/// bytes that stay in cache instead of the grid's tree and leaves, which missed the cache on
/// most lookups (the grids are 60–140 MB). The values are the grid's own: a lookup through the
/// stencil gives bit for bit what one through the grid gives.
struct WallStencil {
    std::int32_t base[3] = {0, 0, 0};  ///< index of v[0][0][0]
    bool valid = false;                ///< false: look up in the grid
    float v[4][4][4];
};

class WallShape {
  public:
    static WallShape plane(const Vec3& point, const Vec3& normal);
    static WallShape fromGrid(const WallGrid& grid);

    /// φ and ∇φ at a wall-frame point. Returns false when the point is outside the grid's
    /// bounding box, where φ ≥ the exterior band (no contact is possible there).
    bool sample(const Vec3& wallPoint, WallSample& out) const;

    /// Fills `stencil` with the voxels from one below to two above the cell holding
    /// `wallPoint` on each axis: a trilinear lookup stays inside it while the point moves by
    /// less than one voxel. A plane, or a point outside the grid's box, leaves it invalid.
    void fillStencil(const Vec3& wallPoint, WallStencil& stencil) const;

    /// sample() through `stencil` when it holds the point's eight voxels, else through the
    /// grid; the same result either way.
    bool sample(const Vec3& wallPoint, const WallStencil& stencil, WallSample& out) const;

    /// True when `wallPoint` is farther than `margin` outside the grid's bounding box.
    bool farOutside(const Vec3& wallPoint, double margin) const;

    bool isPlane() const { return isPlane_; }
    double voxelSize() const { return voxel_; }
    /// How far the grid's active voxels reach out of the solid, m (0 for a plane).
    double exteriorBand() const { return exteriorBand_; }
    /// Wall-frame bounding box of the active voxels (a plane has none: ±infinity).
    const Vec3& boundsMin() const { return boundsMin_; }
    const Vec3& boundsMax() const { return boundsMax_; }

  private:
    struct Grid;
    /// φ and ∇φ of the trilinear interpolant of the cell's corner values v at fractional
    /// coordinates (x, y, z) ∈ [0, 1)³.
    void interpolate(const double (&v)[2][2][2], double x, double y, double z,
                     WallSample& out) const;
    bool isPlane_ = true;
    Vec3 planePoint_ = Vec3::Zero();
    Vec3 planeNormal_ = Vec3::UnitZ();
    double voxel_ = 0.0;
    double invVoxel_ = 0.0;
    double exteriorBand_ = 0.0;
    Vec3 origin_ = Vec3::Zero();  ///< world position of index (0,0,0)
    Vec3 boundsMin_, boundsMax_;
    std::shared_ptr<const Grid> grid_;
};

}  // namespace sdfdem
