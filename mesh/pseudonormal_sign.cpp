#include "mesh/pseudonormal_sign.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <Eigen/Geometry>

namespace sdfdem {

namespace {
// Interior angle at corner a of triangle (a, b, c), robust for obtuse and thin angles.
double angleAt(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d u = b - a, v = c - a;
    return std::atan2(u.cross(v).norm(), u.dot(v));
}
}  // namespace

PseudonormalSign::PseudonormalSign(const TriangleMesh& mesh) : mesh_(mesh) {
    const std::size_t n = mesh.triangles.size();
    faceNormals_.resize(n);
    vertexNormals_.assign(mesh.vertices.size(), Eigen::Vector3d::Zero());
    for (std::size_t t = 0; t < n; ++t) {
        const Eigen::Vector3d& a = mesh.corner(t, 0);
        const Eigen::Vector3d& b = mesh.corner(t, 1);
        const Eigen::Vector3d& c = mesh.corner(t, 2);
        Eigen::Vector3d normal = (b - a).cross(c - a);
        const double length = normal.norm();
        faceNormals_[t] = length > 0 ? Eigen::Vector3d(normal / length) : Eigen::Vector3d::Zero();
        vertexNormals_[mesh.triangles[t][0]] += angleAt(a, b, c) * faceNormals_[t];
        vertexNormals_[mesh.triangles[t][1]] += angleAt(b, c, a) * faceNormals_[t];
        vertexNormals_[mesh.triangles[t][2]] += angleAt(c, a, b) * faceNormals_[t];
    }
    // Edge pseudonormal = sum of the two adjacent unit face normals. An edge's two faces are
    // found through a map keyed by the undirected edge.
    std::unordered_map<std::uint64_t, Eigen::Vector3d> edgeSum;
    edgeSum.reserve(3 * n / 2 + 1);
    auto key = [](std::uint32_t u, std::uint32_t v) {
        return (std::uint64_t(std::min(u, v)) << 32) | std::max(u, v);
    };
    for (std::size_t t = 0; t < n; ++t) {
        for (int k = 0; k < 3; ++k) {
            const auto [it, inserted] = edgeSum.try_emplace(
                key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]), faceNormals_[t]);
            if (!inserted) it->second += faceNormals_[t];
        }
    }
    edgeNormals_.resize(n);
    for (std::size_t t = 0; t < n; ++t) {
        for (int k = 0; k < 3; ++k)
            edgeNormals_[t][k] = edgeSum[key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])];
    }
}

const Eigen::Vector3d& PseudonormalSign::pseudonormal(const MeshNearest& nearest) const {
    const std::uint32_t t = nearest.triangle;
    switch (nearest.feature) {
        case TriangleFeature::Face:
            return faceNormals_[t];
        case TriangleFeature::EdgeAB:
            return edgeNormals_[t][0];
        case TriangleFeature::EdgeBC:
            return edgeNormals_[t][1];
        case TriangleFeature::EdgeCA:
            return edgeNormals_[t][2];
        case TriangleFeature::VertexA:
            return vertexNormals_[mesh_.triangles[t][0]];
        case TriangleFeature::VertexB:
            return vertexNormals_[mesh_.triangles[t][1]];
        case TriangleFeature::VertexC:
            return vertexNormals_[mesh_.triangles[t][2]];
    }
    return faceNormals_[t];
}

double PseudonormalSign::sign(const Eigen::Vector3d& p, const MeshNearest& nearest) const {
    const double s = (p - nearest.point).dot(pseudonormal(nearest));
    return s > 0.0 ? 1.0 : (s < 0.0 ? -1.0 : 0.0);
}

}  // namespace sdfdem
