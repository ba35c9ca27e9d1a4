// The geometry of one wall in its own frame: a signed distance φ (negative inside the wall
// material, positive in free space) and its gradient, either from a level-set grid or from an
// analytic plane (the reference the grids are tested against).
//
// Grid walls are sampled per voxel cell, in double precision, from the grid's values (through
// a read-only NanoVDB copy of the OpenVDB grid):
//  - in general trilinearly from the cell's eight corners, with the gradient the exact
//    derivative of that same interpolant, so φ and ∇φ are consistent (the force −∂U/∂x of
//    U = ½ k (r − φ)² is what the contact applies);
//  - at a concave crease between planar faces (a die's floor meeting its side), where the
//    samples are of min(distance to each face) and a trilinear interpolant would fall short of
//    the true distance by up to h/4 on an edge and 3h/8 at a corner (a phantom overlap of
//    15 % of r in the lattice benchmark), as the minimum of the faces' planes found in the
//    cell's neighbourhood, which is exact there (crease_planes.h). The cell's interpolant is a
//    pure function of the cell, cached per wall contact in a WallCell.
//
// Example:
//   WallShape shape = WallShape::fromGrid(loadWallGrid("plate.vdb", "plate", need));
//   // or, on MPI ranks, one copy of the grid per machine:
//   WallShape shared = WallShape::fromPackedGrid(ranks.oneCopyPerMachine(
//       [&] { return packWallGrid(loadWallGrid("plate.vdb", "plate", need)); }));
//   WallSample s;
//   if (shape.sample(pointInWallFrame, s) && s.phi < radius) { ... }
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "solver/engine/crease_planes.h"
#include "solver/engine/rank_group.h"
#include "solver/engine/vec3.h"

namespace sdfdem {

struct WallGrid;

struct WallSample {
    double phi = 0.0;              ///< signed distance, m
    Vec3 gradient = Vec3::Zero();  ///< ∇φ in the wall frame (|∇φ| ≈ 1 in the band)
};

/// One voxel cell's interpolant, kept by a wall contact between lookups: its eight corner
/// values and, at a concave crease, the faces' planes (crease_planes.h). While the contact's
/// particle stays in the cell, lookups read these ~220 contiguous bytes instead of the grid's
/// tree and leaves, which missed the cache on most lookups (the grids are 60–140 MB). It is a
/// pure function of the cell, so a lookup through it gives bit for bit what one without gives.
struct WallCell {
    std::int32_t ijk[3] = {0, 0, 0};  ///< index of the cell's first corner
    bool valid = false;               ///< false: not loaded yet
    double v[2][2][2] = {};           ///< corner values, m
    CellPlanes planes;                ///< count 0: trilinear alone
};

/// A grid's narrowest opening (sdfgrid/grid_contract.h, GridOpening), in the wall's frame.
struct WallOpening {
    double searchM = 0.0;  ///< free space was measured up to this width
    double widthM = 0.0;   ///< the narrowest; equal to searchM when none is narrower
    Vec3 at = Vec3::Zero();
    bool found() const { return widthM < searchM; }
};

/// A grid wall as bytes one copy of which the ranks of a machine can share: its read-only
/// NanoVDB grid, and the facts of it WallShape needs. Throws UsageError when its voxels are not
/// axis-aligned.
MachineCopy packWallGrid(const WallGrid& grid);

class WallShape {
  public:
    static WallShape plane(const Vec3& point, const Vec3& normal);
    static WallShape fromGrid(const WallGrid& grid);
    /// The shape of a grid packWallGrid made, in this process or shared by the ranks of a
    /// machine (RankGroup::oneCopyPerMachine).
    static WallShape fromPackedGrid(MachineCopy grid);

    /// φ and ∇φ at a wall-frame point. Returns false when the point is outside the grid's
    /// bounding box, where φ ≥ the exterior band (no contact is possible there).
    bool sample(const Vec3& wallPoint, WallSample& out) const;

    /// sample() through `cell`, which is loaded when it does not hold the point's cell; the
    /// same result either way. A plane leaves it alone.
    bool sample(const Vec3& wallPoint, WallCell& cell, WallSample& out) const;

    /// True when sample() would certainly give φ ≥ `distance` at `wallPoint` (or false, the
    /// point being outside the box), judged from the 8 corners of its cell: for the many
    /// particles far from a wall, a cheaper test than loading the cell. False for a plane.
    bool surelyBeyond(const Vec3& wallPoint, double distance) const;

    /// True when `wallPoint` is farther than `margin` outside the grid's bounding box.
    bool farOutside(const Vec3& wallPoint, double margin) const;

    bool isPlane() const { return isPlane_; }
    double voxelSize() const { return voxel_; }
    /// How far the grid's active voxels reach out of the solid, m (0 for a plane).
    double exteriorBand() const { return exteriorBand_; }
    /// Wall-frame bounding box of the active voxels (a plane has none: ±infinity).
    const Vec3& boundsMin() const { return boundsMin_; }
    const Vec3& boundsMax() const { return boundsMax_; }
    /// The narrowest opening mesh2sdf recorded in the grid; none for a plane, a grid of
    /// another tool or of an older mesh2sdf.
    const std::optional<WallOpening>& opening() const { return opening_; }

  private:
    struct Grid;
    /// The interpolant of the cell whose first corner is ijk.
    void loadCell(const std::int32_t (&ijk)[3], WallCell& cell) const;
    /// φ and ∇φ in `cell` at fractional coordinates (x, y, z) ∈ [0, 1)³: the trilinear
    /// interpolant of the corners, or where the cell has crease planes and their minimum is
    /// larger, that minimum.
    void interpolate(const WallCell& cell, double x, double y, double z, WallSample& out) const;
    bool isPlane_ = true;
    Vec3 planePoint_ = Vec3::Zero();
    Vec3 planeNormal_ = Vec3::UnitZ();
    double voxel_ = 0.0;
    double invVoxel_ = 0.0;
    double exteriorBand_ = 0.0;
    Vec3 origin_ = Vec3::Zero();  ///< world position of index (0,0,0)
    Vec3 boundsMin_, boundsMax_;
    std::shared_ptr<const Grid> grid_;
    std::optional<WallOpening> opening_;
};

}  // namespace sdfdem
