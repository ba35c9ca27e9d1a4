#include "mesh/orientation_repair.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/shape_predicates.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <cstdint>
#include <map>

namespace sdfdem {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Surface = CGAL::Surface_mesh<Kernel::Point_3>;

std::size_t repairOrientation(TriangleMesh& mesh, bool closed) {
    std::vector<Kernel::Point_3> points;
    points.reserve(mesh.vertices.size());
    for (const auto& v : mesh.vertices) points.emplace_back(v.x(), v.y(), v.z());
    // A triangle that names one vertex twice has no orientation, and CGAL's soup orienter can
    // loop forever on one (found by fuzzing): such triangles are left out and left as they are.
    std::vector<std::vector<std::size_t>> polygons;
    std::vector<std::size_t> source;  // polygon → its triangle in `mesh`
    polygons.reserve(mesh.triangles.size());
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
        const auto& t = mesh.triangles[i];
        if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) continue;
        polygons.push_back({t[0], t[1], t[2]});
        source.push_back(i);
    }

    PMP::orient_polygon_soup(points, polygons);
    // Points the soup orientation duplicated (at non-manifold vertices) map back by coordinate.
    std::map<std::array<double, 3>, std::size_t> original;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
        original.emplace(
            std::array<double, 3>{mesh.vertices[i].x(), mesh.vertices[i].y(), mesh.vertices[i].z()},
            i);
    auto backToOriginal = [&](std::size_t p) -> std::size_t {
        if (p < mesh.vertices.size()) return p;
        return original.at({points[p].x(), points[p].y(), points[p].z()});
    };

    std::vector<std::array<std::size_t, 3>> oriented;
    // orient_to_bound_a_volume requires a closed triangle mesh without isolated vertices (CGAL
    // does not check in a release build: a damaged CAD part with points no triangle uses, or
    // a soup left open, made it read past its halfedges; found by fuzzing). The surface is
    // built of the used points only; a soup that does not become a closed one keeps the soup
    // orienter's result.
    std::vector<std::size_t> pointOf;  // surface vertex → index into `points`
    Surface surface;
    if (closed && PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
        std::vector<std::size_t> vertexOf(points.size(), SIZE_MAX);
        std::vector<Kernel::Point_3> used;
        std::vector<std::vector<std::size_t>> faces = polygons;
        for (auto& face : faces)
            for (std::size_t& p : face) {
                if (vertexOf[p] == SIZE_MAX) {
                    vertexOf[p] = used.size();
                    used.push_back(points[p]);
                    pointOf.push_back(p);
                }
                p = vertexOf[p];
            }
        PMP::polygon_soup_to_polygon_mesh(used, faces, surface);
        // Its ray casts (Side_of_triangle_mesh) also never end on a surface with faces of no
        // area (found by fuzzing STL files), so such a surface keeps the soup's orientation.
        bool volume = surface.number_of_faces() == faces.size() &&
                      surface.number_of_vertices() == used.size() && CGAL::is_closed(surface) &&
                      CGAL::is_triangle_mesh(surface);
        for (Surface::Face_index f : surface.faces())
            volume = volume && !PMP::is_degenerate_triangle_face(f, surface);
        if (volume) {
            PMP::orient_to_bound_a_volume(surface);
        } else {
            surface.clear();
        }
    }
    if (surface.number_of_faces() > 0) {
        // Surface_mesh vertices are created in `used` order and faces in polygon order.
        for (Surface::Face_index f : surface.faces()) {
            std::array<std::size_t, 3> tri{};
            int k = 0;
            for (Surface::Vertex_index v : CGAL::vertices_around_face(surface.halfedge(f), surface))
                if (k < 3) tri[k++] = backToOriginal(pointOf[static_cast<std::size_t>(v)]);
            oriented.push_back(tri);
        }
    } else {
        for (const auto& poly : polygons)
            oriented.push_back(
                {backToOriginal(poly[0]), backToOriginal(poly[1]), backToOriginal(poly[2])});
    }

    std::size_t flipped = 0;
    for (std::size_t k = 0; k < source.size() && k < oriented.size(); ++k) {
        auto& t = mesh.triangles[source[k]];
        const auto& o = oriented[k];
        // Same orientation when o is a cyclic rotation of t.
        const bool same = (o[0] == t[0] && o[1] == t[1]) || (o[0] == t[1] && o[1] == t[2]) ||
                          (o[0] == t[2] && o[1] == t[0]);
        if (!same) {
            std::swap(t[1], t[2]);
            ++flipped;
        }
    }
    return flipped;
}

}  // namespace sdfdem
