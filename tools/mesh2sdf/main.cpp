// mesh2sdf: a CAD mesh (or a STEP/IGES part) in, an exact narrow-band signed distance grid
// (.vdb) out.
// Parses flags and runs the library. The exit codes are those of every sdfdem program
// (cli/exit_code.h; docs/design.md, "Programs and exit codes"); Ctrl-C, SIGTERM or SIGHUP stop
// the distance stages and nothing is written.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/program_front.h"
#include "core/stop_signal.h"
#include "tools/mesh2sdf/mesh2sdf_job.h"

int main(int argc, char** argv) {
    using namespace sdfdem;
    Mesh2SdfOptions o;
    std::string input, output, report;
    CLI::App app{
        "mesh2sdf: exact narrow-band signed distance grids (.vdb) from CAD meshes.\n"
        "Negative inside the solid, positive in free space, metres."};
    cli::ProgramFront front("mesh2sdf", app);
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
    front.addThreadsFlag(app, "worker threads (default: all cores)");
    front.addQuietFlag(app, "print only warnings and errors");
    front.setStopNote("nothing was written");
    return front.run(argc, argv, [&] {
        o.input = input;
        o.output = output;
        o.report = report;
        o.quiet = front.quiet();
        installStopSignalHandlers();  // the distance stages poll them
        Progress progress(o.quiet ? Progress::Mode::Quiet : Progress::Mode::Auto, "mesh2sdf");
        runMesh2Sdf(o, progress, std::cout);
        return exit_code::kOk;
    });
}
