#include "mesh/mesh_diagnosis.h"

#include <algorithm>

#include <Eigen/Geometry>

namespace sdfdem {

namespace {

struct DirectedEdge {
    std::uint64_t key;  ///< (min vertex << 32) | max vertex
    int direction;      ///< +1 when the face runs min → max
    bool operator<(const DirectedEdge& o) const { return key < o.key; }
};

}  // namespace

MeshDiagnosis diagnoseMesh(const TriangleMesh& mesh) {
    MeshDiagnosis d;
    d.triangles = mesh.triangles.size();
    d.vertices = mesh.vertices.size();
    d.bbox = boundingBox(mesh);

    // Volume by the divergence theorem, V = Σ (a · (b × c)) / 6, about the box centre to keep
    // the products small where the mesh sits far from the origin.
    const Eigen::Vector3d origin =
        d.bbox.empty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.5 * (d.bbox.min + d.bbox.max));
    std::vector<DirectedEdge> edges;
    edges.reserve(3 * mesh.triangles.size());
    std::vector<std::array<std::uint32_t, 3>> sortedFaces;
    sortedFaces.reserve(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        const Eigen::Vector3d a = mesh.vertices[tri[0]] - origin;
        const Eigen::Vector3d b = mesh.vertices[tri[1]] - origin;
        const Eigen::Vector3d c = mesh.vertices[tri[2]] - origin;
        d.signedVolume += a.dot(b.cross(c)) / 6.0;
        const Eigen::Vector3d n = (b - a).cross(c - a);
        const double longest2 =
            std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
        d.surfaceArea += 0.5 * n.norm();
        // Zero area relative to the triangle's own size: collinear or repeated corners.
        const bool degenerate = tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0] ||
                                n.squaredNorm() <= 1e-24 * longest2 * longest2;
        if (degenerate) {
            ++d.degenerateFaces;
            if (d.degenerateSamples.size() < 10) d.degenerateSamples.push_back(t);
        }
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t u = tri[k], v = tri[(k + 1) % 3];
            if (u == v) continue;
            const std::uint32_t lo = std::min(u, v), hi = std::max(u, v);
            edges.push_back({(std::uint64_t(lo) << 32) | hi, u < v ? 1 : -1});
        }
        auto s = tri;
        std::sort(s.begin(), s.end());
        sortedFaces.push_back(s);
    }

    std::sort(edges.begin(), edges.end());
    for (std::size_t i = 0; i < edges.size();) {
        std::size_t j = i;
        int directionSum = 0;
        while (j < edges.size() && edges[j].key == edges[i].key)
            directionSum += edges[j++].direction;
        const int faces = static_cast<int>(j - i);
        ++d.edges;
        const auto a = static_cast<std::uint32_t>(edges[i].key >> 32);
        const auto b = static_cast<std::uint32_t>(edges[i].key & 0xffffffffu);
        const MeshEdgeSample sample{a, b, mesh.vertices[a], mesh.vertices[b], faces};
        if (faces == 1) {
            ++d.boundaryEdges;
            if (d.boundarySamples.size() < 10) d.boundarySamples.push_back(sample);
        } else if (faces > 2) {
            ++d.nonManifoldEdges;
            if (d.nonManifoldSamples.size() < 10) d.nonManifoldSamples.push_back(sample);
        } else if (directionSum != 0) {
            ++d.inconsistentEdges;
        }
        i = j;
    }

    std::sort(sortedFaces.begin(), sortedFaces.end());
    for (std::size_t i = 1; i < sortedFaces.size(); ++i)
        if (sortedFaces[i] == sortedFaces[i - 1]) ++d.duplicateFaces;
    return d;
}

}  // namespace sdfdem
