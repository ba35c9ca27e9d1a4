#include "mesh/cad_import.h"

#include <BRepAdaptor_Curve.hxx>
#include <BRepBndLib.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedDataMapOfShapeListOfShape.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/length_spec.h"
#include "mesh/cad_reader.h"
#include "mesh/cad_tessellation.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Edges that bound one face of the body only (seams and degenerate edges excepted): where the
// body is open. One of them is sampled at its middle for the message.
std::size_t countFreeEdges(const TopoDS_Shape& body, gp_Pnt& sample) {
    TopTools_IndexedDataMapOfShapeListOfShape edgeFaces;
    TopExp::MapShapesAndAncestors(body, TopAbs_EDGE, TopAbs_FACE, edgeFaces);
    std::size_t free = 0;
    for (int i = 1; i <= edgeFaces.Extent(); ++i) {
        const TopoDS_Edge& edge = TopoDS::Edge(edgeFaces.FindKey(i));
        if (BRep_Tool::Degenerated(edge)) continue;
        const TopTools_ListOfShape& faces = edgeFaces.FindFromIndex(i);
        const TopoDS_Shape& firstFace = faces.First();
        bool oneFace = true;
        for (const TopoDS_Shape& f : faces) oneFace = oneFace && f.IsSame(firstFace);
        if (!oneFace || BRep_Tool::IsClosed(edge, TopoDS::Face(firstFace))) continue;
        if (free++ == 0 && BRep_Tool::IsGeometric(edge)) {
            const BRepAdaptor_Curve curve(edge);
            sample = curve.Value(0.5 * (curve.FirstParameter() + curve.LastParameter()));
        }
    }
    return free;
}

bool allDigits(const std::string& s) {
    return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
        return std::isdigit(static_cast<unsigned char>(c));
    });
}

std::string listBodies(const std::vector<CadBody>& bodies) {
    std::string s;
    for (const auto& b : bodies) s += (s.empty() ? "" : ", ") + b.label();
    return s;
}

// Marks the bodies --solid chooses: all, one by number, or every body of a name.
void chooseBodies(const fs::path& path, const std::string& solid, std::vector<CadBody>& bodies) {
    if (solid.empty()) {
        for (auto& b : bodies) b.used = true;
        return;
    }
    if (allDigits(solid)) {
        const unsigned long n = std::stoul(solid);
        if (n < 1 || n > bodies.size()) {
            throw InputError(fmt::format("--solid {}: '{}' has {} bodies: {}", solid, path.string(),
                                         bodies.size(), listBodies(bodies)),
                             fmt::format("give a number from 1 to {}, or a name", bodies.size()));
        }
        bodies[n - 1].used = true;
        return;
    }
    bool any = false;
    for (auto& b : bodies) {
        b.used = b.name == solid || b.itemName == solid;
        any = any || b.used;
    }
    if (!any) {
        throw InputError(
            fmt::format("--solid '{}': '{}' has no body of that name; its bodies are {}", solid,
                        path.string(), listBodies(bodies)),
            "give one of those names or numbers, or omit --solid to merge all");
    }
}

// A file without a surface has no distance to take: say what it holds instead.
void refuseModelWithoutSurfaces(const CadModel& model, const fs::path& path, CadFormat format) {
    if (!model.bodies.empty()) return;
    if (model.curves > 0) {
        throw InputError(
            fmt::format("'{}' holds only curves: {} edges (wireframe) and no surfaces or "
                        "solids, so there is no surface to take a distance to",
                        path.string(), model.curves),
            fmt::format("export the part from its CAD tool as a solid or as surfaces ({})",
                        format == CadFormat::Iges ? "IGES 186 manifold solid or 144 trimmed "
                                                    "surfaces, not only curves"
                                                  : "a B-rep solid or shell"));
    }
    throw InputError(fmt::format("'{}' holds no surfaces or solids", path.string()),
                     "export the part from its CAD tool as a solid or as surfaces");
}

// "mm, in": the units the file's representations declare, for messages.
std::string listUnits(const std::vector<double>& unitsMm) {
    std::string list;
    for (double mm : unitsMm) {
        const std::string name = lengthUnitName(mm);
        list += (list.empty() ? "" : ", ") + (name.empty() ? fmt::format("{:g} mm", mm) : name);
    }
    return list;
}

// The unit the file's numbers are read in, and the factor from the reader's shape coordinates
// to metres (returned). The readers give millimetres, converting each representation from its
// declared unit; an explicit unit reinterprets the file's numbers instead.
double resolveUnits(const CadModel& model, const fs::path& path, const std::string& unit,
                    ImportedCad& out) {
    CadReport& r = out.report;
    double shapeToM = 1e-3;
    const std::string unitList = listUnits(model.unitsMm);
    const bool mixed = model.unitsMm.size() > 1;
    if (model.unitsMm.size() == 1) {
        const double mm = model.unitsMm.front();
        r.fileUnit = lengthUnitName(mm);
        if (r.fileUnit.empty()) r.fileUnit = fmt::format("{:g}mm", mm);
        r.fileUnitToM = mm * 1e-3;
    } else if (mixed) {
        r.fileUnit = "mixed (" + unitList + ")";
    }
    if (unit.empty() || unit == r.fileUnit) {
        if (model.unitsMm.size() == 1) {
            out.unit = r.fileUnit;
            out.scaleToM = r.fileUnitToM;
            out.notes.push_back(
                fmt::format("unit {} ({:g} m), as the {} file declares (--unit "
                            "overrides it)",
                            r.fileUnit, r.fileUnitToM, r.format));
        } else if (mixed) {
            out.unit = "mm";
            out.scaleToM = 1e-3;
            out.notes.push_back(
                fmt::format("the file's parts declare different length units ({}); "
                            "each was converted to mm",
                            unitList));
        } else {
            out.unit = unit.empty() ? "mm" : unit;
            out.scaleToM = unitToMetres(out.unit, "--unit");
            shapeToM = out.scaleToM;  // the reader took the undeclared numbers as millimetres
            if (unit.empty())
                out.notes.push_back(
                    "the file declares no length unit: --unit mm assumed (give "
                    "--unit to override)");
        }
        return shapeToM;
    }
    if (mixed) {
        throw UsageError(fmt::format("--unit {}: '{}' declares different length units for its "
                                     "parts ({}), so one unit cannot replace them",
                                     unit, path.string(), unitList),
                         "omit --unit: each part is converted from its own unit");
    }
    const double s = unitToMetres(unit, "--unit");
    out.unit = unit;
    out.scaleToM = s;
    if (model.unitsMm.empty()) return s;
    r.unitOverridden = true;
    out.warnings.push_back(fmt::format(
        "'{}' declares its lengths in {} ({:g} m); --unit {} overrides that: the file's "
        "numbers are read as {}, which scales the part by {:g}",
        path.filename().string(), r.fileUnit, r.fileUnitToM, unit, unit, s / r.fileUnitToM));
    return s / model.unitsMm.front();
}

// The model's bodies as the report lists them: kind, names, faces, free edges.
std::vector<CadBody> describeBodies(const CadModel& model, double shapeToM) {
    std::vector<CadBody> bodies;
    for (std::size_t i = 0; i < model.bodies.size(); ++i) {
        const CadModelBody& mb = model.bodies[i];
        CadBody b;
        b.number = i + 1;
        b.kind = mb.kind;
        b.name = mb.name;
        b.itemName = mb.itemName;
        for (TopExp_Explorer e(mb.shape, TopAbs_FACE); e.More(); e.Next()) ++b.faces;
        gp_Pnt sample;
        b.freeEdges = countFreeEdges(mb.shape, sample);
        b.freeEdgeSampleM[0] = sample.X() * shapeToM;
        b.freeEdgeSampleM[1] = sample.Y() * shapeToM;
        b.freeEdgeSampleM[2] = sample.Z() * shapeToM;
        bodies.push_back(b);
    }
    return bodies;
}

// The shapes of the bodies --solid chooses, with a warning for each open one and notes on the
// choice, the ignored curves and the sewing.
std::vector<TopoDS_Shape> chosenShapes(const CadModel& model, const fs::path& path,
                                       const std::string& solid, ImportedCad& out) {
    CadReport& r = out.report;
    chooseBodies(path, solid, r.bodies);
    std::vector<TopoDS_Shape> chosen;
    for (const auto& b : r.bodies) {
        if (!b.used) continue;
        chosen.push_back(model.bodies[b.number - 1].shape);
        r.faces += b.faces;
        if (b.freeEdges > 0) {
            out.warnings.push_back(fmt::format(
                "{} is not closed: {} free edges (bounding one face only), e.g. at ({:.6g}, "
                "{:.6g}, {:.6g}) m; it is diagnosed like any open mesh",
                b.label(), b.freeEdges, b.freeEdgeSampleM[0], b.freeEdgeSampleM[1],
                b.freeEdgeSampleM[2]));
        }
    }
    if (!solid.empty()) {
        std::string usedList;
        for (const auto& b : r.bodies)
            if (b.used) usedList += (usedList.empty() ? "" : ", ") + b.label();
        out.notes.push_back(fmt::format("--solid {}: {}", solid, usedList));
    }
    if (model.curves > 0)
        out.notes.push_back(
            fmt::format("{} curves outside any face ignored (they bound no volume)", model.curves));
    if (model.sewingToleranceMm > 0)
        out.notes.push_back(
            fmt::format("IGES faces sewn into shells within {:g} mm", model.sewingToleranceMm));
    return chosen;
}

// The exact extent of the shapes (from the surfaces, not a tessellation), metres.
BoundingBox exactBox(const std::vector<TopoDS_Shape>& shapes, double shapeToM,
                     const fs::path& path) {
    BRep_Builder builder;
    TopoDS_Compound all;
    builder.MakeCompound(all);
    for (const auto& s : shapes) builder.Add(all, s);
    Bnd_Box box;
    try {
        BRepBndLib::AddOptimal(all, box, Standard_False, Standard_False);
    } catch (const Standard_Failure& e) {
        throw InputError(fmt::format("'{}': the bounding box of its surfaces failed ({})",
                                     path.string(), e.GetMessageString()),
                         "the file's geometry is broken; repair it in its CAD tool");
    }
    if (box.IsVoid())
        throw InputError(fmt::format("'{}': its surfaces have no extent", path.string()));
    double x0, y0, z0, x1, y1, z1;
    box.Get(x0, y0, z0, x1, y1, z1);
    BoundingBox out;
    out.extend(Eigen::Vector3d(x0, y0, z0) * shapeToM);
    out.extend(Eigen::Vector3d(x1, y1, z1) * shapeToM);
    return out;
}

// The chord error allowed (metres) for parts within `box`, checked with the angular deflection.
double checkedLinearDeflection(const CadImportOptions& options, const BoundingBox& box) {
    const double deflectionM =
        options.linearDeflection ? options.linearDeflection(box) : box.extent().maxCoeff() / 2000.0;
    if (!(deflectionM > 0) || !std::isfinite(deflectionM)) {
        throw UsageError(fmt::format("--deflection: the chord error allowed must be positive, not "
                                     "{:g} m",
                                     deflectionM),
                         "give a length, e.g. --deflection 0.005mm, or voxels, 0.1vox");
    }
    // A curve of length L needs about L / √(8 r δ) segments: below 1e-7 of the part's extent
    // the tessellation would run to billions of triangles.
    const double extentM = box.extent().maxCoeff();
    if (deflectionM < 1e-7 * extentM) {
        throw UsageError(fmt::format("--deflection {:g} m is below 1e-7 of the part's extent "
                                     "({:g} m): the tessellation would not fit in memory",
                                     deflectionM, extentM),
                         "the grid cannot resolve it anyway: use 0.01vox to 0.1vox");
    }
    if (!(options.angularDeflectionRad > 0) || !std::isfinite(options.angularDeflectionRad)) {
        throw UsageError(fmt::format("--angular-deflection must be positive, not {:g} rad",
                                     options.angularDeflectionRad),
                         "give an angle, e.g. --angular-deflection 20deg");
    }
    return deflectionM;
}

// The chosen shapes tessellated under the report's deflections into out.mesh, with the chord
// error achieved and a warning for faces that could not be tessellated.
void tessellate(const std::vector<TopoDS_Shape>& chosen, double shapeToM, const fs::path& path,
                ImportedCad& out) {
    CadReport& r = out.report;
    const auto start = std::chrono::steady_clock::now();
    CadTessellation t;
    try {
        t = tessellateBodies(chosen, r.linearDeflectionM / shapeToM, r.angularDeflectionRad,
                             shapeToM);
    } catch (const Standard_Failure& e) {
        throw InputError(fmt::format("'{}': OpenCASCADE failed to tessellate it ({}: {})",
                                     path.string(), e.DynamicType()->Name(), e.GetMessageString()),
                         "the file's geometry is broken; repair it in its CAD tool");
    }
    r.tessellateSeconds = secondsSince(start);
    r.chordErrorM = t.chordError * shapeToM;
    r.failedFaces = t.failedFaces;
    r.collapsedTriangles = t.collapsedTriangles;
    if (t.failedFaces > 0) {
        out.warnings.push_back(
            fmt::format("{} of {} faces could not be tessellated: the mesh has "
                        "holes where they were",
                        t.failedFaces, t.faces));
    }
    if (t.mesh.triangles.empty()) {
        throw InputError(
            fmt::format("'{}': none of its {} faces could be tessellated", path.string(), t.faces),
            "the file's surfaces are broken; repair them in the CAD tool");
    }
    out.mesh = std::move(t.mesh);
}

ImportedCad importCadUnguarded(const fs::path& path, CadFormat format, const std::string& unit,
                               const CadImportOptions& options) {
    const auto start = std::chrono::steady_clock::now();
    ImportedCad out;
    CadReport& r = out.report;
    r.format = cadFormatName(format);
    const CadModel model = readCadModel(path, format);
    r.schema = model.schema;
    r.originatingSystem = model.originatingSystem;
    r.curves = model.curves;
    refuseModelWithoutSurfaces(model, path, format);

    const double shapeToM = resolveUnits(model, path, unit, out);
    r.bodies = describeBodies(model, shapeToM);
    const std::vector<TopoDS_Shape> chosen = chosenShapes(model, path, options.solid, out);
    // The exact extent sizes the default deflection.
    r.exactBoxM = exactBox(chosen, shapeToM, path);
    r.readSeconds = secondsSince(start);

    r.linearDeflectionM = checkedLinearDeflection(options, r.exactBoxM);
    r.angularDeflectionRad = options.angularDeflectionRad;
    tessellate(chosen, shapeToM, path, out);
    return out;
}

}  // namespace

ImportedCad importCad(const fs::path& path, CadFormat format, const std::string& unit,
                      const CadImportOptions& options) {
    try {
        return importCadUnguarded(path, format, unit, options);
    } catch (const Standard_Failure& e) {
        // Whatever else OpenCASCADE throws on geometry it cannot handle.
        throw InputError(fmt::format("'{}': OpenCASCADE failed on its geometry ({}: {})",
                                     path.string(), e.DynamicType()->Name(), e.GetMessageString()),
                         "the file's geometry is broken; repair it in its CAD tool");
    }
}

}  // namespace sdfdem
