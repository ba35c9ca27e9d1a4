// sdfdem: the DEM solver's command line. A thin main over solver/run/ and solver/diefill/.
//
//   sdfdem run SCENARIO.toml [-o DIR] [--threads N] [--end-time T] [--shoe-speed V]
//              [--max-memory M] [--quiet]
//   sdfdem run --restart DIR/checkpoint.h5 [--end-time T]
//   sdfdem sweep SCENARIO.toml --shoe-speed 0.05,0.1,0.2,0.4 [-o DIR] [--jobs N]
//   mpirun -np P sdfdem run SCENARIO.toml …   (a build with MPI: P ranks share the run)
//
// Exit 1 also when a die fill's mass balance failed (or a run of a sweep did); otherwise the
// exit codes of every sdfdem program (cli/exit_code.h; docs/design.md, "Programs and exit
// codes"). SIGINT, SIGTERM and SIGHUP stop a run at the end of its step; it writes its
// checkpoint and summary and exits 130, 143 or 129.
#include <cstdio>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cli/program_front.h"
#include "core/launcher_processes.h"
#include "core/stop_signal.h"
#include "sdfgrid/grid_io.h"
#include "solver/diefill/sweep_job.h"
#include "solver/diefill/sweep_report.h"
#include "solver/run/run_job.h"
#include "solver/run/run_report.h"
#include "solver/sdfdem_command_line.h"

#ifdef SDFDEM_HAVE_MPI
#include <optional>

#include "solver/parallel/mpi_rank_group.h"
#endif

namespace {

/// The sweep runs its speeds as separate processes of its own: it does not share one run
/// between MPI ranks.
void refuseSweepOnRanks(const sdfdem::RankGroup& ranks) {
    if (ranks.size() == 1) return;
    throw sdfdem::UsageError(
        fmt::format("sdfdem sweep was started as {} MPI ranks: a sweep runs its speeds as "
                    "processes of its own (--jobs), and does not share them between ranks",
                    ranks.size()),
        "start the sweep without mpirun, or run each speed with mpirun -np P sdfdem run "
        "SCENARIO --shoe-speed V");
}

}  // namespace

int main(int argc, char** argv) {
    using namespace sdfdem;
    CLI::App app{"sdfdem: DEM simulation of spheres against signed-distance walls"};
    cli::ProgramFront front("sdfdem", app);
    SdfdemCommandLine line;
    declareSdfdemCommandLine(app, front, line);
#ifdef SDFDEM_HAVE_MPI
    std::optional<MpiSession> mpi;
    try {
        mpi = MpiSession::startIfLaunched(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sdfdem: internal error: %s\n", e.what());
        return exit_code::kInternal;
    }
    const RankGroup& ranks = mpi ? mpi->world() : singleProcess();
    if (mpi) front.runAsRank(ranks.rank(), ranks.size());
#else
    const RankGroup& ranks = singleProcess();
#endif
    bool bodyStarted = false, bodyReturned = false;
    const int code = front.run(argc, argv, [&] {
        bodyStarted = true;
#ifdef SDFDEM_HAVE_MPI
        if (mpi) refuseLauncherWorldMismatch("sdfdem", ranks.size());
#endif
        const bool quiet = front.quiet() || ranks.rank() > 0;
        Progress progress(ranks.rank() > 0 ? Progress::Mode::Silent
                          : quiet          ? Progress::Mode::Quiet
                                           : Progress::Mode::Auto,
                          "sdfdem");
        if (line.isSweep()) {
            refuseSweepOnRanks(ranks);
            const SweepResult r = runSweep(line.sweepOptions(), progress);
            bodyReturned = true;
            printSweepReport(r, stdout);
            return sweepExitCode(r);
        }
        RunOptions options = line.runOptions(front);
        options.ranks = &ranks;
        initializeOpenVdb();
        installStopSignalHandlers();  // the step loop polls them and writes its checkpoint
        const RunResult result = runScenario(options, progress);
        bodyReturned = true;
        return ranks.rank() == 0 ? reportRunEnd(result, quiet) : runExitCode(result);
    });
#ifdef SDFDEM_HAVE_MPI
    // A rank whose work ended in an exception (an error, a stop before the step loop) may leave
    // the others waiting in a collective: end them all. A run that returned, every rank at the
    // same step, ends as usual, whatever its exit code (a failed mass balance is everyone's).
    if (mpi && ranks.size() > 1 && bodyStarted && !bodyReturned) mpi->abortRun(code);
#endif
    return code;
}
