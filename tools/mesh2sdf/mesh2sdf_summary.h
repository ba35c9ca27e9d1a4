// The human-readable summary mesh2sdf prints as it goes (stdout; nothing with --quiet): the
// input and its CAD tessellation, the mesh's diagnosis, the sign method, the grid planned, the
// file written. One function per block, in the order a run prints them.
//
// Example:
//   printMeshSource(std::cout, "die.stl", imported);   // mesh die.stl (Stereolithography ...)
//   printDiagnosis(std::cout, prep.original, imported.unit, imported.scaleToM);
#pragma once

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>

#include "mesh/cad_import.h"
#include "mesh/mesh_diagnosis.h"
#include "mesh/mesh_import.h"
#include "tools/mesh2sdf/mesh2sdf_settings.h"
#include "tools/mesh2sdf/narrow_band.h"
#include "tools/mesh2sdf/sign_choice.h"

namespace sdfdem {

/// "mesh FILE (FORMAT[ SCHEMA from 'SYSTEM'], unit U)"
void printMeshSource(std::ostream& out, const std::filesystem::path& input,
                     const ImportedMesh& imported);

/// The bodies, the tessellation's deflections and the chord error against the one allowed.
/// @param unit, scaleToM  the unit lengths are shown in, and metres per that unit
void printCad(std::ostream& out, const CadReport& cad, const std::string& unit, double scaleToM,
              double voxel, double maxChordError);

/// Counts, bounding box (in the mesh's unit and in metres), defects, orientation, volume.
void printDiagnosis(std::ostream& out, const MeshDiagnosis& d, const std::string& unit,
                    double scaleToM);

void printSelfIntersections(std::ostream& out, std::size_t pairs);

void printSign(std::ostream& out, const SignChoice& sign);

/// The voxel --voxel auto chose.
void printAutoVoxel(std::ostream& out, double voxel);

/// Voxel, bands and the memory estimate of the grid about to be built.
void printGridPlan(std::ostream& out, const GridLengths& lengths, std::size_t estimatedBytes);

/// "wrote FILE: grid 'NAME', N active voxels in L leaves, T s"
void printWritten(std::ostream& out, const std::filesystem::path& output,
                  const std::string& gridName, const NarrowBandStats& stats, double seconds);

}  // namespace sdfdem
