// make_step: the gear die (die_gear.scad) as a real B-rep solid, written as STEP — the CAD a die
// designer would send, for mesh2sdf's STEP path. Not a tessellation: the tooth flanks are
// involutes (B-splines within 1e-5 mm of the exact curve), tip and root are circular arcs, the
// radial flank feet straight lines; the profile is extruded and cut from the table box with
// OpenCASCADE's Boolean operations.
//
//   build/bin/make_step geometries/die_gear.step     (geometries/make runs it when built)
//
// The parameters are die_gear.scad's and common.scad's; keep them in step. The STL's polygon
// (die_gear_profile.csv) has its corners on these curves, so the STL is this solid within its
// chord error (tests/cad_import_test.cpp measures it).
#include <APIHeaderSection_MakeHeader.hxx>
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_MakeWire.hxx>
#include <BRepCheck_Analyzer.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <GC_MakeArcOfCircle.hxx>
#include <GProp_GProps.hxx>
#include <GeomAPI_Interpolate.hxx>
#include <GeomAPI_ProjectPointOnCurve.hxx>
#include <Geom_BSplineCurve.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>
#include <TColgp_HArray1OfPnt.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Vertex.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace {

// die_gear.scad
constexpr int kTeeth = 12;
constexpr double kModule = 1.75;  // mm
constexpr double kPressureAngle = 20.0 * M_PI / 180.0;
constexpr double kDepth = 12.0;  // mm below the table top
// common.scad: the table x ∈ [−70, 70], y ∈ [−30, 30], z ∈ [−20, 0]
constexpr double kTable[3] = {140.0, 60.0, 20.0};

const double kRp = kTeeth * kModule / 2;            // pitch radius
const double kRb = kRp * std::cos(kPressureAngle);  // base radius
const double kRa = kRp + kModule;                   // tip radius
const double kRf = kRp - 1.25 * kModule;            // root radius
// Half the tooth's angular thickness at the base circle: π/(2z) + inv α.
const double kHb = M_PI / (2 * kTeeth) + (std::tan(kPressureAngle) - kPressureAngle);
const double kTa = std::sqrt((kRa / kRb) * (kRa / kRb) - 1);  // roll parameter at the tip

double roll(double t) {
    return t - std::atan(t);
}  // polar angle of the involute
gp_Pnt polar(double r, double a, double z) {
    return gp_Pnt(r * std::cos(a), r * std::sin(a), z);
}

// The involute of the base circle from the angle a0 (sense +1: towards larger angles).
gp_Pnt involute(double t, double a0, int sense, double z) {
    return polar(kRb * std::sqrt(1 + t * t), a0 + sense * roll(t), z);
}

double involuteError = 0;
constexpr int kFlankSpans = 24;  // largest distance between a B-spline flank and its involute

// A flank as a cubic B-spline interpolating the involute at points evenly spaced in its roll
// parameter t, which crowds them towards the base circle where the curvature grows without
// bound (radius rb·t). The B-spline is parametrised by chord length, so that its speed never
// vanishes: in t the involute's does at the base circle, and a surface extruded from such a
// curve has no normal along that edge, which defeats BRepMesh's deflection control.
TopoDS_Edge flank(double a0, int sense, double z, const TopoDS_Vertex& from,
                  const TopoDS_Vertex& to, bool outward) {
    const int n = kFlankSpans;
    Handle(TColgp_HArray1OfPnt) points = new TColgp_HArray1OfPnt(1, n + 1);
    for (int i = 0; i <= n; ++i) {
        const double t = kTa * (outward ? double(i) / n : double(n - i) / n);
        points->SetValue(i + 1, involute(t, a0, sense, z));
    }
    GeomAPI_Interpolate interpolate(points, Standard_False, 1e-9);
    interpolate.Perform();
    const Handle(Geom_BSplineCurve) curve = interpolate.Curve();
    // Measure it against the exact curve: points of the involute projected on the B-spline.
    for (int i = 0; i <= 500; ++i) {
        GeomAPI_ProjectPointOnCurve projection(involute(kTa * i / 500.0, a0, sense, z), curve);
        if (projection.NbPoints() > 0)
            involuteError = std::max(involuteError, projection.LowerDistance());
    }
    return BRepBuilderAPI_MakeEdge(curve, from, to).Edge();
}

TopoDS_Edge arc(double r, double a0, double a1, double z, const TopoDS_Vertex& from,
                const TopoDS_Vertex& to) {
    const gp_Circ circle(gp_Ax2(gp_Pnt(0, 0, z), gp_Dir(0, 0, 1)), r);
    const Handle(Geom_TrimmedCurve) curve =
        GC_MakeArcOfCircle(circle, a0, a1, Standard_True).Value();
    return BRepBuilderAPI_MakeEdge(curve, from, to).Edge();
}

// The closed profile of the gear cavity in the plane z, counter-clockwise: per tooth a radial
// foot, an involute flank, the tip arc, the other flank, the other foot, the root arc.
TopoDS_Wire profile(double z) {
    BRepBuilderAPI_MakeWire wire;
    auto vertex = [](const gp_Pnt& p) { return BRepBuilderAPI_MakeVertex(p).Vertex(); };
    const double pitch = 2 * M_PI / kTeeth;
    const TopoDS_Vertex start = vertex(polar(kRf, -kHb, z));
    TopoDS_Vertex rootStart = start;
    for (int k = 0; k < kTeeth; ++k) {
        const double c = k * pitch;
        const TopoDS_Vertex baseL = vertex(polar(kRb, c - kHb, z));
        const TopoDS_Vertex tipL = vertex(involute(kTa, c - kHb, +1, z));
        const TopoDS_Vertex tipR = vertex(involute(kTa, c + kHb, -1, z));
        const TopoDS_Vertex baseR = vertex(polar(kRb, c + kHb, z));
        const TopoDS_Vertex rootR = vertex(polar(kRf, c + kHb, z));
        const TopoDS_Vertex next = k + 1 < kTeeth ? vertex(polar(kRf, c + pitch - kHb, z)) : start;
        wire.Add(BRepBuilderAPI_MakeEdge(rootStart, baseL).Edge());
        wire.Add(flank(c - kHb, +1, z, baseL, tipL, true));
        wire.Add(arc(kRa, c - kHb + roll(kTa), c + kHb - roll(kTa), z, tipL, tipR));
        wire.Add(flank(c + kHb, -1, z, tipR, baseR, false));
        wire.Add(BRepBuilderAPI_MakeEdge(baseR, rootR).Edge());
        wire.Add(arc(kRf, c + kHb, c + pitch - kHb, z, rootR, next));
        rootStart = next;
    }
    return wire.Wire();
}

}  // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr,
                     "usage: make_step OUT.step   (the gear die of geometries/die_gear.scad)\n");
        return 2;
    }
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));

    // The cavity: the profile extruded from the die floor to the table top exactly. (The .scad
    // overshoots by 1 mm for a clean mesh Boolean; here that would make OpenCASCADE intersect
    // the flanks with the top plane and approximate the section curves by long B-splines. Flush,
    // the top face is split by the prism's own edges.)
    const TopoDS_Face floor = BRepBuilderAPI_MakeFace(profile(-kDepth), Standard_True).Face();
    const TopoDS_Shape cavity = BRepPrimAPI_MakePrism(floor, gp_Vec(0, 0, kDepth)).Shape();
    const TopoDS_Shape table =
        BRepPrimAPI_MakeBox(gp_Pnt(-kTable[0] / 2, -kTable[1] / 2, -kTable[2]), kTable[0],
                            kTable[1], kTable[2])
            .Shape();
    BRepAlgoAPI_Cut cut(table, cavity);
    if (!cut.IsDone()) {
        std::fprintf(stderr, "make_step: the Boolean cut failed\n");
        return 1;
    }
    const TopoDS_Shape die = cut.Shape();
    int solids = 0, faces = 0;
    for (TopExp_Explorer e(die, TopAbs_SOLID); e.More(); e.Next()) ++solids;
    for (TopExp_Explorer e(die, TopAbs_FACE); e.More(); e.Next()) ++faces;
    if (solids != 1 || !BRepCheck_Analyzer(die).IsValid()) {
        std::fprintf(stderr, "make_step: the die is not one valid solid (%d solids)\n", solids);
        return 1;
    }
    GProp_GProps volume;
    BRepGProp::VolumeProperties(die, volume);

    // Through an XDE document, so that the product is named "die_gear" (mesh2sdf --solid
    // die_gear) rather than after the translator.
    Handle(TDocStd_Document) document;
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", document);
    const TDF_Label part = XCAFDoc_DocumentTool::ShapeTool(document->Main())->AddShape(die, false);
    TDataStd_Name::Set(part, "die_gear");

    STEPControl_Controller::Init();
    Interface_Static::SetCVal("write.step.unit", "MM");
    Interface_Static::SetCVal("write.step.schema", "AP214IS");
    // 3D curves only: readers rebuild the curves on the surfaces (exact on planes and
    // extrusions), and the file is half the size.
    Interface_Static::SetIVal("write.surfacecurve.mode", 0);
    STEPCAFControl_Writer writer;
    if (!writer.Transfer(document, STEPControl_ManifoldSolidBrep)) {
        std::fprintf(stderr, "make_step: the STEP transfer failed\n");
        return 1;
    }
    // A fixed header: the file changes only when the geometry does.
    APIHeaderSection_MakeHeader header(writer.ChangeWriter().Model());
    header.SetName(new TCollection_HAsciiString("die_gear.step"));
    header.SetTimeStamp(new TCollection_HAsciiString("2024-01-01T00:00:00"));
    header.SetAuthorValue(1, new TCollection_HAsciiString("sdfdem geometries/make_step"));
    header.SetOrganizationValue(1, new TCollection_HAsciiString("sdfdem"));
    header.SetOriginatingSystem(new TCollection_HAsciiString("sdfdem make_step (OpenCASCADE)"));
    const bool written = writer.Write(argv[1]) == IFSelect_RetDone;
    XCAFApp_Application::GetApplication()->Close(document);  // OCAF documents hold cycles
    if (!written) {
        std::fprintf(stderr, "make_step: cannot write %s\n", argv[1]);
        return 1;
    }
    std::printf(
        "%s: gear die, %d faces, volume %.4f mm³ (cavity %.4f mm³), involute flanks within "
        "%.2g mm of the exact curve\n",
        argv[1], faces, volume.Mass(), kTable[0] * kTable[1] * kTable[2] - volume.Mass(),
        involuteError);
    return 0;
}
