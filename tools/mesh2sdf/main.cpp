// mesh2sdf: a CAD mesh (or a STEP/IGES part) in, an exact narrow-band signed distance grid
// (.vdb) out.
// Parses flags and runs the library. The exit codes are those of every sdfdem program
// (cli/exit_code.h; docs/design.md, "Programs and exit codes"); Ctrl-C, SIGTERM or SIGHUP stop
// the distance stages and nothing is written.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/program_front.h"
#include "core/stop_signal.h"
#include "tools/mesh2sdf/mesh2sdf_command_line.h"
#include "tools/mesh2sdf/mesh2sdf_job.h"

int main(int argc, char** argv) {
    using namespace sdfdem;
    CLI::App app{
        "mesh2sdf: exact narrow-band signed distance grids (.vdb) from CAD meshes.\n"
        "Negative inside the solid, positive in free space, metres."};
    cli::ProgramFront front("mesh2sdf", app);
    Mesh2SdfCommandLine line;
    declareMesh2SdfCommandLine(app, front, line);
    front.setStopNote("nothing was written");
    return front.run(argc, argv, [&] {
        const Mesh2SdfOptions o = line.options(front);
        installStopSignalHandlers();  // the distance stages poll them
        Progress progress(o.quiet ? Progress::Mode::Quiet : Progress::Mode::Auto, "mesh2sdf");
        runMesh2Sdf(o, progress, std::cout);
        return exit_code::kOk;
    });
}
