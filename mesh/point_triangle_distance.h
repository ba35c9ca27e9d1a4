// Exact Euclidean distance from a point to a triangle, and which feature of the triangle
// (face, edge or vertex) holds the closest point — the feature decides which pseudonormal
// gives the sign (Bærentzen & Aanæs 2005).
//
// The method is the Voronoi-region walk of Ericson, "Real-Time Collision Detection" §5.1.5:
// the closest point q of p lies in the vertex region of A when (B−A)·(P−A) ≤ 0 and
// (C−A)·(P−A) ≤ 0, in the edge region of AB when the barycentric coordinate of C is ≤ 0 and p
// projects inside AB, and so on; otherwise q is p's projection on the plane. All in double.
#pragma once

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace sdfdem {

enum class TriangleFeature : std::uint8_t {
    Face,
    EdgeAB,
    EdgeBC,
    EdgeCA,
    VertexA,
    VertexB,
    VertexC
};

struct TriangleClosestPoint {
    Eigen::Vector3d point;
    double squaredDistance;
    TriangleFeature feature;
};

namespace detail {
inline TriangleClosestPoint closestOnSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                             const Eigen::Vector3d& b, TriangleFeature edge,
                                             TriangleFeature atA, TriangleFeature atB) {
    const Eigen::Vector3d ab = b - a;
    const double len2 = ab.squaredNorm();
    double t = len2 > 0.0 ? (p - a).dot(ab) / len2 : 0.0;
    TriangleFeature f = edge;
    if (t <= 0.0) t = 0.0, f = atA;
    if (t >= 1.0) t = 1.0, f = atB;
    const Eigen::Vector3d q = a + t * ab;
    return {q, (p - q).squaredNorm(), f};
}
}  // namespace detail

/// @param p      query point
/// @param a,b,c  the triangle's corners (any orientation; may be degenerate)
inline TriangleClosestPoint closestPointOnTriangle(const Eigen::Vector3d& p,
                                                   const Eigen::Vector3d& a,
                                                   const Eigen::Vector3d& b,
                                                   const Eigen::Vector3d& c) {
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0) return {a, ap.squaredNorm(), TriangleFeature::VertexA};

    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) return {b, bp.squaredNorm(), TriangleFeature::VertexB};

    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 && d1 - d3 > 0.0) {
        const Eigen::Vector3d q = a + (d1 / (d1 - d3)) * ab;
        return {q, (p - q).squaredNorm(), TriangleFeature::EdgeAB};
    }

    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) return {c, cp.squaredNorm(), TriangleFeature::VertexC};

    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 && d2 - d6 > 0.0) {
        const Eigen::Vector3d q = a + (d2 / (d2 - d6)) * ac;
        return {q, (p - q).squaredNorm(), TriangleFeature::EdgeCA};
    }

    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0 && (d4 - d3) + (d5 - d6) > 0.0) {
        const Eigen::Vector3d q = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
        return {q, (p - q).squaredNorm(), TriangleFeature::EdgeBC};
    }

    const double sum = va + vb + vc;
    if (!(sum > 0.0)) {
        // Degenerate (collinear) triangle: it is the union of its edges.
        TriangleClosestPoint best = detail::closestOnSegment(
            p, a, b, TriangleFeature::EdgeAB, TriangleFeature::VertexA, TriangleFeature::VertexB);
        for (const auto& candidate :
             {detail::closestOnSegment(p, b, c, TriangleFeature::EdgeBC, TriangleFeature::VertexB,
                                       TriangleFeature::VertexC),
              detail::closestOnSegment(p, c, a, TriangleFeature::EdgeCA, TriangleFeature::VertexC,
                                       TriangleFeature::VertexA)}) {
            if (candidate.squaredDistance < best.squaredDistance) best = candidate;
        }
        return best;
    }
    const double v = vb / sum, w = vc / sum;
    const Eigen::Vector3d q = a + v * ab + w * ac;
    return {q, (p - q).squaredNorm(), TriangleFeature::Face};
}

}  // namespace sdfdem
