// Triangle surfaces of walls, for drawing them in ParaView next to the particles.
//
// A wall's grid is its geometry for the solver; for the eye we mesh its zero iso-surface once
// and let each snapshot place it with the wall's pose (snapshot_file.h). Triangles are
// oriented so that their normals (right-hand rule) point into free space, where φ > 0: the
// side the particles are on, which is the side ParaView lights.
//
// Example:
//   WallSurface die = extractWallSurface(*dieGrid);               // wall frame, metres
//   WallSurface floor = planeSurface({0, 0, 0}, {0, 0, 1}, 0.05);  // a 10 cm square
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <openvdb/openvdb.h>

namespace sdfdem {

struct WallSurface {
    std::vector<float> vertices;           ///< 3 per vertex: x, y, z in metres, wall frame
    std::vector<std::uint32_t> triangles;  ///< 3 vertex indices per triangle

    std::size_t vertexCount() const { return vertices.size() / 3; }
    std::size_t triangleCount() const { return triangles.size() / 3; }
};

/// The zero iso-surface of a level-set wall grid (openvdb::tools::volumeToMesh), quads split
/// into two triangles along the shorter diagonal. Vertices are in the grid's world space,
/// which the grid contract makes the wall frame in metres.
/// @param grid        a level set, negative in the wall material (docs/grid-contract.md)
/// @param adaptivity  0 (default): uniform, one vertex per surface voxel; up to 1: fewer,
///                    larger triangles on flat parts, for big walls that would make the
///                    snapshot files large
WallSurface extractWallSurface(const openvdb::FloatGrid& grid, double adaptivity = 0.0);

/// A square of two triangles centred on `point`, normal to `normal`, for analytic plane
/// walls (which have no grid to mesh). The triangles' normals point along `normal`.
/// @param point     a point of the plane, metres
/// @param normal    the plane normal towards free space; need not be unit length, not zero
/// @param halfSize  half the side of the square, metres
WallSurface planeSurface(const std::array<double, 3>& point, const std::array<double, 3>& normal,
                         double halfSize);

}  // namespace sdfdem
