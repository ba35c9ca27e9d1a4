#include "solver/engine/crease_planes.h"

#include <algorithm>
#include <cmath>

namespace sdfdem {

namespace {

// The grid stores exact distances rounded to float: each value is off by at most 2⁻²⁴ |φ|. A
// second difference of three of them is then off by at most 2⁻²² max|φ|, and a plane carried
// from a node to a corner two voxels away by about 2⁻²¹ max|φ|. The tolerances allow four times
// that, plus a floor far below any physical overlap (1e-7 h).
constexpr double kLinearRelative = 0x1p-20;
constexpr double kPlaneRelative = 0x1p-19;
constexpr double kFloorOfH = 1e-7;
/// Slopes of one face's plane read at different nodes differ by float rounding only,
/// ≲ 2⁻²⁴ max|φ| per voxel; distinct faces differ by h × their angle.
constexpr double kSameSlopeOfH = 1e-5;
/// A distance function has unit slope: |∇φ| = 1, i.e. h per voxel.
constexpr double kUnitSlopeOfH = 1e-4;

}  // namespace

bool nodeIsLinear(const CellBlock& v, int a, int b, int c, double h) {
    const double v0 = v[a][b][c];
    const double pairs[3][2] = {{v[a - 1][b][c], v[a + 1][b][c]},
                                {v[a][b - 1][c], v[a][b + 1][c]},
                                {v[a][b][c - 1], v[a][b][c + 1]}};
    for (const auto& p : pairs) {
        const double scale = std::max({std::abs(p[0]), std::abs(v0), std::abs(p[1])});
        if (std::abs(p[0] - 2.0 * v0 + p[1]) > kLinearRelative * scale + kFloorOfH * h)
            return false;
    }
    return true;
}

CellPlanes findCreasePlanes(const CellBlock& v, double h) {
    double maxAbs = 0.0;
    for (const auto& plane : v)
        for (const auto& row : plane)
            for (double x : row) maxAbs = std::max(maxAbs, std::abs(x));
    const double tolPlane = kPlaneRelative * maxAbs + kFloorOfH * h;

    CellPlanes out;
    // The 4³ nodes around the cell, in a fixed order, so the planes (and which one a tie picks)
    // are a function of the samples alone.
    for (int a = 1; a <= 4; ++a)
        for (int b = 1; b <= 4; ++b)
            for (int c = 1; c <= 4; ++c) {
                if (!nodeIsLinear(v, a, b, c, h)) continue;
                // Linear on each axis: the central differences are φ's exact slopes here.
                const double g[3] = {0.5 * (v[a + 1][b][c] - v[a - 1][b][c]),
                                     0.5 * (v[a][b + 1][c] - v[a][b - 1][c]),
                                     0.5 * (v[a][b][c + 1] - v[a][b][c - 1])};
                const double slope = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
                if (std::abs(slope - h) > kUnitSlopeOfH * h) continue;  // the band's flat edge
                // The plane's value at the cell's first corner, block index (2, 2, 2).
                const double c0 = v[a][b][c] + g[0] * (2 - a) + g[1] * (2 - b) + g[2] * (2 - c);
                bool seen = false;
                for (int k = 0; k < out.count && !seen; ++k) {
                    const double* p = out.plane[k];
                    seen = std::abs(p[0] - g[0]) <= kSameSlopeOfH * h &&
                           std::abs(p[1] - g[1]) <= kSameSlopeOfH * h &&
                           std::abs(p[2] - g[2]) <= kSameSlopeOfH * h &&
                           std::abs(p[3] - c0) <= tolPlane;
                }
                if (seen) continue;
                if (out.count == CellPlanes::kMax) return CellPlanes{};  // not a simple crease
                double* p = out.plane[out.count++];
                p[0] = g[0];
                p[1] = g[1];
                p[2] = g[2];
                p[3] = c0;
            }
    if (out.count == 0) return out;
    // Accepted only if the planes' minimum is the sampled φ at all eight corners.
    for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b)
            for (int c = 0; c < 2; ++c) {
                int which;
                const double m = out.minimum(a, b, c, which);
                if (std::abs(m - v[2 + a][2 + b][2 + c]) > tolPlane) return CellPlanes{};
            }
    return out;
}

}  // namespace sdfdem
