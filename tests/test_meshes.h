// Meshes whose exact answers are known, and reference geometry written independently of the
// library (a different point–triangle method, ray parity), for the tests.
#pragma once

#include <filesystem>
#include <string>

#include <Eigen/Geometry>

#include "mesh/triangle_mesh.h"

namespace sdfdem::test {

/// Axis-aligned box, outward oriented, 12 triangles.
TriangleMesh makeBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
/// Regular tetrahedron with centroid at `centre` and the given edge length, outward oriented.
TriangleMesh makeRegularTetrahedron(const Eigen::Vector3d& centre, double edge);
/// Icosahedron subdivided `levels` times, vertices on the sphere.
TriangleMesh makeIcosphere(const Eigen::Vector3d& centre, double radius, int levels);
/// A die table: the plate [−a, a] × [−b, b] × [−t, 0] with a box cavity
/// [−cx, cx] × [−cy, cy] × [−depth, 0] open at the top; closed, outward oriented.
TriangleMesh makeBoxDie(double a, double b, double t, double cx, double cy, double depth);
/// Applies x → T x to every vertex.
TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Affine3d& transform);
/// Concatenates two meshes (no welding between them).
TriangleMesh merged(const TriangleMesh& a, const TriangleMesh& b);

/// Text writers for test inputs (coordinates written with 17 significant digits).
void writeObj(const std::filesystem::path& path, const TriangleMesh& mesh, double scale = 1.0);
void writeAsciiStl(const std::filesystem::path& path, const TriangleMesh& mesh, double scale = 1.0);

/// Point–triangle distance by projection onto the plane (inside test with barycentric
/// coordinates from the 2×2 normal equations), else the nearest of the three edges.
double referenceTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                 const Eigen::Vector3d& b, const Eigen::Vector3d& c);
/// Minimum of referenceTriangleDistance over all triangles (bounding spheres prune).
double bruteForceDistance(const TriangleMesh& mesh, const Eigen::Vector3d& p);
/// Inside a closed mesh by the parity of ray crossings (Möller–Trumbore), one fixed
/// irrational direction.
bool rayParityInside(const TriangleMesh& mesh, const Eigen::Vector3d& p);

/// Exact signed distance of an axis-aligned box (negative inside).
double boxSdf(const Eigen::Vector3d& p, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

/// A fresh empty directory under the system temp directory.
std::filesystem::path freshDirectory(const std::string& name);

}  // namespace sdfdem::test
