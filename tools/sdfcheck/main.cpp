// sdfcheck: proves a wall grid right (or says where it is not) before a simulation trusts it.
// Exit codes: 0 every tolerance holds, 1 a check failed, 2 unreadable input or bad usage,
// 130 interrupted.
#include <tbb/global_control.h>

#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "core/error.h"
#include "tools/sdfcheck/sdfcheck_job.h"

int main(int argc, char** argv) {
    sdfdem::SdfCheckOptions o;
    std::string grid, mesh, report, pngDir = ".";
    int threads = 0;
    CLI::App app{"sdfcheck: accuracy, normals and fitness of a signed distance grid (.vdb)"};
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
    app.add_option("--sample", o.sample, "compare a seeded sample of N active voxels (0: all)");
    app.add_option("--seed", o.seed, "seed of the sample")->capture_default_str();
    app.add_option("--report", report, "write the JSON report (docs/sdfcheck.md)");
    app.add_option("--slice", o.slices, "slice picture, e.g. z=0.012 or x=-3mm (repeatable)");
    app.add_option("--png-dir", pngDir, "directory for slice pictures")->capture_default_str();
    app.add_option("--tolerance-distance", o.toleranceDistance, "largest |error| against the mesh")
        ->capture_default_str();
    app.add_option("--tolerance-eikonal", o.toleranceEikonal, "p99 of | |∇φ| − 1 |")
        ->capture_default_str();
    app.add_option("--worst", o.worst, "worst voxels listed")->capture_default_str();
    app.add_option("--threads", threads, "worker threads (default: all cores)");
    app.add_flag("-q,--quiet", o.quiet, "print nothing; the exit code says it");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    o.grid = grid;
    o.mesh = mesh;
    o.report = report;
    o.pngDir = pngDir;
    std::unique_ptr<tbb::global_control> limit;
    if (threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, threads);
    sdfdem::Progress::installInterruptHandler();
    sdfdem::Progress progress(o.quiet ? sdfdem::Progress::Mode::Quiet : sdfdem::Progress::Mode::Auto,
                              "sdfcheck");
    try {
        return sdfdem::runSdfCheck(o, progress, std::cout).passed ? 0 : 1;
    } catch (const sdfdem::InputError& e) {
        // Input that cannot be checked is exit 2, whatever its kind.
        std::cerr << "sdfcheck: error: " << e.what() << "\n";
        if (!e.hint().empty()) std::cerr << "  hint: " << e.hint() << "\n";
        return 2;
    } catch (const sdfdem::Interrupted&) {
        std::cerr << "sdfcheck: interrupted\n";
        return 130;
    } catch (const std::exception& e) {
        std::cerr << "sdfcheck: error: " << e.what() << "\n";
        return 2;
    }
}
