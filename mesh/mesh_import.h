// Reading a triangle mesh from any file format assimp reads (STL ascii/binary, OBJ, PLY, OFF,
// glTF/GLB, 3MF, COLLADA, FBX, ...): node transforms applied, meshes merged (or one chosen by
// name), polygons triangulated, vertices welded where their coordinates are identical so that
// the mesh's topology (closed, manifold, oriented) can be diagnosed.
//
// STEP and IGES (recognised by content, cad_format.h) are read and tessellated by OpenCASCADE
// instead (cad_import.h), when the build has it; otherwise they are refused with a UsageError
// that says how to get a build that reads them.
//
// Example:
//   MeshImportOptions opt;
//   opt.unit = "mm";
//   ImportedMesh in = importMesh("die.stl", opt);   // in.mesh is in metres
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "mesh/cad_import.h"
#include "mesh/triangle_mesh.h"

namespace sdfdem {

struct MeshImportOptions {
    std::string unit;      ///< mm, cm, m, in; empty: mm, or m for glTF (metres by its spec)
    std::string meshName;  ///< empty: merge every mesh in the file
    CadImportOptions cad;  ///< STEP/IGES: bodies and tessellation
};

struct ImportedMesh {
    TriangleMesh mesh;   ///< metres
    std::string format;  ///< assimp's name of the importer's format
    std::string unit;    ///< the unit used
    double scaleToM = 1.0;
    std::vector<std::string> meshNames;  ///< every mesh in the file
    std::size_t sourceVertices = 0;      ///< vertices before welding
    std::size_t droppedPrimitives = 0;   ///< points and lines, which bound no volume
    std::vector<std::string> notes;      ///< what the importer decided (unit choice, ...)
    std::vector<std::string> warnings;   ///< what the user should know (unit override, ...)
    std::optional<CadReport> cad;        ///< STEP/IGES only: units, bodies, chord error
};

/// Throws FileError for a missing/unreadable file; InputError for an unknown mesh name, no
/// triangles or a non-finite coordinate (naming the vertex); UsageError for an unknown unit,
/// and for STEP/IGES in a build without OpenCASCADE.
ImportedMesh importMesh(const std::filesystem::path& path, const MeshImportOptions& options);

}  // namespace sdfdem
