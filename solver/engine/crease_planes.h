// The planar faces that explain a voxel cell's samples at a concave crease of a wall grid.
//
// Near a concave crease (the inner edge where a die's floor meets its side, or a corner where
// three faces meet) the exact signed distance in free space is the minimum of the distances to
// the faces' planes, φ = min_k (n_k·x + d_k). That is not linear across the crease, and a
// trilinear interpolant of its samples lies below it (interpolating a concave function): by up
// to h/4 mid-cell on a 90° edge and 3h/8 at a corner of three faces, h the voxel. A sphere
// resting in the crease then feels an overlap that is not there.
//
// The planes can be read off the grid itself. A node whose value is linear along each axis
// over its two neighbours (second differences zero to the float rounding of the stored values)
// lies on one face's side with its whole stencil, and its central-difference gradient and value
// give that face's plane exactly. Collecting the distinct planes of such nodes in the 4³ nodes
// around a cell, their minimum is accepted as the cell's interpolant only when it reproduces all
// eight corner values: then φ is that concave piecewise-linear function inside the cell, which
// for planar faces is the true distance. Anything else (curved faces, whose nodes are not
// linear; a convex edge, where the extended planes undercut the corners; the band's clamped
// edge; more than kMax faces) finds no planes or fails the check, and the cell keeps its
// trilinear interpolant.
//
// Example:
//   double block[6][6][6];   // samples at cell − 2 … cell + 3 on each axis
//   const CellPlanes planes = findCreasePlanes(block, h);
//   int which;
//   if (planes.count > 0) phi = planes.minimum(ux, uy, uz, which);  // u ∈ [0, 1]³ in the cell
#pragma once

namespace sdfdem {

/// Grid samples around a cell, block[a][b][c] at index cell + (a, b, c) − 2: the cell's own
/// corners are block[2..3][2..3][2..3].
using CellBlock = double[6][6][6];

struct CellPlanes {
    static constexpr int kMax = 4;
    int count = 0;  ///< 0: no planes explain the cell
    /// φ_k(u) = plane[k][3] + Σ_a plane[k][a] u_a, u the position in the cell in voxels
    /// (0 … 1 on each axis from the cell's first corner); the slopes are in m per voxel.
    double plane[kMax][4] = {};

    /// min_k φ_k(u), and in `which` the plane that gives it (the first, on a tie).
    double minimum(double ux, double uy, double uz, int& which) const {
        double best = plane[0][3] + plane[0][0] * ux + plane[0][1] * uy + plane[0][2] * uz;
        which = 0;
        for (int k = 1; k < count; ++k) {
            const double phi = plane[k][3] + plane[k][0] * ux + plane[k][1] * uy + plane[k][2] * uz;
            if (phi < best) {
                best = phi;
                which = k;
            }
        }
        return best;
    }
};

/// True when the samples at block[a][b][c] and its six axis neighbours are linear along each
/// axis (1 ≤ a, b, c ≤ 4), to the rounding of float-stored values.
/// @param h  the voxel size, m
bool nodeIsLinear(const CellBlock& block, int a, int b, int c, double h);

/// The planes whose minimum reproduces the cell's eight corner samples, from the linear nodes
/// among block[1..4]³ with unit-slope gradients; count 0 when there are none, more than kMax,
/// or their minimum misses a corner.
/// @param block  samples around the cell (CellBlock), m
/// @param h      the voxel size, m
CellPlanes findCreasePlanes(const CellBlock& block, double h);

}  // namespace sdfdem
