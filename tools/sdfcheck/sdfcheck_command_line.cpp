// sdfcheck's flags (sdfcheck_command_line.h).
#include "tools/sdfcheck/sdfcheck_command_line.h"

#include "cli/number_checks.h"

namespace sdfdem {

SdfCheckOptions SdfCheckCommandLine::options(const cli::ProgramFront& front) const {
    SdfCheckOptions o = parsed;
    o.grid = grid;
    o.mesh = mesh;
    o.report = report;
    o.pngDir = pngDir;
    o.quiet = front.quiet();
    return o;
}

void declareSdfCheckCommandLine(CLI::App& app, cli::ProgramFront& front,
                                SdfCheckCommandLine& line) {
    app.add_option("grid", line.grid, "level-set .vdb file (ours or any tool's)")->required();
    app.add_option("--grid", line.parsed.gridName,
                   "grid name in the file (default: first float grid)");
    app.add_option("--mesh", line.mesh,
                   "the mesh the grid should match (any mesh2sdf input, STEP/IGES too)");
    app.add_option("--unit", line.parsed.unit,
                   "mesh unit: mm, cm, m, in (default: the grid's source unit)");
    app.add_option("--solid", line.parsed.solid,
                   "STEP/IGES mesh: body (default: as mesh2sdf chose)");
    app.add_option("--deflection", line.parsed.deflection,
                   "STEP/IGES mesh: tessellation chord error (default: as mesh2sdf made the grid)");
    app.add_option("--angular-deflection", line.parsed.angularDeflection,
                   "STEP/IGES mesh: angular deflection, deg or rad (default: as mesh2sdf)");
    app.add_option("--particle-diameter", line.parsed.particleDiameter,
                   "DEM particle diameter, e.g. 1mm");
    app.add_option("--band-margin", line.parsed.bandMargin,
                   "exterior band must reach radius + margin")
        ->capture_default_str();
    app.add_option("--sample", line.parsed.sample,
                   "compare a seeded sample of N active voxels (0: all)")
        ->check(cli::WholeNumber);
    app.add_option("--seed", line.parsed.seed, "seed of the sample")
        ->check(cli::WholeNumber)
        ->capture_default_str();
    app.add_option("--report", line.report, "write the JSON report (docs/sdfcheck.md)");
    app.add_option("--slice", line.parsed.slices,
                   "slice picture, e.g. z=0.012 or x=-3mm (repeatable)");
    app.add_option("--png-dir", line.pngDir, "directory for slice pictures")->capture_default_str();
    app.add_option("--tolerance-distance", line.parsed.toleranceDistance,
                   "largest |error| against the mesh")
        ->capture_default_str();
    app.add_option("--tolerance-eikonal", line.parsed.toleranceEikonal, "p99 of | |∇φ| − 1 |")
        ->check(cli::FiniteNonNegative)
        ->capture_default_str();
    app.add_option("--worst", line.parsed.worst, "worst voxels listed")
        ->check(cli::WholeNumber)
        ->capture_default_str();
    front.addThreadsFlag(app, "worker threads (default: all cores)");
    front.addQuietFlag(app, "print nothing; the exit code says it");
}

}  // namespace sdfdem
