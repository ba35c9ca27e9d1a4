#include "mesh/winding_number.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace sdfdem {

namespace {
constexpr std::uint32_t kLeafSize = 8;
constexpr double kFourPi = 4.0 * M_PI;
}  // namespace

WindingNumber::WindingNumber(const TriangleMesh& mesh, double beta) : mesh_(mesh), beta_(beta) {
    const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
    order_.resize(n);
    centroid_.resize(n);
    areaNormal_.resize(n);
    for (std::uint32_t t = 0; t < n; ++t) {
        order_[t] = t;
        const Eigen::Vector3d &a = mesh.corner(t, 0), &b = mesh.corner(t, 1),
                              &c = mesh.corner(t, 2);
        centroid_[t] = (a + b + c) / 3.0;
        areaNormal_[t] = 0.5 * (b - a).cross(c - a);
    }
    nodes_.reserve(2 * (n / kLeafSize + 1));
    if (n > 0) build(0, n);
}

std::uint32_t WindingNumber::build(std::uint32_t first, std::uint32_t count) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    // Moments of the node: the dipole Σ a n about the area-weighted centroid, and the second
    // moment Σ a n (c − centre)ᵀ that makes the expansion second order.
    double area = 0;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(), dipole = Eigen::Vector3d::Zero();
    BoundingBox centroids;
    for (std::uint32_t i = first; i < first + count; ++i) {
        const std::uint32_t t = order_[i];
        const double a = areaNormal_[t].norm();
        area += a;
        centre += a * centroid_[t];
        dipole += areaNormal_[t];
        centroids.extend(centroid_[t]);
    }
    if (area > 0)
        centre /= area;
    else
        centre = 0.5 * (centroids.min + centroids.max);
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    double radius = 0;
    for (std::uint32_t i = first; i < first + count; ++i) {
        const std::uint32_t t = order_[i];
        second += areaNormal_[t] * (centroid_[t] - centre).transpose();
        for (int k = 0; k < 3; ++k) radius = std::max(radius, (mesh_.corner(t, k) - centre).norm());
    }
    Node& node = nodes_[index];
    node.centre = centre;
    node.radius = radius;
    node.dipole = dipole;
    node.secondMoment = second;
    node.first = first;
    node.count = count;
    if (count <= kLeafSize) return index;

    // Split at the median centroid along the longest axis of the centroids' box.
    int axis = 0;
    centroids.extent().maxCoeff(&axis);
    const std::uint32_t half = count / 2;
    std::nth_element(
        order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
        [&](std::uint32_t x, std::uint32_t y) { return centroid_[x][axis] < centroid_[y][axis]; });
    const std::uint32_t left = build(first, half);
    const std::uint32_t right = build(first + half, count - half);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
}

double WindingNumber::solidAngle(std::uint32_t t, const Eigen::Vector3d& p) const {
    // tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (a·c)|b| + (b·c)|a|), a, b, c = corners − p.
    const Eigen::Vector3d a = mesh_.corner(t, 0) - p;
    const Eigen::Vector3d b = mesh_.corner(t, 1) - p;
    const Eigen::Vector3d c = mesh_.corner(t, 2) - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    return 2.0 * std::atan2(numerator, denominator);
}

double WindingNumber::exactSum(const Eigen::Vector3d& p) const {
    double sum = 0;
    for (std::uint32_t t = 0; t < mesh_.triangles.size(); ++t) sum += solidAngle(t, p);
    return sum / kFourPi;
}

double WindingNumber::operator()(const Eigen::Vector3d& p) const {
    if (nodes_.empty()) return 0.0;
    double sum = 0;  // in units of 4π
    std::uint32_t stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
        const Node& node = nodes_[stack[--top]];
        const Eigen::Vector3d r = node.centre - p;
        const double d2 = r.squaredNorm();
        if (d2 > beta_ * beta_ * node.radius * node.radius) {
            // Far field. The integrand of w is f(x)·n with f(x) = (x − p) / (4π |x − p|³).
            // About the node's centre: f(x) ≈ f(c) + J (x − c), J = (I − 3 r̂ r̂ᵀ) / (4π|r|³),
            // so the node gives f(c)·Σ a n + J : Σ a n (c_t − c)ᵀ.
            const double d = std::sqrt(d2);
            const double inv3 = 1.0 / (d2 * d);
            const Eigen::Vector3d rhat = r / d;
            const Eigen::Matrix3d jacobian =
                inv3 * (Eigen::Matrix3d::Identity() - 3.0 * rhat * rhat.transpose());
            sum += (inv3 * r.dot(node.dipole) + (jacobian.cwiseProduct(node.secondMoment)).sum()) /
                   kFourPi;
        } else if (node.left == 0) {
            for (std::uint32_t i = node.first; i < node.first + node.count; ++i)
                sum += solidAngle(order_[i], p) / kFourPi;
        } else {
            stack[top++] = node.left;
            stack[top++] = node.right;
        }
    }
    return sum;
}

}  // namespace sdfdem
