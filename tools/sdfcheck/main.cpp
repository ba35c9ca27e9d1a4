// sdfcheck: proves a wall grid right (or says where it is not) before a simulation trusts it.
// Exit 1 when a check fails; otherwise the exit codes of every sdfdem program (cli/exit_code.h;
// docs/design.md, "Programs and exit codes"). Ctrl-C, SIGTERM or SIGHUP stop the checks
// between leaves; nothing is written and the exit code is 130, 143 or 129.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/program_front.h"
#include "core/stop_signal.h"
#include "tools/sdfcheck/sdfcheck_command_line.h"
#include "tools/sdfcheck/sdfcheck_job.h"

int main(int argc, char** argv) {
    using namespace sdfdem;
    CLI::App app{"sdfcheck: accuracy, normals and fitness of a signed distance grid (.vdb)"};
    cli::ProgramFront front("sdfcheck", app);
    SdfCheckCommandLine line;
    declareSdfCheckCommandLine(app, front, line);
    front.setStopNote("nothing was written");
    return front.run(argc, argv, [&] {
        const SdfCheckOptions o = line.options(front);
        installStopSignalHandlers();  // the checks poll them between leaves
        Progress progress(o.quiet ? Progress::Mode::Quiet : Progress::Mode::Auto, "sdfcheck");
        const bool passed = runSdfCheck(o, progress, std::cout).passed;
        return passed ? exit_code::kOk : exit_code::kBadData;
    });
}
