// STEP and IGES in mesh2sdf (docs/mesh2sdf.md). Solids are built with the OpenCASCADE API and
// written with its own STEP and IGES writers; mesh2sdf converts them as a user runs it, and the
// grid is compared with the analytic signed distance of the solid — not of its tessellation —
// within the chord error mesh2sdf reports + 1e-3 voxel. Then units (inch against mm), bad files and
// an assembly with an open shell, and the gear die's STEP against its STL.
#include <gtest/gtest.h>

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeEdge.hxx>
#include <BRepBuilderAPI_MakeVertex.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepExtrema_DistShapeShape.hxx>
#include <BRepGProp.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRep_Builder.hxx>
#include <GProp_GProps.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Shell.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Ax2.hxx>
#include <gp_Circ.hxx>

#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mesh/cad_format.h"
#include "sdfgrid/grid_validation.h"
#include "test_meshes.h"
#include "tool_run.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using nlohmann::json;
using test::ToolRun;

const fs::path kGeometries = fs::path(SDFDEM_SOURCE_DIR) / "geometries";

ToolRun mesh2sdf(const std::string& args, const fs::path& dir) {
    return test::runTool("mesh2sdf", args, dir);
}

bool contains(const std::string& text, const std::string& part) {
    return text.find(part) != std::string::npos;
}

// ---- the parts, built with OpenCASCADE -----------------------------------------------------

// OpenCASCADE's writers report on stdout; the test log needs none of it.
void quietOpenCascade() {
    static const bool done = [] {
        Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
        STEPControl_Controller::Init();
        IGESControl_Controller::Init();
        return true;
    }();
    (void)done;
}

// Off the voxel lattice, so that no face lies on a plane of voxel centres.
const Vector3d kOffset(0.13, 0.21, 0.17);

TopoDS_Shape moved(const TopoDS_Shape& shape, const Vector3d& by) {
    gp_Trsf t;
    t.SetTranslation(gp_Vec(by.x(), by.y(), by.z()));
    return BRepBuilderAPI_Transform(shape, t, Standard_True).Shape();
}

// A die plate [−a, a] × [−b, b] × [−c, 0] with a cylindrical pocket of radius R, depth d, open to
// the top, at `offset`; lengths in whatever unit the part is drawn in.
struct PocketedBox {
    double a = 20, b = 15, c = 10, radius = 8, depth = 6;
    Vector3d offset = kOffset;

    TopoDS_Shape shape() const {
        const TopoDS_Shape box = BRepPrimAPI_MakeBox(gp_Pnt(-a, -b, -c), 2 * a, 2 * b, c).Shape();
        // Through the top by one unit, for a clean Boolean.
        const TopoDS_Shape cylinder =
            BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, -depth), gp_Dir(0, 0, 1)), radius,
                                     depth + 1)
                .Shape();
        return moved(BRepAlgoAPI_Cut(box, cylinder).Shape(), offset);
    }

    // The exact signed distance of the solid S = box \ pocket (negative inside).
    //  - Inside S, the nearest point of the complement is on the box's outside or on the pocket
    //    P = {r ≤ R, z ≥ −d} (its cap above the table is never the nearest part), so
    //    φ = max(box φ, −dist(P)) holds exactly there.
    //  - Outside S, S = B₁ ∪ B₂ with B₁ = (rectangle \ disc) × [−c, 0] and B₂ = rectangle ×
    //    [−c, −d], and the distance to a product of sets is the root of the sum of the squared
    //    distances to the factors; the disc lies inside the rectangle, so the distance to
    //    rectangle \ disc is the rectangle's outside it and R − r inside the disc.
    double sdf(const Vector3d& world) const {
        const Vector3d p = world - offset;
        const double r = std::hypot(p.x(), p.y());
        const double boxPhi = test::boxSdf(p, Vector3d(-a, -b, -c), Vector3d(a, b, 0));
        const bool inPocket = r < radius && p.z() > -depth;
        if (boxPhi <= 0 && !inPocket) {
            const double qr = r - radius, qz = -depth - p.z();
            const double toPocket = std::hypot(std::max(qr, 0.0), std::max(qz, 0.0));
            return std::max(boxPhi, -toPocket);
        }
        const double dx = std::max(std::abs(p.x()) - a, 0.0),
                     dy = std::max(std::abs(p.y()) - b, 0.0);
        const double toRect = std::hypot(dx, dy);
        const double toRing = toRect > 0 ? toRect : std::max(radius - r, 0.0);
        auto toInterval = [](double z, double lo, double hi) {
            return z < lo ? lo - z : (z > hi ? z - hi : 0.0);
        };
        return std::min(std::hypot(toRing, toInterval(p.z(), -c, 0)),
                        std::hypot(toRect, toInterval(p.z(), -c, -depth)));
    }
};

struct Torus {
    double major = 10, minor = 3;
    Vector3d offset = kOffset;
    TopoDS_Shape shape() const {
        return moved(BRepPrimAPI_MakeTorus(major, minor).Shape(), offset);
    }
    double sdf(const Vector3d& world) const {
        const Vector3d p = world - offset;
        return std::hypot(std::hypot(p.x(), p.y()) - major, p.z()) - minor;
    }
};

// STEP through STEPControl_Writer. The part is in millimetres (OpenCASCADE's unit); the writer
// converts it to `unit` (MM, INCH): the file's numbers are in that unit, which it declares.
void writeStep(const TopoDS_Shape& shape, const fs::path& path, const char* unit = "MM") {
    quietOpenCascade();
    ASSERT_TRUE(Interface_Static::SetCVal("write.step.unit", unit));
    STEPControl_Writer writer;
    ASSERT_EQ(writer.Transfer(shape, STEPControl_AsIs), IFSelect_RetDone);
    ASSERT_EQ(writer.Write(path.c_str()), IFSelect_RetDone);
    Interface_Static::SetCVal("write.step.unit", "MM");
}

// IGES as most CAD systems write it: trimmed surfaces (mode 0), no B-rep topology.
void writeIges(const TopoDS_Shape& shape, const fs::path& path) {
    quietOpenCascade();
    IGESControl_Writer writer("MM", 0);
    ASSERT_TRUE(writer.AddShape(shape));
    writer.ComputeModel();
    ASSERT_TRUE(writer.Write(path.c_str()));
}

// ---- runs and comparisons -------------------------------------------------------------------

json readReport(const fs::path& path) {
    return json::parse(test::slurp(path));
}

struct AnalyticComparison {
    std::size_t voxels = 0, signErrors = 0;
    double maxErrorMm = 0, chordMm = 0, voxelMm = 0;
};

// Every active voxel of the grid against the solid's exact signed distance (mm).
AnalyticComparison compareWithSolid(const fs::path& vdb, const fs::path& report,
                                    const std::function<double(const Vector3d&)>& sdfMm) {
    AnalyticComparison c;
    const json r = readReport(report);
    c.chordMm = r["cad"]["chord_error_m"].get<double>() * 1e3;
    c.voxelMm = r["grid"]["voxel_m"].get<double>() * 1e3;
    const auto grid = loadWallGrid(vdb, "").grid;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Vec3d w = grid->indexToWorld(it.getCoord());
        const double exact = sdfMm(Vector3d(w.x(), w.y(), w.z()) * 1e3);
        const double value = static_cast<double>(*it) * 1e3;
        c.maxErrorMm = std::max(c.maxErrorMm, std::abs(value - exact));
        if (std::abs(exact) > c.chordMm + 1e-3 * c.voxelMm && (value < 0) != (exact < 0))
            ++c.signErrors;
        ++c.voxels;
    }
    return c;
}

void expectMatchesSolid(const std::string& what, const AnalyticComparison& c) {
    const double tolerance = c.chordMm + 1e-3 * c.voxelMm;
    std::printf(
        "  %-32s %zu voxels: max |φ − exact| %.3e mm = %.4f voxel, chord error %.3e mm = "
        "%.4f voxel (bound %.4f voxel)\n",
        what.c_str(), c.voxels, c.maxErrorMm, c.maxErrorMm / c.voxelMm, c.chordMm,
        c.chordMm / c.voxelMm, tolerance / c.voxelMm);
    EXPECT_GT(c.voxels, 10000u) << what;
    EXPECT_GT(c.chordMm, 0.0) << what;
    EXPECT_LE(c.maxErrorMm, tolerance) << what;
    EXPECT_EQ(c.signErrors, 0u) << what;
}

// mesh2sdf on a CAD file, then the comparison; `flags` after the common ones.
AnalyticComparison convertAndCompare(const fs::path& dir, const fs::path& input,
                                     const std::string& flags,
                                     const std::function<double(const Vector3d&)>& sdfMm) {
    const fs::path vdb = dir / (input.stem().string() + ".vdb"), report = dir / "report.json";
    const ToolRun r =
        mesh2sdf(input.string() + " -o " + vdb.string() + " --report " + report.string() +
                     " --voxel 0.5mm --band 3vox --interior-band 3vox " + flags,
                 dir);
    EXPECT_EQ(r.code, 0) << r.err;
    if (r.code != 0) return {};
    EXPECT_TRUE(contains(r.out, "pseudonormal")) << r.out;  // closed: the exact sign
    return compareWithSolid(vdb, report, sdfMm);
}

// ---- 1. the solids against their analytic distance ------------------------------------------

TEST(CadImport, PocketedBoxFromStepMatchesTheSolidsExactDistance) {
    const auto dir = test::freshDirectory("cad_pocket_step");
    const PocketedBox part;
    writeStep(part.shape(), dir / "pocket.step");
    auto sdf = [&](const Vector3d& p) { return part.sdf(p); };
    expectMatchesSolid("pocketed box, STEP", convertAndCompare(dir, dir / "pocket.step", "", sdf));
    // A finer tessellation follows the solid more closely, and the bound with it.
    const AnalyticComparison fine =
        convertAndCompare(dir, dir / "pocket.step", "--deflection 0.01vox", sdf);
    expectMatchesSolid("pocketed box, STEP, 0.01vox", fine);
    EXPECT_LE(fine.chordMm, 0.01 * fine.voxelMm);
}

TEST(CadImport, TorusFromStepMatchesTheSolidsExactDistance) {
    const auto dir = test::freshDirectory("cad_torus_step");
    const Torus part;
    writeStep(part.shape(), dir / "torus.stp");
    auto sdf = [&](const Vector3d& p) { return part.sdf(p); };
    expectMatchesSolid("torus, STEP", convertAndCompare(dir, dir / "torus.stp", "", sdf));
    expectMatchesSolid("torus, STEP, 0.01vox",
                       convertAndCompare(dir, dir / "torus.stp", "--deflection 0.01vox", sdf));
}

TEST(CadImport, PocketedBoxAndTorusFromIgesSurfacesMatchTheSolidsExactDistance) {
    const auto dir = test::freshDirectory("cad_iges");
    const PocketedBox box;
    const Torus torus;
    writeIges(box.shape(), dir / "pocket.igs");
    writeIges(torus.shape(), dir / "torus.iges");
    expectMatchesSolid("pocketed box, IGES",
                       convertAndCompare(dir, dir / "pocket.igs", "",
                                         [&](const Vector3d& p) { return box.sdf(p); }));
    const json r = readReport(dir / "report.json");
    EXPECT_EQ(r["cad"]["format"], "IGES");
    EXPECT_EQ(r["cad"]["bodies"].size(), 1u);
    EXPECT_EQ(r["cad"]["bodies"][0]["kind"], "shell");  // sewn from trimmed surfaces
    EXPECT_EQ(r["cad"]["bodies"][0]["free_edges"], 0);
    expectMatchesSolid("torus, IGES",
                       convertAndCompare(dir, dir / "torus.iges", "",
                                         [&](const Vector3d& p) { return torus.sdf(p); }));
}

// ---- 2. units -------------------------------------------------------------------------------

TEST(CadImport, StepInInchesGivesTheSameGridInMetresAsTheSamePartInMillimetres) {
    const auto dir = test::freshDirectory("cad_inch");
    // An inch part: 2 × 1.5 × 0.5 in with a Ø 0.6 in pocket 0.25 in deep, written once with
    // its numbers in inches and once in millimetres.
    PocketedBox mm;
    mm.a = 25.4, mm.b = 0.75 * 25.4, mm.c = 0.5 * 25.4, mm.radius = 0.3 * 25.4,
    mm.depth = 0.25 * 25.4;
    writeStep(mm.shape(), dir / "part_in.step", "INCH");
    writeStep(mm.shape(), dir / "part_mm.step", "MM");
    const std::string text = test::slurp(dir / "part_in.step");
    ASSERT_TRUE(contains(text, "'INCH'")) << "the writer did not declare inches";
    // The corner (−1 in, −0.75 in) moved by the offset 0.13 mm, 0.21 mm.
    ASSERT_TRUE(contains(text, "(-0.994881889764,-0.741732283465,")) << "not in inches";

    const std::string flags = " --voxel 0.5mm --band 3vox --interior-band 3vox --name part";
    const ToolRun in =
        mesh2sdf((dir / "part_in.step").string() + " -o " + (dir / "in.vdb").string() + flags, dir);
    ASSERT_EQ(in.code, 0) << in.err;
    EXPECT_TRUE(contains(in.out, "unit in")) << in.out;
    const ToolRun mmRun =
        mesh2sdf((dir / "part_mm.step").string() + " -o " + (dir / "mm.vdb").string() + flags, dir);
    ASSERT_EQ(mmRun.code, 0) << mmRun.err;

    const WallGrid a = loadWallGrid(dir / "in.vdb", ""), b = loadWallGrid(dir / "mm.vdb", "");
    EXPECT_EQ(a.contract.sourceUnit, "in");
    EXPECT_DOUBLE_EQ(a.contract.scaleToM, 0.0254);
    EXPECT_EQ(b.contract.sourceUnit, "mm");
    EXPECT_TRUE(a.grid->tree().hasSameTopology(b.grid->tree()));
    double worst = 0;
    auto acc = b.grid->getConstAccessor();
    for (auto it = a.grid->cbeginValueOn(); it; ++it)
        worst = std::max(worst, std::abs(double(*it) - double(acc.getValue(it.getCoord()))));
    const double h = 0.5e-3;
    std::printf("  inch vs mm: %zu voxels, max |Δφ| %.3e m = %.3e voxel\n",
                static_cast<std::size_t>(a.grid->activeVoxelCount()), worst, worst / h);
    EXPECT_LE(worst, 1e-3 * h);
    // And both are the solid: the inch part in millimetres is the mm part.
    expectMatchesSolid("inch part, STEP",
                       convertAndCompare(dir, dir / "part_in.step", "",
                                         [&](const Vector3d& p) { return mm.sdf(p); }));
}

TEST(CadImport, UnitOverridesTheFilesUnitWithAWarning) {
    const auto dir = test::freshDirectory("cad_unit_override");
    PocketedBox part;  // 2 in long, its numbers written in inches
    part.a = 25.4, part.b = 0.75 * 25.4, part.c = 0.5 * 25.4, part.radius = 0.3 * 25.4;
    part.depth = 0.25 * 25.4, part.offset = Vector3d::Zero();
    writeStep(part.shape(), dir / "part_in.step", "INCH");
    const ToolRun r =
        mesh2sdf((dir / "part_in.step").string() + " -o " + (dir / "p.vdb").string() +
                     " --voxel 0.05mm --unit mm --report " + (dir / "r.json").string(),
                 dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "declares its lengths in in")) << r.err;
    EXPECT_TRUE(contains(r.err, "--unit mm overrides")) << r.err;
    const json report = readReport(dir / "r.json");
    EXPECT_TRUE(report["cad"]["unit_overridden"].get<bool>());
    // Read as millimetres, the 2 in plate is 2 mm long.
    const auto& box = report["diagnosis"]["bbox_m"];
    EXPECT_NEAR(box["max"][0].get<double>() - box["min"][0].get<double>(), 2e-3, 1e-9);
    EXPECT_EQ(loadWallGrid(dir / "p.vdb", "").contract.sourceUnit, "mm");
}

// ---- 3. bad files and open shells ----------------------------------------------------------

// A file cut short or unparsable cannot be read as its format: exit 2, as any unreadable input.
TEST(CadImport, TruncatedOrBrokenFilesAreFileErrorsSayingWhat) {
    const auto dir = test::freshDirectory("cad_truncated");
    writeStep(PocketedBox().shape(), dir / "whole.step");
    const std::string whole = test::slurp(dir / "whole.step");
    for (double keep : {0.5, 0.95, 0.999}) {
        const fs::path cut = dir / "cut.step";
        std::ofstream(cut, std::ios::binary)
            << whole.substr(0, std::size_t(keep * double(whole.size())));
        const ToolRun r = mesh2sdf(cut.string() + " -o " + (dir / "cut.vdb").string(), dir);
        EXPECT_EQ(r.code, 2) << keep << ": " << r.err;
        EXPECT_TRUE(contains(r.err, "truncated STEP file")) << r.err;
        EXPECT_TRUE(contains(r.err, "export it again")) << r.err;
        EXPECT_FALSE(fs::exists(dir / "cut.vdb"));
    }
    std::printf("  truncated STEP: %s",
                mesh2sdf((dir / "cut.step").string() + " -o x.vdb", dir).err.c_str());

    // Complete but broken: a syntax error is quoted with its line.
    std::ofstream(dir / "broken.step")
        << "ISO-10303-21;\nHEADER;\nFILE_SCHEMA(('AUTOMOTIVE_DESIGN'));\n"
           "ENDSEC;\nDATA;\n#1 = CARTESIAN_POINT('',(0.,0.,0.)\n"
           "#2 = FOO(;\nENDSEC;\nEND-ISO-10303-21;\n";
    const ToolRun broken = mesh2sdf((dir / "broken.step").string() + " -o x.vdb", dir);
    EXPECT_EQ(broken.code, 2) << broken.err;
    EXPECT_TRUE(contains(broken.err, "could not be parsed as STEP: Line 8: Incorrect syntax"))
        << broken.err;
    // A truncated IGES file lacks its terminate section.
    writeIges(Torus().shape(), dir / "whole.igs");
    const std::string iges = test::slurp(dir / "whole.igs");
    std::ofstream(dir / "cut.igs", std::ios::binary) << iges.substr(0, iges.size() / 2);
    const ToolRun cutIges = mesh2sdf((dir / "cut.igs").string() + " -o x.vdb", dir);
    EXPECT_EQ(cutIges.code, 2) << cutIges.err;
    EXPECT_TRUE(contains(cutIges.err, "is a truncated IGES file")) << cutIges.err;
}

// OpenCASCADE 7.6 dereferences null handles while it makes shapes of these damaged files (the
// fuzzer's inputs, kept in its seed corpus); mesh2sdf crashed (exit 139). The fault is now an
// exception inside the transfer, and the file is refused as one that gives no shape.
TEST(CadImport, AFaultInsideOpenCascadesTransferIsBadDataNotACrash) {
    const auto dir = test::freshDirectory("cad_fault");
    const fs::path corpus = fs::path(SDFDEM_SOURCE_DIR) / "fuzz" / "corpus";
    for (const fs::path& input : {corpus / "mesh_step" / "occt_null_handle_1.step",
                                  corpus / "mesh_igs" / "occt_null_handle_1.igs"}) {
        const auto r = mesh2sdf(
            input.string() + " -o " + (dir / "x.vdb").string() + " --voxel 1mm --quiet", dir);
        EXPECT_EQ(r.code, 1) << input << "\n" << r.err;
        EXPECT_NE(r.err.find("mesh2sdf: error: "), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "x.vdb"));
    }
}

// A STEP edge that refers to itself made OpenCASCADE recurse until the stack ran out, while it
// read the file (mesh2sdf: exit 139). The fault handler now runs on a stack of its own, and the
// file is refused. Another damaged part gives points no triangle uses, on which CGAL's volume
// orientation read past its halfedges; that part now converts.
TEST(CadImport, AStepEdgeThatRefersToItselfIsBadDataNotACrash) {
    const auto dir = test::freshDirectory("cad_recursion");
    const fs::path corpus = fs::path(SDFDEM_SOURCE_DIR) / "fuzz" / "corpus" / "mesh_step";
    const auto refused = mesh2sdf((corpus / "occt_oriented_edge_recursion.step").string() + " -o " +
                                      (dir / "x.vdb").string() + " --voxel 0.5mm --quiet",
                                  dir);
    EXPECT_EQ(refused.code, 1) << refused.err;
    EXPECT_NE(refused.err.find("OpenCASCADE failed while reading it"), std::string::npos)
        << refused.err;
    EXPECT_FALSE(fs::exists(dir / "x.vdb"));
    const auto converted = mesh2sdf((corpus / "cgal_unused_points.step").string() + " -o " +
                                        (dir / "y.vdb").string() + " --voxel 0.5mm --quiet",
                                    dir);
    EXPECT_EQ(converted.code, 0) << converted.err;
    EXPECT_TRUE(fs::exists(dir / "y.vdb"));
}

TEST(CadImport, IgesWithOnlyCurvesIsInputErrorSayingSo) {
    const auto dir = test::freshDirectory("cad_curves");
    quietOpenCascade();
    IGESControl_Writer writer("MM", 0);
    writer.AddShape(BRepBuilderAPI_MakeEdge(gp_Circ(gp_Ax2(), 5.0)).Edge());
    writer.AddShape(BRepBuilderAPI_MakeEdge(gp_Pnt(0, 0, 0), gp_Pnt(10, 2, 3)).Edge());
    writer.ComputeModel();
    ASSERT_TRUE(writer.Write((dir / "curves.igs").c_str()));
    const ToolRun r =
        mesh2sdf((dir / "curves.igs").string() + " -o " + (dir / "c.vdb").string(), dir);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "holds only curves: 2 edges")) << r.err;
    EXPECT_TRUE(contains(r.err, "hint: export the part")) << r.err;
    EXPECT_FALSE(fs::exists(dir / "c.vdb"));
    std::printf("  curves-only IGES: %s", r.err.c_str());
}

// An assembly (XDE: named products, one placed by a transform): a closed base plate and a lid
// that is only an open shell (a box missing its top face).
void writeAssemblyWithOpenShell(const fs::path& path) {
    quietOpenCascade();
    const TopoDS_Shape base = PocketedBox().shape();
    const TopoDS_Shape lidSolid = BRepPrimAPI_MakeBox(gp_Pnt(-10, -10, 0), 20, 20, 4).Shape();
    TopoDS_Shell lid;
    BRep_Builder builder;
    builder.MakeShell(lid);
    for (TopExp_Explorer e(lidSolid, TopAbs_FACE); e.More(); e.Next()) {
        GProp_GProps props;
        BRepGProp::SurfaceProperties(e.Current(), props);
        if (props.CentreOfMass().Z() < 3.9) builder.Add(lid, e.Current());  // all but the top
    }
    Handle(TDocStd_Document) doc;
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
    const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    const TDF_Label assembly = shapes->NewShape();
    TDataStd_Name::Set(assembly, "die assembly");
    const TDF_Label baseLabel = shapes->AddShape(base, false);
    TDataStd_Name::Set(baseLabel, "base plate");
    const TDF_Label lidLabel = shapes->AddShape(lid, false);
    TDataStd_Name::Set(lidLabel, "lid");
    shapes->AddComponent(assembly, baseLabel, TopLoc_Location());
    gp_Trsf up;
    up.SetTranslation(gp_Vec(0, 0, 30));
    shapes->AddComponent(assembly, lidLabel, TopLoc_Location(up));
    shapes->UpdateAssemblies();
    STEPCAFControl_Writer writer;
    const bool transferred = writer.Transfer(doc, STEPControl_AsIs);
    const bool written = transferred && writer.Write(path.c_str()) == IFSelect_RetDone;
    XCAFApp_Application::GetApplication()->Close(doc);  // OCAF documents hold cycles
    ASSERT_TRUE(written);
}

TEST(CadImport, AssemblyWithAnOpenShellIsDiagnosedAndChosenByName) {
    const auto dir = test::freshDirectory("cad_assembly");
    const fs::path step = dir / "assembly.step";
    writeAssemblyWithOpenShell(step);
    const std::string out = " -o " + (dir / "a.vdb").string() + " --voxel 1mm";

    // All bodies: the open lid is named with its free edges, the sign is the winding number.
    const ToolRun all = mesh2sdf(step.string() + out, dir);
    ASSERT_EQ(all.code, 0) << all.err;
    EXPECT_TRUE(contains(all.out, "body 1 (solid 'base plate'): 8 faces, closed")) << all.out;
    EXPECT_TRUE(contains(all.out, "body 2 (shell 'lid'): 5 faces, open (4 free edges)")) << all.out;
    EXPECT_TRUE(contains(all.err, "body 2 (shell 'lid') is not closed: 4 free edges")) << all.err;
    EXPECT_TRUE(contains(all.err, "boundary edges")) << all.err;
    EXPECT_TRUE(contains(all.out, "sign               winding")) << all.out;
    const std::size_t at = all.err.find("warning: body 2");
    std::printf("  assembly with an open shell (exit %d): %s\n", all.code,
                all.err.substr(at, all.err.find('\n', at) - at).c_str());

    // By name: the closed base plate alone gets the exact sign and no warning.
    const ToolRun base = mesh2sdf(step.string() + out + " --solid 'base plate'", dir);
    ASSERT_EQ(base.code, 0) << base.err;
    EXPECT_TRUE(contains(base.out, "pseudonormal")) << base.out;
    EXPECT_FALSE(contains(base.err, "warning")) << base.err;
    EXPECT_TRUE(contains(base.out, "(not used: --solid)")) << base.out;
    // By number.
    const ToolRun lid =
        mesh2sdf(step.string() + out + " --solid 2 --report " + (dir / "r.json").string(), dir);
    ASSERT_EQ(lid.code, 0) << lid.err;
    EXPECT_TRUE(contains(lid.out, "winding")) << lid.out;
    const json r = readReport(dir / "r.json");
    EXPECT_NEAR(r["diagnosis"]["bbox_m"]["max"][2].get<double>(), 0.034, 1e-9);  // placed 30 mm up
    EXPECT_FALSE(r["cad"]["bodies"][0]["used"].get<bool>());
    EXPECT_TRUE(r["cad"]["bodies"][1]["used"].get<bool>());

    const ToolRun unknown = mesh2sdf(step.string() + out + " --solid bolt", dir);
    EXPECT_EQ(unknown.code, 1);
    EXPECT_TRUE(contains(unknown.err,
                         "no body of that name; its bodies are body 1 (solid 'base "
                         "plate'), body 2 (shell 'lid')"))
        << unknown.err;
    const ToolRun third = mesh2sdf(step.string() + out + " --solid 3", dir);
    EXPECT_EQ(third.code, 1);
    EXPECT_TRUE(contains(third.err, "has 2 bodies")) << third.err;
}

TEST(CadImport, FormatIsChosenByContentAndBadFlagsAreUsageErrors) {
    const auto dir = test::freshDirectory("cad_content");
    writeStep(Torus().shape(), dir / "torus.step");
    fs::copy_file(dir / "torus.step", dir / "torus.txt");
    const ToolRun txt = mesh2sdf(
        (dir / "torus.txt").string() + " -o " + (dir / "t.vdb").string() + " --voxel 0.5mm", dir);
    EXPECT_EQ(txt.code, 0) << txt.err;
    EXPECT_TRUE(contains(txt.out, "(STEP ")) << txt.out;
    // An STL named .step is not read as anything.
    test::writeAsciiStl(dir / "box.step", test::makeBox(Vector3d(0, 0, 0), Vector3d(1, 1, 1)));
    const ToolRun stl =
        mesh2sdf((dir / "box.step").string() + " -o " + (dir / "b.vdb").string(), dir);
    EXPECT_EQ(stl.code, 2) << stl.err;
    EXPECT_TRUE(contains(stl.err, "is named like a STEP file but is not one")) << stl.err;

    const std::string step =
        (dir / "torus.step").string() + " -o " + (dir / "t.vdb").string() + " --voxel 0.5mm";
    for (const char* bad : {"--angular-deflection 20", "--deflection 0vox", "--deflection -1mm",
                            "--max-chord-error fast", "--mesh torus"}) {
        const ToolRun r = mesh2sdf(step + " " + bad, dir);
        EXPECT_EQ(r.code, 2) << bad << ": " << r.err;
    }
    test::writeObj(dir / "box.obj", test::makeBox(Vector3d(0, 0, 0), Vector3d(4, 4, 4)));
    const ToolRun s = mesh2sdf(
        (dir / "box.obj").string() + " -o " + (dir / "b.vdb").string() + " --solid 1", dir);
    EXPECT_EQ(s.code, 2) << s.err;
    EXPECT_TRUE(contains(s.err, "--solid chooses a body of a STEP or IGES file")) << s.err;
}

TEST(CadImport, ChordErrorAboveTheLimitWarnsWhichFlagToChange) {
    const auto dir = test::freshDirectory("cad_chord");
    writeStep(Torus().shape(), dir / "torus.step");
    const ToolRun r = mesh2sdf((dir / "torus.step").string() + " -o " + (dir / "t.vdb").string() +
                                   " --voxel 0.5mm --deflection 1vox",
                               dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "more than the 0.05 mm (0.1 voxel) --max-chord-error allows"))
        << r.err;
    EXPECT_TRUE(contains(r.err, "lower --deflection (now 1vox) to 0.1vox or less")) << r.err;
    const ToolRun ok = mesh2sdf((dir / "torus.step").string() + " -o " + (dir / "t.vdb").string() +
                                    " --voxel 0.5mm --deflection 1vox --max-chord-error 1vox",
                                dir);
    EXPECT_FALSE(contains(ok.err, "warning")) << ok.err;
}

TEST(CadImport, OutputDoesNotDependOnTheThreadCount) {
    const auto dir = test::freshDirectory("cad_threads");
    writeStep(Torus().shape(), dir / "torus.step");
    for (int threads : {1, 2}) {
        const ToolRun r = mesh2sdf((dir / "torus.step").string() + " -o " +
                                       (dir / ("t" + std::to_string(threads) + ".vdb")).string() +
                                       " --voxel 0.5mm --threads " + std::to_string(threads),
                                   dir);
        ASSERT_EQ(r.code, 0) << r.err;
    }
    const auto a = loadWallGrid(dir / "t1.vdb", "").grid, b = loadWallGrid(dir / "t2.vdb", "").grid;
    ASSERT_TRUE(a->tree().hasSameTopology(b->tree()));
    auto acc = b->getConstAccessor();
    for (auto it = a->cbeginValueOn(); it; ++it) ASSERT_EQ(*it, acc.getValue(it.getCoord()));
}

// ---- sdfcheck --mesh PART.step ----------------------------------------------------------------

TEST(CadImport, SdfcheckTessellatesTheStepAsMesh2sdfDidAndPasses) {
    const auto dir = test::freshDirectory("cad_sdfcheck");
    writeStep(PocketedBox().shape(), dir / "pocket.step");
    const fs::path vdb = dir / "pocket.vdb";
    ASSERT_EQ(mesh2sdf((dir / "pocket.step").string() + " -o " + vdb.string() +
                           " --voxel 0.5mm --band 3vox --deflection 0.02vox",
                       dir)
                  .code,
              0);
    const ToolRun c =
        test::runTool("sdfcheck", vdb.string() + " --mesh " + (dir / "pocket.step").string(), dir);
    EXPECT_EQ(c.code, 0) << c.out << c.err;
    EXPECT_TRUE(contains(c.out, "distance error                     pass")) << c.out;
    EXPECT_TRUE(contains(c.out, "STEP tessellated with deflection 1e-05 m")) << c.out;
    // Another tessellation is another mesh: the grid is exact for the one it was made from.
    const ToolRun other = test::runTool(
        "sdfcheck",
        vdb.string() + " --mesh " + (dir / "pocket.step").string() + " --deflection 0.2vox", dir);
    EXPECT_EQ(other.code, 1) << other.out;
}

// ---- 4. the gear die as a real solid --------------------------------------------------------

// The STL's chord error against the real gear: the largest distance from the STL's profile
// polygon (die_gear_profile.csv, corners on the curves) to the STEP solid's surfaces, sampled
// along every segment.
double stlChordErrorMm(const TopoDS_Shape& die) {
    std::ifstream csv(kGeometries / "die_gear_profile.csv");
    std::vector<gp_Pnt> profile;
    double x, y;
    char comma;
    while (csv >> x >> comma >> y) profile.emplace_back(x, y, -6.0);  // mid-depth of the cavity
    EXPECT_EQ(profile.size(), 336u);
    TopoDS_Compound faces;
    BRep_Builder builder;
    builder.MakeCompound(faces);
    for (TopExp_Explorer e(die, TopAbs_FACE); e.More(); e.Next()) builder.Add(faces, e.Current());
    double worst = 0;
    for (std::size_t i = 0; i < profile.size(); ++i) {
        const gp_Pnt& a = profile[i];
        const gp_Pnt& b = profile[(i + 1) % profile.size()];
        for (double s : {0.25, 0.5, 0.75}) {
            const gp_Pnt p(a.XYZ() * (1 - s) + b.XYZ() * s);
            BRepExtrema_DistShapeShape d(BRepBuilderAPI_MakeVertex(p).Vertex(), faces);
            if (d.IsDone()) worst = std::max(worst, d.Value());
        }
    }
    return worst;
}

TopoDS_Shape readStepShape(const fs::path& path) {
    quietOpenCascade();
    STEPControl_Reader reader;
    EXPECT_EQ(reader.ReadFile(path.c_str()), IFSelect_RetDone);
    reader.TransferRoots();
    return reader.OneShape();
}

double volumeOf(const TopoDS_Shape& shape) {
    GProp_GProps props;
    BRepGProp::VolumeProperties(shape, props);
    return props.Mass();
}

TEST(CadImport, GearDieStepIsTheShippedGeneratorsSolid) {
    const auto dir = test::freshDirectory("cad_gear_make");
    const ToolRun r = test::runTool("make_step", (dir / "die_gear.step").string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const TopoDS_Shape made = readStepShape(dir / "die_gear.step");
    const TopoDS_Shape shipped = readStepShape(kGeometries / "die_gear.step");
    EXPECT_NEAR(volumeOf(shipped), volumeOf(made), 1e-6 * volumeOf(made))
        << "geometries/die_gear.step is stale: run build/bin/make_step geometries/die_gear.step";
    int solids = 0;
    for (TopExp_Explorer e(shipped, TopAbs_SOLID); e.More(); e.Next()) ++solids;
    EXPECT_EQ(solids, 1);
    // The true gear holds a little more than the STL's inscribed polygon (330.96 mm² × 12).
    const double cavity = 140.0 * 60 * 20 - volumeOf(shipped);
    EXPECT_GT(cavity, 3971.5);
    EXPECT_LT(cavity, 3971.5 * 1.002);
}

TEST(CadImport, GearDieFromStepAgreesWithTheStlGridWithinTheStlsChordError) {
    const auto dir = test::freshDirectory("cad_gear");
    const fs::path step = kGeometries / "die_gear.step", stl = kGeometries / "die_gear.stl";
    const double h = 0.5e-3;  // coarse voxels: the comparison is per voxel, fine ones add nothing
    const std::string flags = " --voxel 0.5mm --band 1mm --interior-band 1mm --name die";
    const auto start = std::chrono::steady_clock::now();
    const ToolRun s = mesh2sdf(step.string() + " -o " + (dir / "step.vdb").string() + flags +
                                   " --deflection 0.001mm --report " + (dir / "step.json").string(),
                               dir);
    ASSERT_EQ(s.code, 0) << s.err;
    EXPECT_FALSE(contains(s.err, "warning")) << s.err;
    EXPECT_TRUE(contains(s.out, "body 1 (solid 'die_gear'): 79 faces, closed")) << s.out;
    EXPECT_TRUE(contains(s.out, "pseudonormal")) << s.out;
    const ToolRun t = mesh2sdf(stl.string() + " -o " + (dir / "stl.vdb").string() + flags, dir);
    ASSERT_EQ(t.code, 0) << t.err;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    const double stepChordMm =
        readReport(dir / "step.json")["cad"]["chord_error_m"].get<double>() * 1e3;
    // The CSV's 6 significant digits move the polygon by up to 5e-6 mm.
    const double stlChordMm = stlChordErrorMm(readStepShape(step)) + 1e-5;
    const auto a = loadWallGrid(dir / "step.vdb", "").grid,
               b = loadWallGrid(dir / "stl.vdb", "").grid;
    auto acc = b->getConstAccessor();
    double worst = 0;
    std::size_t common = 0;
    for (auto it = a->cbeginValueOn(); it; ++it) {
        if (!acc.isValueOn(it.getCoord())) continue;
        ++common;
        worst = std::max(worst, std::abs(double(*it) - double(acc.getValue(it.getCoord()))));
    }
    const double boundMm = stlChordMm + stepChordMm + 1e-3 * h * 1e3;
    std::printf(
        "  gear die: STL chord error %.4f mm, STEP chord error %.4f mm; %zu common voxels, "
        "max |φ_step − φ_stl| %.4f mm (bound %.4f mm); both runs %.1f s\n",
        stlChordMm, stepChordMm, common, worst * 1e3, boundMm, seconds);
    EXPECT_GT(common, 300000u);
    EXPECT_GT(stlChordMm, 0.003);  // it is measured, not assumed
    EXPECT_LE(worst * 1e3, boundMm);
}

}  // namespace
}  // namespace sdfdem
