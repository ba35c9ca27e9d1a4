// Fuzz target: mesh2sdf's command line, parsed by its own declarations
// (tools/mesh2sdf/mesh2sdf_command_line.h) and checked as a run checks it before any work:
// every option, the voxel for the fixture cube's extent and the bands. The distance
// computation is not run (mesh2sdf's other tests cover it; here it would only be slow).
// A command line may end only in one of the documented exit codes; 3 is a finding.
#include <cstdint>

#include "fuzz/command_line_input.h"
#include "tools/mesh2sdf/mesh2sdf_command_line.h"
#include "tools/mesh2sdf/mesh2sdf_settings.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace sdfdem;
    auto words = fuzz::CommandLine::parse("mesh2sdf", data, size);
    if (!words) return -1;  // not a command line this target runs: not added to the corpus
    const fuzz::FreshScratchWithFixtures scratch;
    CLI::App app{"mesh2sdf"};
    cli::ProgramFront front("mesh2sdf", app);
    Mesh2SdfCommandLine line;
    declareMesh2SdfCommandLine(app, front, line);
    const int code = front.run(words->argc(), words->argv(), [&] {
        const Mesh2SdfOptions o = line.options(front);
        checkMesh2SdfOptions(o);
        const BoundingBox cube{Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.01)};
        resolveBands(o, resolveVoxel(o, cube));
        return 0;
    });
    fuzz::abortOnInternalError(code);
    return 0;
}
