#include "mesh/self_intersections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <iterator>

namespace sdfdem {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Surface = CGAL::Surface_mesh<Kernel::Point_3>;

SelfIntersectionReport findSelfIntersections(const TriangleMesh& mesh) {
    std::vector<Kernel::Point_3> points;
    points.reserve(mesh.vertices.size());
    for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
    // Each polygon keeps its index: the soup-to-mesh conversion creates faces in soup order.
    std::vector<std::vector<std::size_t>> polygons;
    polygons.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;  // no face to intersect
        polygons.push_back({t[0], t[1], t[2]});
    }
    std::vector<std::uint32_t> polygonToTriangle;
    for (std::uint32_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        if (!(t[0] == t[1] || t[1] == t[2] || t[2] == t[0])) polygonToTriangle.push_back(i);
    }
    // Orienting the soup duplicates vertices where it is not manifold, so that any soup becomes
    // a valid halfedge mesh; it changes no coordinate.
    PMP::orient_polygon_soup(points, polygons);
    Surface surface;
    PMP::polygon_soup_to_polygon_mesh(points, polygons, surface);

    std::vector<std::pair<Surface::Face_index, Surface::Face_index>> found;
    PMP::self_intersections(surface, std::back_inserter(found));

    SelfIntersectionReport report;
    report.pairs = found.size();
    for (const auto& [f, g] : found) {
        if (report.samplePairs.size() >= 10) break;
        const std::uint32_t a = polygonToTriangle[static_cast<std::size_t>(f)];
        const std::uint32_t b = polygonToTriangle[static_cast<std::size_t>(g)];
        report.samplePairs.emplace_back(a, b);
        Eigen::Vector3d centre = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) centre += mesh.corner(a, k) + mesh.corner(b, k);
        report.sampleLocations.push_back(centre / 6.0);
    }
    return report;
}

}  // namespace sdfdem
