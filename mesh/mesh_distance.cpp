#include "mesh/mesh_distance.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Simple_cartesian.h>

#include <iterator>

namespace sdfdem {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Triangle = Kernel::Triangle_3;
using TriangleIterator = std::vector<Triangle>::const_iterator;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, TriangleIterator>;
using Traits = CGAL::AABB_traits<Kernel, Primitive>;
using AabbTree = CGAL::AABB_tree<Traits>;

struct MeshDistance::Tree {
    std::vector<Triangle> triangles;
    AabbTree tree;
};

namespace {
Point toPoint(const Eigen::Vector3d& v) {
    return Point(v.x(), v.y(), v.z());
}
}  // namespace

MeshDistance::MeshDistance(const TriangleMesh& mesh) : mesh_(mesh), tree_(new Tree) {
    tree_->triangles.reserve(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        tree_->triangles.emplace_back(toPoint(mesh.corner(t, 0)), toPoint(mesh.corner(t, 1)),
                                      toPoint(mesh.corner(t, 2)));
    }
    tree_->tree.insert(tree_->triangles.cbegin(), tree_->triangles.cend());
    tree_->tree.build();
    tree_->tree.accelerate_distance_queries();
}

MeshDistance::~MeshDistance() = default;

std::size_t MeshDistance::bytesPerTriangle() {
    // Triangle_3 copy + primitive + about one node per primitive + the KD-tree of
    // accelerate_distance_queries (a point and an id per triangle).
    return sizeof(Triangle) + sizeof(Primitive) + 2 * sizeof(void*) + 56 + 64;
}

MeshNearest MeshDistance::exact(const Eigen::Vector3d& p, std::uint32_t triangle) const {
    const TriangleClosestPoint c = closestPointOnTriangle(
        p, mesh_.corner(triangle, 0), mesh_.corner(triangle, 1), mesh_.corner(triangle, 2));
    return {triangle, c.point, std::sqrt(c.squaredDistance), c.feature};
}

MeshNearest MeshDistance::nearest(const Eigen::Vector3d& p) const {
    const auto hit = tree_->tree.closest_point_and_primitive(toPoint(p));
    return exact(p, static_cast<std::uint32_t>(hit.second - tree_->triangles.cbegin()));
}

MeshNearest MeshDistance::nearest(const Eigen::Vector3d& p, std::uint32_t hintTriangle) const {
    const MeshNearest seed = exact(p, hintTriangle);
    const AabbTree::Point_and_primitive_id hint(toPoint(seed.point),
                                                tree_->triangles.cbegin() + hintTriangle);
    const auto hit = tree_->tree.closest_point_and_primitive(toPoint(p), hint);
    const auto t = static_cast<std::uint32_t>(hit.second - tree_->triangles.cbegin());
    return t == hintTriangle ? seed : exact(p, t);
}

void MeshDistance::trianglesInBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                  std::vector<std::uint32_t>& out) const {
    const CGAL::Bbox_3 box(lo.x(), lo.y(), lo.z(), hi.x(), hi.y(), hi.z());
    struct IndexOutput {
        std::vector<std::uint32_t>* out;
        TriangleIterator begin;
        IndexOutput& operator=(const TriangleIterator& it) {
            out->push_back(static_cast<std::uint32_t>(it - begin));
            return *this;
        }
        IndexOutput& operator*() { return *this; }
        IndexOutput& operator++() { return *this; }
        IndexOutput& operator++(int) { return *this; }
    };
    tree_->tree.all_intersected_primitives(box, IndexOutput{&out, tree_->triangles.cbegin()});
}

}  // namespace sdfdem
