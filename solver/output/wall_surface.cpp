#include "solver/output/wall_surface.h"

#include <cmath>

#include <openvdb/tools/VolumeToMesh.h>

#include "core/error.h"

namespace sdfdem {

namespace {

// volumeToMesh winds its polygons by the sign of the voxel values, not by the grid class, so
// for our sign convention (negative in the wall) its right-hand normals point towards
// negative φ, into the wall. Reversing every polygon turns them towards free space; the
// sphere and cavity tests in tests/solver_io_test.cpp pin this down.
constexpr bool kReverseWinding = true;

void addTriangle(WallSurface& s, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (kReverseWinding) std::swap(b, c);
    s.triangles.insert(s.triangles.end(), {a, b, c});
}

}  // namespace

WallSurface extractWallSurface(const openvdb::FloatGrid& grid, double adaptivity) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> triangles;
    std::vector<openvdb::Vec4I> quads;
    // relaxDisorientedTriangles (true) smooths the flipped triangles adaptivity can make.
    openvdb::tools::volumeToMesh(grid, points, triangles, quads, /*isovalue=*/0.0, adaptivity,
                                 /*relaxDisorientedTriangles=*/true);

    WallSurface s;
    s.vertices.reserve(points.size() * 3);
    for (const openvdb::Vec3s& p : points) s.vertices.insert(s.vertices.end(), {p[0], p[1], p[2]});
    s.triangles.reserve((triangles.size() + 2 * quads.size()) * 3);
    for (const openvdb::Vec3I& t : triangles) addTriangle(s, t[0], t[1], t[2]);
    for (const openvdb::Vec4I& q : quads) {
        // The shorter diagonal makes the better-shaped pair; both keep the quad's winding.
        const float d02 = (points[q[0]] - points[q[2]]).lengthSqr();
        const float d13 = (points[q[1]] - points[q[3]]).lengthSqr();
        if (d02 <= d13) {
            addTriangle(s, q[0], q[1], q[2]);
            addTriangle(s, q[0], q[2], q[3]);
        } else {
            addTriangle(s, q[0], q[1], q[3]);
            addTriangle(s, q[1], q[2], q[3]);
        }
    }
    return s;
}

WallSurface planeSurface(const std::array<double, 3>& point, const std::array<double, 3>& normal,
                         double halfSize) {
    const double len =
        std::sqrt(normal[0] * normal[0] + normal[1] * normal[1] + normal[2] * normal[2]);
    SDFDEM_ASSERT(len > 0 && std::isfinite(len), "planeSurface: the normal must not be zero");
    const double n[3] = {normal[0] / len, normal[1] / len, normal[2] / len};
    // u: any unit vector normal to n, from the axis least aligned with n; v = n × u, so
    // (u, v, n) is right-handed and the square u, v, -u, -v winds counter-clockwise about n.
    const int axis = std::fabs(n[0]) <= std::fabs(n[1]) && std::fabs(n[0]) <= std::fabs(n[2])
                         ? 0
                         : (std::fabs(n[1]) <= std::fabs(n[2]) ? 1 : 2);
    double e[3] = {0, 0, 0};
    e[axis] = 1;
    // u = e − (e·n) n, normalised
    double u[3] = {e[0] - n[axis] * n[0], e[1] - n[axis] * n[1], e[2] - n[axis] * n[2]};
    const double ul = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
    for (double& c : u) c /= ul;
    const double v[3] = {n[1] * u[2] - n[2] * u[1], n[2] * u[0] - n[0] * u[2],
                         n[0] * u[1] - n[1] * u[0]};

    WallSurface s;
    const double corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& c : corners) {
        for (int k = 0; k < 3; ++k) {
            s.vertices.push_back(
                static_cast<float>(point[k] + halfSize * (c[0] * u[k] + c[1] * v[k])));
        }
    }
    s.triangles = {0, 1, 2, 0, 2, 3};
    return s;
}

}  // namespace sdfdem
