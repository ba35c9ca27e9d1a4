// Reading a STEP or IGES file into OpenCASCADE B-rep bodies, in millimetres, with what the file
// says about itself (its length units, schema, originating system, body names). Internal to
// the mesh library (cad_import.cpp); only compiled when the build has OpenCASCADE.
//
// - STEP: STEPControl_Reader, every root transferred (an assembly becomes its located parts).
//   The length unit of every representation context is read with STEPConstruct_UnitContext;
//   body names are the STEP product's name (the innermost product holding the body) and the
//   B-rep item's own name.
// - IGES: IGESControl_Reader, the global section's unit; free faces (IGES trimmed surfaces
//   carry no topology) are sewn into shells with BRepBuilderAPI_Sewing.
// - A truncated file (no END-ISO-10303-21; / no IGES terminate section), an unparsable one and
//   one without any surface throw InputError with what was found instead.
//
// Example:
//   CadModel model = readCadModel("die.step", CadFormat::Step);
//   for (const CadModelBody& b : model.bodies) ...   // b.shape in millimetres
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <TopoDS_Shape.hxx>

#include "mesh/cad_format.h"

namespace sdfdem {

struct CadModelBody {
    TopoDS_Shape shape;    ///< a solid, a shell, or a compound of loose faces
    std::string kind;      ///< solid, shell, faces
    std::string name;      ///< STEP product name, else itemName
    std::string itemName;  ///< the B-rep item's name in the file
};

struct CadModel {
    std::vector<CadModelBody> bodies;  ///< in file order
    std::size_t curves = 0;            ///< edges outside any face
    std::vector<double> unitsMm;       ///< distinct length units declared, millimetres each
    std::string schema;                ///< STEP FILE_SCHEMA or "IGES 5.3"
    std::string originatingSystem;
    double sewingToleranceMm = 0.0;  ///< IGES: the tolerance faces were sewn with
};

/// Coordinates of every body are in millimetres, whatever the file's unit.
CadModel readCadModel(const std::filesystem::path& path, CadFormat format);

/// "mm", "in", "ft", ... for a unit of `mm` millimetres; "" when it has no common name.
std::string lengthUnitName(double mm);

}  // namespace sdfdem
