// sdfdem: the DEM solver's command line. A thin main over solver/run/ and solver/diefill/.
//
//   sdfdem run SCENARIO.toml [-o DIR] [--threads N] [--end-time T] [--shoe-speed V]
//              [--max-memory M] [--quiet]
//   sdfdem run --restart DIR/checkpoint.h5 [--end-time T]
//   sdfdem sweep SCENARIO.toml --shoe-speed 0.05,0.1,0.2,0.4 [-o DIR] [--jobs N]
//
// Exit 1 also when a die fill's mass balance failed (or a run of a sweep did); otherwise the
// exit codes of every sdfdem program (cli/exit_code.h; docs/design.md, "Programs and exit
// codes"). SIGINT, SIGTERM and SIGHUP stop a run at the end of its step; it writes its
// checkpoint and summary and exits 130, 143 or 129.
#include <cstdio>

#include <CLI/CLI.hpp>

#include "cli/program_front.h"
#include "core/stop_signal.h"
#include "sdfgrid/grid_io.h"
#include "solver/diefill/sweep_job.h"
#include "solver/diefill/sweep_report.h"
#include "solver/run/run_job.h"
#include "solver/run/run_report.h"
#include "solver/sdfdem_command_line.h"

int main(int argc, char** argv) {
    using namespace sdfdem;
    CLI::App app{"sdfdem: DEM simulation of spheres against signed-distance walls"};
    cli::ProgramFront front("sdfdem", app);
    SdfdemCommandLine line;
    declareSdfdemCommandLine(app, front, line);
    return front.run(argc, argv, [&] {
        Progress progress(front.quiet() ? Progress::Mode::Quiet : Progress::Mode::Auto, "sdfdem");
        if (line.isSweep()) {
            const SweepResult r = runSweep(line.sweepOptions(), progress);
            printSweepReport(r, stdout);
            return sweepExitCode(r);
        }
        const RunOptions options = line.runOptions(front);
        initializeOpenVdb();
        installStopSignalHandlers();  // the step loop polls them and writes its checkpoint
        return reportRunEnd(runScenario(options, progress), front.quiet());
    });
}
