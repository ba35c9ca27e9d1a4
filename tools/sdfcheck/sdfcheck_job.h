// One sdfcheck run as a library call: load the grid (any level-set .vdb), run the grid checks,
// the DEM fitness checks and, with a mesh, the comparison against its exact signed distance;
// print the table, write the JSON report and the PNG slices. main.cpp only parses flags.
//
// The steps have files of their own: level_set_checks.h (grid), thin_features.h and
// fitness_checks.h (fitness), mesh_reference.h, mesh_comparison.h and mesh_checks.h (mesh),
// slice_image.h; what they found (sdfcheck_findings.h) makes the table (sdfcheck_table.h) and
// the report (sdfcheck_report.h).
//
// Example:
//   SdfCheckOptions o;
//   o.grid = "die.vdb";  o.mesh = "die.stl";  o.particleDiameter = "1mm";
//   Progress progress(Progress::Mode::Auto, "sdfcheck");
//   bool ok = runSdfCheck(o, progress, std::cout).passed;   // exit 0 or 1
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/progress.h"

namespace sdfdem {

struct SdfCheckOptions {
    std::filesystem::path grid;
    std::string gridName;        ///< empty: the file's first float grid
    std::filesystem::path mesh;  ///< optional: compare with the exact distance
    std::string unit;            ///< mesh unit; empty: the grid's sdf_source_unit, else mm
    /// STEP/IGES --mesh: the body and tessellation; empty: as mesh2sdf made the grid (its
    /// sdf_cad_* metadata), else every body and a tenth of the grid's voxel.
    std::string solid;
    std::string deflection;
    std::string angularDeflection;
    std::string particleDiameter;     ///< e.g. 1mm; empty: no DEM fitness checks
    std::string bandMargin = "1vox";  ///< exterior band ≥ radius + margin
    std::size_t sample = 0;           ///< 0: every active voxel
    std::uint64_t seed = 1;
    std::filesystem::path report;     ///< JSON report
    std::vector<std::string> slices;  ///< "z=0.012", "x=-3mm", ...
    std::filesystem::path pngDir = ".";
    std::string toleranceDistance = "1e-3vox";
    double toleranceEikonal = 0.1;  ///< 99th percentile of | |∇φ| − 1 |
    std::size_t worst = 10;
    bool quiet = false;
};

struct SdfCheckResult {
    bool passed = false;
    nlohmann::json report;
    std::vector<std::filesystem::path> pictures;
};

/// Throws FileError/UsageError (exit 2) for input it cannot read, InputError (exit 1) for bad data.
SdfCheckResult runSdfCheck(const SdfCheckOptions& options, Progress& progress, std::ostream& out);

}  // namespace sdfdem
