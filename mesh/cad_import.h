// Reading industrial CAD — STEP (AP203/AP214/AP242) and IGES — through OpenCASCADE, and
// tessellating its exact surfaces under a stated chord error, into the same TriangleMesh every
// other input becomes. This header has no OpenCASCADE types: mesh_import.cpp calls it when the
// build has OpenCASCADE (SDFDEM_HAVE_OPENCASCADE), and otherwise says how to get it.
//
// - Units come from the file (STEP: the length unit of each representation context; IGES: the
//   global section's unit flag). An explicit unit overrides them, with a warning when it
//   differs: the file's numbers are then read in that unit.
// - Bodies: every solid, every shell outside a solid, the faces outside any shell (one body).
//   All are merged, or one is chosen by number (1-based) or by name (STEP product or body
//   name; every body of that name). IGES surfaces are sewn into shells first (IGES carries no
//   topology); an open shell stays open and is reported by name with its free edges.
// - Tessellation: BRepMesh_IncrementalMesh with the given linear deflection (the chord error
//   allowed, absolute) and angular deflection, sequentially (the triangles do not depend on the
//   thread count). Faces are welded through the B-rep's shared edges, not by coordinates, so a
//   closed shell gives a closed mesh. The achieved chord error is the largest deflection
//   BRepMesh measured on the curved faces and edges (planar faces and straight edges have none).
//
// Example:
//   CadImportOptions o;
//   o.linearDeflection = [](const BoundingBox& box) { return box.extent().maxCoeff() / 2000; };
//   ImportedCad cad = importCad("die.step", CadFormat::Step, "", o);   // cad.mesh in metres
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "mesh/cad_format.h"
#include "mesh/triangle_mesh.h"

namespace sdfdem {

struct CadImportOptions {
    std::string solid;  ///< empty: every body; "N" (1-based) or a name
    /// The chord error allowed, in metres, given the exact bounding box of the chosen bodies
    /// (metres, from the B-rep). Unset: 1/2000 of its longest extent (a tenth of voxel auto).
    std::function<double(const BoundingBox&)> linearDeflection;
    double angularDeflectionRad = 0.5;  ///< BRepMesh's default, 28.6°
};

struct CadBody {
    std::size_t number = 0;  ///< 1-based, in file order
    std::string kind;        ///< solid, shell, faces
    std::string name;        ///< STEP product name, else the body's own name; may be empty
    std::string itemName;    ///< the B-rep item's name (MANIFOLD_SOLID_BREP('...')), may be empty
    std::size_t faces = 0;
    std::size_t freeEdges = 0;              ///< edges of one face only: the body is open when > 0
    double freeEdgeSampleM[3] = {0, 0, 0};  ///< a point on one free edge (metres), for messages
    bool used = false;                      ///< chosen by --solid (all when none is given)
    /// "body 2 (solid 'bolt')"
    std::string label() const {
        return "body " + std::to_string(number) + " (" + kind +
               (name.empty() ? "" : " '" + name + "'") + ")";
    }
};

struct CadReport {
    std::string format;             ///< STEP or IGES
    std::string schema;             ///< STEP FILE_SCHEMA, IGES "IGES <version>"
    std::string originatingSystem;  ///< the CAD system named in the header, may be empty
    std::string fileUnit;           ///< the length unit the file declares (mm, in, ...), "" unknown
    double fileUnitToM = 0.0;       ///< metres per file unit, 0 unknown
    bool unitOverridden = false;    ///< an explicit unit differed from the file's
    std::vector<CadBody> bodies;
    std::size_t curves = 0;       ///< edges outside any face (wireframe), ignored
    std::size_t faces = 0;        ///< faces of the chosen bodies
    std::size_t failedFaces = 0;  ///< faces BRepMesh could not triangulate (holes in the mesh)
    std::size_t collapsedTriangles = 0;  ///< dropped at degenerate edges (poles, apices)
    double linearDeflectionM = 0.0;      ///< requested
    double angularDeflectionRad = 0.0;   ///< requested
    double chordErrorM = 0.0;            ///< achieved (measured by BRepMesh), metres
    BoundingBox exactBoxM;               ///< of the chosen bodies, from the B-rep, metres
    double readSeconds = 0.0, tessellateSeconds = 0.0;
};

struct ImportedCad {
    TriangleMesh mesh;  ///< metres
    std::string unit;   ///< the unit the numbers were read in (the file's or the override)
    double scaleToM = 1.0;
    CadReport report;
    std::vector<std::string> notes;     ///< decisions (unit from the file, bodies used, ...)
    std::vector<std::string> warnings;  ///< unit override, open shells, failed faces
};

/// Throws FileError (exit 2) for a truncated or unparsable file; InputError (exit 1) for a file
/// without surfaces, an unknown --solid; UsageError (exit 2) for an unknown unit or a
/// non-positive deflection.
/// @param unit  empty: the file's unit (mm when it declares none)
ImportedCad importCad(const std::filesystem::path& path, CadFormat format, const std::string& unit,
                      const CadImportOptions& options);

}  // namespace sdfdem
