// One mesh2sdf run as a library call: import, diagnose, repair orientation, choose the sign
// method, estimate memory, build the exact narrow band, attach the contract metadata, write the
// grid (and the JSON report) atomically. main.cpp only parses flags into Mesh2SdfOptions.
//
// STEP/IGES input is tessellated in the same run (cad_import.h) with the linear deflection
// --deflection (default a tenth of the voxel) and the achieved chord error is checked against
// --max-chord-error (default a tenth of the voxel too): the grid is exact for the triangles,
// and the triangles are within the chord error of the CAD surfaces. The tessellation's
// parameters go into the grid's metadata (sdf_cad_*) so that sdfcheck can tessellate alike.
//
// The steps have files of their own: mesh2sdf_settings.h (the options checked, voxel and bands
// resolved), sign_choice.h, memory_limit.h, narrow_band.h, grid_metadata.h, and for what the
// user reads mesh2sdf_summary.h (the printed lines) and mesh2sdf_report.h (the JSON report).
//
// Example:
//   Mesh2SdfOptions o;
//   o.input = "die.stl";  o.output = "die.vdb";  o.voxel = "0.05mm";  o.band = "1mm";
//   Progress progress(Progress::Mode::Auto, "mesh2sdf");
//   Mesh2SdfResult r = runMesh2Sdf(o, progress, std::cout);
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/progress.h"
#include "mesh/mesh_diagnosis.h"
#include "sdfgrid/grid_contract.h"
#include "tools/mesh2sdf/memory_limit.h"  // parseByteSize, defaultMemoryLimit: --max-memory
#include "tools/mesh2sdf/narrow_band.h"

namespace sdfdem {

struct Mesh2SdfOptions {
    std::filesystem::path input;
    std::filesystem::path output;
    std::string voxel = "auto";                ///< a length, or auto = longest extent / 200
    std::string band = "3vox";                 ///< exterior band
    std::string interiorBand = "3vox";         ///< interior band
    std::string unit;                          ///< empty: mm (m for glTF)
    std::string meshName;                      ///< empty: merge all meshes
    std::string solid;                         ///< STEP/IGES: body number or name; empty: all
    std::string deflection;                    ///< STEP/IGES: chord error allowed; empty: 0.1vox
    std::string angularDeflection = "0.5rad";  ///< STEP/IGES: BRepMesh's angular deflection
    std::string maxChordError = "0.1vox";      ///< STEP/IGES: warn when the tessellation exceeds it
    std::string gridName;                      ///< empty: the input's stem
    std::string openingSearch = "32vox";       ///< openings measured up to this width; 0: none
    std::string sign = "auto";                 ///< auto, pseudonormal, winding
    std::string search = "leaf";  ///< leaf (candidates per leaf) or tree (seeded queries)
    bool invert = false;          ///< the mesh describes the cavity, not the solid
    bool checkSelfIntersections = false;
    std::filesystem::path report;  ///< JSON report, optional
    std::string maxMemory;         ///< e.g. 8GiB; empty: 80% of physical memory
    bool quiet = false;
};

struct Mesh2SdfResult {
    MeshDiagnosis diagnosis;
    std::string signMethod;
    double voxelM = 0, exteriorBandM = 0, interiorBandM = 0;
    NarrowBandStats stats;
    std::optional<GridOpening> opening;  ///< the narrowest opening recorded in the grid
    std::size_t estimatedBytes = 0;
    double seconds = 0;
    std::vector<std::string> warnings;
    nlohmann::json report;
};

/// Throws UsageError (exit 2) for bad options, FileError (exit 2) for an unreadable mesh or an
/// unwritable output, InputError (exit 1) for bad data, Interrupted.
/// Nothing is written unless the whole run succeeds.
/// @param out  where the human-readable report goes (stdout in the program)
Mesh2SdfResult runMesh2Sdf(const Mesh2SdfOptions& options, Progress& progress, std::ostream& out);

}  // namespace sdfdem
