// sdfcheck: proves a wall grid right (or says where it is not) before a simulation trusts it.
// Exit 1 when a check fails; otherwise the exit codes of every sdfdem program (cli/exit_code.h;
// docs/design.md, "Programs and exit codes"). Ctrl-C, SIGTERM or SIGHUP stop the checks
// between leaves; nothing is written and the exit code is 130, 143 or 129.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/number_checks.h"
#include "cli/program_front.h"
#include "core/stop_signal.h"
#include "tools/sdfcheck/sdfcheck_job.h"

int main(int argc, char** argv) {
    using namespace sdfdem;
    SdfCheckOptions o;
    std::string grid, mesh, report, pngDir = ".";
    CLI::App app{"sdfcheck: accuracy, normals and fitness of a signed distance grid (.vdb)"};
    cli::ProgramFront front("sdfcheck", app);
    app.add_option("grid", grid, "level-set .vdb file (ours or any tool's)")->required();
    app.add_option("--grid", o.gridName, "grid name in the file (default: first float grid)");
    app.add_option("--mesh", mesh,
                   "the mesh the grid should match (any mesh2sdf input, STEP/IGES too)");
    app.add_option("--unit", o.unit, "mesh unit: mm, cm, m, in (default: the grid's source unit)");
    app.add_option("--solid", o.solid, "STEP/IGES mesh: body (default: as mesh2sdf chose)");
    app.add_option("--deflection", o.deflection,
                   "STEP/IGES mesh: tessellation chord error (default: as mesh2sdf made the grid)");
    app.add_option("--angular-deflection", o.angularDeflection,
                   "STEP/IGES mesh: angular deflection, deg or rad (default: as mesh2sdf)");
    app.add_option("--particle-diameter", o.particleDiameter, "DEM particle diameter, e.g. 1mm");
    app.add_option("--band-margin", o.bandMargin, "exterior band must reach radius + margin")
        ->capture_default_str();
    app.add_option("--sample", o.sample, "compare a seeded sample of N active voxels (0: all)")
        ->check(cli::WholeNumber);
    app.add_option("--seed", o.seed, "seed of the sample")
        ->check(cli::WholeNumber)
        ->capture_default_str();
    app.add_option("--report", report, "write the JSON report (docs/sdfcheck.md)");
    app.add_option("--slice", o.slices, "slice picture, e.g. z=0.012 or x=-3mm (repeatable)");
    app.add_option("--png-dir", pngDir, "directory for slice pictures")->capture_default_str();
    app.add_option("--tolerance-distance", o.toleranceDistance, "largest |error| against the mesh")
        ->capture_default_str();
    app.add_option("--tolerance-eikonal", o.toleranceEikonal, "p99 of | |∇φ| − 1 |")
        ->check(cli::FiniteNonNegative)
        ->capture_default_str();
    app.add_option("--worst", o.worst, "worst voxels listed")
        ->check(cli::WholeNumber)
        ->capture_default_str();
    front.addThreadsFlag(app, "worker threads (default: all cores)");
    front.addQuietFlag(app, "print nothing; the exit code says it");
    front.setStopNote("nothing was written");
    return front.run(argc, argv, [&] {
        o.grid = grid;
        o.mesh = mesh;
        o.report = report;
        o.pngDir = pngDir;
        o.quiet = front.quiet();
        installStopSignalHandlers();  // the checks poll them between leaves
        Progress progress(o.quiet ? Progress::Mode::Quiet : Progress::Mode::Auto, "sdfcheck");
        const bool passed = runSdfCheck(o, progress, std::cout).passed;
        return passed ? exit_code::kOk : exit_code::kBadData;
    });
}
