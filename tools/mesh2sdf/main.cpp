// mesh2sdf: a CAD mesh (or a STEP/IGES part) in, an exact narrow-band signed distance grid
// (.vdb) out.
// Parses flags, runs the library, maps errors to exit codes: 0 ok, 1 bad input data,
// 2 bad usage, 130 interrupted.
#include <tbb/global_control.h>

#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "core/error.h"
#include "tools/mesh2sdf/mesh2sdf_job.h"

int main(int argc, char** argv) {
    sdfdem::Mesh2SdfOptions o;
    std::string input, output, report;
    int threads = 0;
    CLI::App app{"mesh2sdf: exact narrow-band signed distance grids (.vdb) from CAD meshes.\n"
                 "Negative inside the solid, positive in free space, metres."};
    app.add_option("input", input,
                   "mesh or CAD file (STL, OBJ, PLY, OFF, glTF, 3MF, ...; STEP, IGES)")
        ->required();
    app.add_option("-o,--output", output, "output .vdb file")->required();
    app.add_option("--voxel", o.voxel, "voxel size with unit (0.05mm), or auto (extent/200)")
        ->capture_default_str();
    app.add_option("--band", o.band, "exterior band: length (1mm) or voxels (3vox)")
        ->capture_default_str();
    app.add_option("--interior-band", o.interiorBand, "interior band, as --band")
        ->capture_default_str();
    app.add_option("--unit", o.unit,
                   "unit of the mesh coordinates: mm, cm, m, in (default mm; STEP/IGES: the "
                   "file's unit, which --unit overrides)");
    app.add_option("--mesh", o.meshName, "use only the mesh (or node) of this name");
    app.add_option("--solid", o.solid, "STEP/IGES: use only this body (number from 1, or name)");
    app.add_option("--deflection", o.deflection,
                   "STEP/IGES: chord error allowed in the tessellation, length or voxels "
                   "(default 0.1vox)");
    app.add_option("--angular-deflection", o.angularDeflection,
                   "STEP/IGES: angle between adjacent facets allowed (deg or rad)")
        ->capture_default_str();
    app.add_option("--max-chord-error", o.maxChordError,
                   "STEP/IGES: warn when the achieved chord error exceeds this")
        ->capture_default_str();
    app.add_option("--name", o.gridName, "grid name in the file (default: input file stem)");
    app.add_option("--sign", o.sign, "sign method: auto, pseudonormal, winding")
        ->capture_default_str();
    app.add_option("--search", o.search, "nearest-triangle search: leaf or tree")
        ->capture_default_str();
    app.add_flag("--invert", o.invert, "the mesh bounds the cavity (free space), not the solid");
    app.add_flag("--check-self-intersections", o.checkSelfIntersections,
                 "find intersecting triangle pairs (CGAL PMP)");
    app.add_option("--report", report, "write a JSON report of the run");
    app.add_option("--max-memory", o.maxMemory, "refuse runs needing more (default 80% of RAM)");
    app.add_option("--threads", threads, "worker threads (default: all cores)");
    app.add_flag("-q,--quiet", o.quiet, "print only warnings and errors");
    app.set_version_flag("--version", std::string("mesh2sdf ") + SDFDEM_VERSION);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : 2;
    }
    o.input = input;
    o.output = output;
    o.report = report;

    std::unique_ptr<tbb::global_control> limit;
    if (threads < 0) {
        std::cerr << "mesh2sdf: error: --threads " << threads << " is negative\n";
        return 2;
    }
    if (threads > 0)
        limit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                      threads);
    sdfdem::Progress::installInterruptHandler();
    sdfdem::Progress progress(o.quiet ? sdfdem::Progress::Mode::Quiet : sdfdem::Progress::Mode::Auto,
                              "mesh2sdf");
    try {
        sdfdem::runMesh2Sdf(o, progress, std::cout);
        return 0;
    } catch (const sdfdem::InputError& e) {
        std::cerr << "mesh2sdf: error: " << e.what() << "\n";
        if (!e.hint().empty()) std::cerr << "  hint: " << e.hint() << "\n";
        return e.exitCode();
    } catch (const sdfdem::Interrupted&) {
        std::cerr << "mesh2sdf: interrupted; nothing was written\n";
        return 130;
    } catch (const std::exception& e) {
        std::cerr << "mesh2sdf: error: " << e.what() << "\n";
        return 1;
    }
}
