#include "mesh/cad_tessellation.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepAdaptor_Surface.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <IMeshTools_Parameters.hxx>
#include <Poly_PolygonOnTriangulation.hxx>
#include <Poly_Triangulation.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Vertex.hxx>

#include <algorithm>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace sdfdem {

namespace {

constexpr std::uint32_t kUnset = std::numeric_limits<std::uint32_t>::max();

// Mesh vertices shared between faces: one per B-rep vertex, one per node position along a
// B-rep edge's discretization.
class TopologicalWeld {
  public:
    TopologicalWeld(const TopoDS_Shape& all, TriangleMesh& mesh, double scale)
        : mesh_(mesh), scale_(scale) {
        TopExp::MapShapes(all, TopAbs_VERTEX, vertices_);
        TopExp::MapShapes(all, TopAbs_EDGE, edges_);
        vertexIds_.assign(static_cast<std::size_t>(vertices_.Extent()) + 1, kUnset);
    }

    std::uint32_t newVertex(const gp_Pnt& p) {
        mesh_.vertices.emplace_back(p.X() * scale_, p.Y() * scale_, p.Z() * scale_);
        return static_cast<std::uint32_t>(mesh_.vertices.size() - 1);
    }

    std::uint32_t vertex(const TopoDS_Vertex& v, const gp_Pnt& p) {
        const int index = vertices_.FindIndex(v);
        if (index == 0) return newVertex(p);
        std::uint32_t& id = vertexIds_[static_cast<std::size_t>(index)];
        if (id == kUnset) id = newVertex(p);
        return id;
    }

    /// True the first time an edge is asked about (it bounds two faces).
    bool firstVisit(const TopoDS_Edge& e) {
        const int index = edges_.FindIndex(e);
        return index == 0 || measured_.insert(index).second;
    }

    std::uint32_t edgeNode(const TopoDS_Edge& e, int position, const gp_Pnt& p) {
        const int index = edges_.FindIndex(e);
        if (index == 0) return newVertex(p);
        const std::uint64_t key =
            (static_cast<std::uint64_t>(index) << 32) | static_cast<std::uint32_t>(position);
        auto [it, inserted] = edgeNodes_.try_emplace(key, kUnset);
        if (inserted) it->second = newVertex(p);
        return it->second;
    }

  private:
    TriangleMesh& mesh_;
    double scale_;
    TopTools_IndexedMapOfShape vertices_, edges_;
    std::vector<std::uint32_t> vertexIds_;
    std::unordered_map<std::uint64_t, std::uint32_t> edgeNodes_;
    std::unordered_set<int> measured_;
};

bool isStraight(const TopoDS_Edge& e) {
    if (BRep_Tool::Degenerated(e) || !BRep_Tool::IsGeometric(e)) return true;
    return BRepAdaptor_Curve(e).GetType() == GeomAbs_Line;
}

// The largest distance between an edge and its polygon, measured at the middle of every
// segment's parameter range. (Poly_PolygonOnTriangulation::Deflection() holds the deflection
// asked for, not the one achieved.)
template <typename NodeAt>
double edgeSagitta(const TopoDS_Edge& edge, const Poly_PolygonOnTriangulation& polygon,
                   const NodeAt& node) {
    const BRepAdaptor_Curve curve(edge);
    double worst = 0;
    for (int k = 1; k < polygon.NbNodes(); ++k) {
        const gp_Pnt a = node(polygon.Node(k)), b = node(polygon.Node(k + 1));
        const gp_Pnt m = curve.Value(0.5 * (polygon.Parameter(k) + polygon.Parameter(k + 1)));
        const gp_Vec ab(a, b), am(a, m);
        const double len2 = ab.SquareMagnitude();
        const double s = len2 > 0 ? std::clamp(am.Dot(ab) / len2, 0.0, 1.0) : 0.0;
        worst = std::max(worst, m.Distance(a.Translated(ab * s)));
    }
    return worst;
}

// The largest distance between a curved face's triangles and its surface, sampled at seven
// points of every triangle (centre, edge midpoints, and halfway from the centre to each
// corner). Each sample is the distance from the flat point to the surface point of the same
// (u, v): at least the distance to the surface, so never an underestimate of it there. (BRepMesh
// measures the deviation along the normal at the centre and link midpoints only.)
template <typename NodeAt>
double faceDeviation(const TopoDS_Face& face, const Poly_Triangulation& tri, const NodeAt& node) {
    if (!tri.HasUVNodes()) return 0.0;
    static constexpr double kSamples[7][3] = {{1.0 / 3, 1.0 / 3, 1.0 / 3},
                                              {0.5, 0.5, 0},
                                              {0, 0.5, 0.5},
                                              {0.5, 0, 0.5},
                                              {2.0 / 3, 1.0 / 6, 1.0 / 6},
                                              {1.0 / 6, 2.0 / 3, 1.0 / 6},
                                              {1.0 / 6, 1.0 / 6, 2.0 / 3}};
    const BRepAdaptor_Surface surface(face, Standard_False);
    double worst = 0;
    for (int t = 1; t <= tri.NbTriangles(); ++t) {
        int n[3];
        tri.Triangle(t).Get(n[0], n[1], n[2]);
        const gp_XYZ p[3] = {node(n[0]).XYZ(), node(n[1]).XYZ(), node(n[2]).XYZ()};
        const gp_XY uv[3] = {tri.UVNode(n[0]).XY(), tri.UVNode(n[1]).XY(), tri.UVNode(n[2]).XY()};
        for (const auto& w : kSamples) {
            const gp_XY at = uv[0] * w[0] + uv[1] * w[1] + uv[2] * w[2];
            const gp_XYZ flat = p[0] * w[0] + p[1] * w[1] + p[2] * w[2];
            worst = std::max(worst, (surface.Value(at.X(), at.Y()).XYZ() - flat).Modulus());
        }
    }
    return worst;
}

bool isPlanar(const TopoDS_Face& f) {
    return BRepAdaptor_Surface(f, Standard_False).GetType() == GeomAbs_Plane;
}

// The bodies in one compound, meshed by BRepMesh: each face then holds its triangulation.
TopoDS_Compound meshedCompound(const std::vector<TopoDS_Shape>& bodies, double linearDeflection,
                               double angularDeflection) {
    BRep_Builder builder;
    TopoDS_Compound all;
    builder.MakeCompound(all);
    for (const auto& b : bodies) builder.Add(all, b);
    // A shape read once may be tessellated again (sdfcheck after mesh2sdf in one process, the
    // tests): BRepMesh keeps a finer earlier triangulation, so start from none.
    BRepTools::Clean(all);

    IMeshTools_Parameters parameters;
    parameters.Deflection = linearDeflection;
    parameters.Angle = angularDeflection;
    parameters.Relative = Standard_False;
    parameters.InParallel = Standard_False;  // the same triangles on any machine
    parameters.ControlSurfaceDeflection = Standard_True;
    BRepMesh_IncrementalMesh mesher(all, parameters);
    return all;
}

// The mesh vertices of a face's boundary nodes (ids, by the triangulation's node index), shared
// with the faces across each edge; the chord error grows by the sagitta of each curved edge the
// first time it is met.
template <typename NodeAt>
void weldBoundary(const TopoDS_Face& face, const Handle(Poly_Triangulation) & tri,
                  const TopLoc_Location& location, const NodeAt& node, TopologicalWeld& weld,
                  std::vector<std::uint32_t>& ids, double& chordError) {
    for (TopExp_Explorer ee(face, TopAbs_EDGE); ee.More(); ee.Next()) {
        const TopoDS_Edge& edge = TopoDS::Edge(ee.Current());
        const Handle(Poly_PolygonOnTriangulation)& polygon =
            BRep_Tool::PolygonOnTriangulation(edge, tri, location);
        if (polygon.IsNull()) continue;
        const int n = polygon->NbNodes();
        if (!isStraight(edge) && polygon->HasParameters() && weld.firstVisit(edge))
            chordError = std::max(chordError, edgeSagitta(edge, *polygon, node));
        TopoDS_Vertex first, last;  // at the edge curve's first and last parameter
        TopExp::Vertices(edge, first, last);
        const bool degenerate = BRep_Tool::Degenerated(edge);
        // Every face lists the edge's nodes by the same parameters; order by them.
        const bool reversed =
            polygon->HasParameters() && n > 1 && polygon->Parameter(1) > polygon->Parameter(n);
        for (int k = 1; k <= n; ++k) {
            const int local = polygon->Node(k);
            const int position = reversed ? n + 1 - k : k;
            const gp_Pnt p = node(local);
            std::uint32_t id;
            if (degenerate && !first.IsNull())
                id = weld.vertex(first, p);
            else if (position == 1 && !first.IsNull())
                id = weld.vertex(first, p);
            else if (position == n && !last.IsNull())
                id = weld.vertex(last, p);
            else
                id = weld.edgeNode(edge, position, p);
            ids[static_cast<std::size_t>(local)] = id;
        }
    }
}

// The face's triangles into result.mesh, oriented as the face is, interior nodes becoming new
// vertices; triangles collapsed onto one vertex are dropped and counted.
template <typename NodeAt>
void addTriangles(const TopoDS_Face& face, const Poly_Triangulation& tri, const NodeAt& node,
                  TopologicalWeld& weld, std::vector<std::uint32_t>& ids, CadTessellation& result) {
    const bool flip = face.Orientation() == TopAbs_REVERSED;
    for (int t = 1; t <= tri.NbTriangles(); ++t) {
        int n1, n2, n3;
        tri.Triangle(t).Get(n1, n2, n3);
        if (flip) std::swap(n2, n3);
        std::array<std::uint32_t, 3> corner{};
        const int local[3] = {n1, n2, n3};
        for (int c = 0; c < 3; ++c) {
            std::uint32_t& id = ids[static_cast<std::size_t>(local[c])];
            if (id == kUnset) id = weld.newVertex(node(local[c]));  // interior node
            corner[static_cast<std::size_t>(c)] = id;
        }
        if (corner[0] == corner[1] || corner[1] == corner[2] || corner[2] == corner[0]) {
            ++result.collapsedTriangles;
            continue;
        }
        result.mesh.triangles.push_back(corner);
    }
}

// One face's triangulation welded into result (a face BRepMesh left empty is counted failed).
void addFace(const TopoDS_Face& face, TopologicalWeld& weld, CadTessellation& result) {
    ++result.faces;
    TopLoc_Location location;
    const Handle(Poly_Triangulation)& tri = BRep_Tool::Triangulation(face, location);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
        ++result.failedFaces;
        return;
    }
    const gp_Trsf transform = location.Transformation();
    auto node = [&](int i) { return tri->Node(i).Transformed(transform); };
    if (!isPlanar(face)) {
        result.chordError = std::max(result.chordError, tri->Deflection());
        result.chordError = std::max(result.chordError, faceDeviation(face, *tri, node));
    }
    std::vector<std::uint32_t> ids(static_cast<std::size_t>(tri->NbNodes()) + 1, kUnset);
    weldBoundary(face, tri, location, node, weld, ids, result.chordError);
    addTriangles(face, *tri, node, weld, ids, result);
}

}  // namespace

CadTessellation tessellateBodies(const std::vector<TopoDS_Shape>& bodies, double linearDeflection,
                                 double angularDeflection, double scale) {
    CadTessellation result;
    const TopoDS_Compound all = meshedCompound(bodies, linearDeflection, angularDeflection);
    TopologicalWeld weld(all, result.mesh, scale);
    for (const auto& body : bodies)
        for (TopExp_Explorer fe(body, TopAbs_FACE); fe.More(); fe.Next())
            addFace(TopoDS::Face(fe.Current()), weld, result);
    return result;
}

}  // namespace sdfdem
