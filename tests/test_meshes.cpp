#include "test_meshes.h"

#include <cmath>
#include <fstream>
#include <map>

#include <fmt/format.h>

namespace sdfdem::test {
namespace fs = std::filesystem;
using Eigen::Vector3d;

TriangleMesh makeBox(const Vector3d& lo, const Vector3d& hi) {
    TriangleMesh m;
    for (int i = 0; i < 8; ++i)
        m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                                i & 4 ? hi.z() : lo.z());
    // Each face as two counter-clockwise triangles seen from outside.
    const std::uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        m.triangles.push_back({q[0], q[1], q[2]});
        m.triangles.push_back({q[0], q[2], q[3]});
    }
    return m;
}

TriangleMesh makeRegularTetrahedron(const Vector3d& centre, double edge) {
    TriangleMesh m;
    const double s = edge / (2.0 * std::sqrt(2.0));  // corners (±s, ±s, ±s) with even parity
    m.vertices = {centre + Vector3d(s, s, s), centre + Vector3d(s, -s, -s),
                  centre + Vector3d(-s, s, -s), centre + Vector3d(-s, -s, s)};
    m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
    return m;
}

TriangleMesh makeIcosphere(const Vector3d& centre, double radius, int levels) {
    const double t = (1.0 + std::sqrt(5.0)) / 2.0;
    std::vector<Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    for (auto& p : v) p.normalize();
    std::vector<std::array<std::uint32_t, 3>> f = {
        {0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
        {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
        {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
    for (int l = 0; l < levels; ++l) {
        std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
        auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
            const auto key = std::minmax(a, b);
            auto it = mid.find(key);
            if (it != mid.end()) return it->second;
            v.push_back((v[a] + v[b]).normalized());
            return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
        };
        std::vector<std::array<std::uint32_t, 3>> next;
        for (const auto& tri : f) {
            const std::uint32_t a = midpoint(tri[0], tri[1]), b = midpoint(tri[1], tri[2]),
                                c = midpoint(tri[2], tri[0]);
            next.push_back({tri[0], a, c});
            next.push_back({tri[1], b, a});
            next.push_back({tri[2], c, b});
            next.push_back({a, b, c});
        }
        f = next;
    }
    TriangleMesh m;
    for (const auto& p : v) m.vertices.push_back(centre + radius * p);
    m.triangles = f;
    return m;
}

TriangleMesh makeBoxDie(double a, double b, double t, double cx, double cy, double depth) {
    TriangleMesh m;
    auto v = [&](double x, double y, double z) {
        m.vertices.emplace_back(x, y, z);
        return static_cast<std::uint32_t>(m.vertices.size() - 1);
    };
    auto quad = [&](std::uint32_t p, std::uint32_t q, std::uint32_t r, std::uint32_t s) {
        m.triangles.push_back({p, q, r});  // counter-clockwise seen from outside
        m.triangles.push_back({p, r, s});
    };
    // Outer corners (top ring at z = 0, bottom at z = −t) and the cavity's rim and floor.
    const std::uint32_t o0 = v(-a, -b, 0), o1 = v(a, -b, 0), o2 = v(a, b, 0), o3 = v(-a, b, 0);
    const std::uint32_t b0 = v(-a, -b, -t), b1 = v(a, -b, -t), b2 = v(a, b, -t), b3 = v(-a, b, -t);
    const std::uint32_t r0 = v(-cx, -cy, 0), r1 = v(cx, -cy, 0), r2 = v(cx, cy, 0),
                        r3 = v(-cx, cy, 0);
    const std::uint32_t f0 = v(-cx, -cy, -depth), f1 = v(cx, -cy, -depth), f2 = v(cx, cy, -depth),
                        f3 = v(-cx, cy, -depth);
    quad(b0, b3, b2, b1);  // bottom, facing −z
    quad(o0, b0, b1, o1);  // sides
    quad(o1, b1, b2, o2);
    quad(o2, b2, b3, o3);
    quad(o3, b3, b0, o0);
    quad(o0, o1, r1, r0);  // top ring around the opening, facing +z
    quad(o1, o2, r2, r1);
    quad(o2, o3, r3, r2);
    quad(o3, o0, r0, r3);
    quad(r0, r1, f1, f0);  // cavity walls, facing into the cavity
    quad(r1, r2, f2, f1);
    quad(r2, r3, f3, f2);
    quad(r3, r0, f0, f3);
    quad(f0, f1, f2, f3);  // cavity floor, facing +z
    return m;
}

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Affine3d& transform) {
    TriangleMesh m = mesh;
    for (auto& p : m.vertices) p = transform * p;
    return m;
}

TriangleMesh merged(const TriangleMesh& a, const TriangleMesh& b) {
    TriangleMesh m = a;
    const auto offset = static_cast<std::uint32_t>(a.vertices.size());
    m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
    for (auto t : b.triangles) m.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
    return m;
}

void writeObj(const fs::path& path, const TriangleMesh& mesh, double scale) {
    std::ofstream out(path);
    for (const auto& v : mesh.vertices)
        out << fmt::format("v {:.17g} {:.17g} {:.17g}\n", v.x() * scale, v.y() * scale,
                           v.z() * scale);
    for (const auto& t : mesh.triangles)
        out << fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
}

void writeAsciiStl(const fs::path& path, const TriangleMesh& mesh, double scale) {
    std::ofstream out(path);
    out << "solid test\n";
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const Vector3d n = (mesh.corner(t, 1) - mesh.corner(t, 0))
                               .cross(mesh.corner(t, 2) - mesh.corner(t, 0))
                               .normalized();
        out << fmt::format(" facet normal {} {} {}\n  outer loop\n", n.x(), n.y(), n.z());
        for (int k = 0; k < 3; ++k) {
            const Vector3d v = mesh.corner(t, k) * scale;
            out << fmt::format("   vertex {:.9g} {:.9g} {:.9g}\n", v.x(), v.y(), v.z());
        }
        out << "  endloop\n endfacet\n";
    }
    out << "endsolid test\n";
}

namespace {
double segmentDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b) {
    const Vector3d d = b - a;
    const double len2 = d.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
    return (p - (a + t * d)).norm();
}
}  // namespace

double referenceTriangleDistance(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                                 const Vector3d& c) {
    const Vector3d e0 = b - a, e1 = c - a, w = p - a;
    // Normal equations of min |a + s e0 + t e1 − p|² over the plane.
    const double a00 = e0.dot(e0), a01 = e0.dot(e1), a11 = e1.dot(e1);
    const double b0 = e0.dot(w), b1 = e1.dot(w);
    const double det = a00 * a11 - a01 * a01;
    if (det > 1e-30 * a00 * a11) {
        const double s = (a11 * b0 - a01 * b1) / det;
        const double t = (a00 * b1 - a01 * b0) / det;
        if (s >= 0 && t >= 0 && s + t <= 1) return (a + s * e0 + t * e1 - p).norm();
    }
    return std::min({segmentDistance(p, a, b), segmentDistance(p, b, c), segmentDistance(p, c, a)});
}

double bruteForceDistance(const TriangleMesh& mesh, const Vector3d& p) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const Vector3d &a = mesh.corner(t, 0), &b = mesh.corner(t, 1), &c = mesh.corner(t, 2);
        // Prune with the sphere through the centroid that holds the triangle.
        const Vector3d g = (a + b + c) / 3.0;
        const double r2 =
            std::max({(a - g).squaredNorm(), (b - g).squaredNorm(), (c - g).squaredNorm()});
        const double dg = (p - g).norm() - std::sqrt(r2);
        if (dg >= best) continue;
        best = std::min(best, referenceTriangleDistance(p, a, b, c));
    }
    return best;
}

bool rayParityInside(const TriangleMesh& mesh, const Vector3d& p) {
    const Vector3d dir = Vector3d(0.5773502691896258, 0.5773502691896257, 0.5773502691896259)
                             .cwiseProduct(Vector3d(1.0, 1.0000001234, 0.99999987))
                             .normalized();
    int crossings = 0;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const Vector3d &a = mesh.corner(t, 0), &b = mesh.corner(t, 1), &c = mesh.corner(t, 2);
        const Vector3d e1 = b - a, e2 = c - a, pv = dir.cross(e2);
        const double det = e1.dot(pv);
        if (std::abs(det) < 1e-300) continue;
        const Vector3d tv = p - a;
        const double u = tv.dot(pv) / det;
        if (u < 0 || u > 1) continue;
        const Vector3d qv = tv.cross(e1);
        const double v = dir.dot(qv) / det;
        if (v < 0 || u + v > 1) continue;
        if (e2.dot(qv) / det > 0) ++crossings;
    }
    return crossings % 2 == 1;
}

double boxSdf(const Vector3d& p, const Vector3d& lo, const Vector3d& hi) {
    const Vector3d centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    const Vector3d q = (p - centre).cwiseAbs() - half;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

fs::path freshDirectory(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("sdfdem_test_" + name);
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

}  // namespace sdfdem::test
