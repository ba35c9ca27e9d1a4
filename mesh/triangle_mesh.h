// A triangle soup with shared vertices: what every mesh file becomes after import.
//
// Coordinates are in metres (the importer applies the unit scale); triangles index into
// `vertices` and are oriented counter-clockwise seen from outside (the right-hand normal
// points out of the solid) once the diagnosis has fixed an inverted mesh.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace sdfdem {

struct TriangleMesh {
    std::vector<Eigen::Vector3d> vertices;
    std::vector<std::array<std::uint32_t, 3>> triangles;

    std::size_t triangleCount() const { return triangles.size(); }
    const Eigen::Vector3d& corner(std::size_t t, int k) const { return vertices[triangles[t][k]]; }
};

struct BoundingBox {
    Eigen::Vector3d min = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d max = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
    void extend(const Eigen::Vector3d& p) {
        min = min.cwiseMin(p);
        max = max.cwiseMax(p);
    }
    Eigen::Vector3d extent() const { return max - min; }
    bool empty() const { return !(min.array() <= max.array()).all(); }
};

inline BoundingBox boundingBox(const TriangleMesh& mesh) {
    BoundingBox box;
    for (const auto& tri : mesh.triangles)
        for (std::uint32_t v : tri) box.extend(mesh.vertices[v]);
    return box;
}

/// Reverses every triangle's orientation (swaps two corners): inside becomes outside.
inline void flipOrientation(TriangleMesh& mesh) {
    for (auto& tri : mesh.triangles) std::swap(tri[1], tri[2]);
}

}  // namespace sdfdem
