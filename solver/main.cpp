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
#include <string>

#include <CLI/CLI.hpp>

#include "cli/number_checks.h"
#include "cli/program_front.h"
#include "core/stop_signal.h"
#include "sdfgrid/grid_io.h"
#include "solver/diefill/sweep_job.h"
#include "solver/diefill/sweep_report.h"
#include "solver/run/run_job.h"
#include "solver/run/run_report.h"

int main(int argc, char** argv) {
    using namespace sdfdem;
    CLI::App app{"sdfdem: DEM simulation of spheres against signed-distance walls"};
    cli::ProgramFront front("sdfdem", app);
    app.require_subcommand(1);
    std::string scenario, output, restart, speeds, maxMemory;
    double endTime = 0.0, shoeSpeed = 0.0;  // used when their flag is given
    CLI::App* run = app.add_subcommand("run", "run a scenario (or continue from a checkpoint)");
    run->add_option("scenario", scenario, "scenario file (.toml)");
    run->add_option("--restart", restart, "continue from this checkpoint.h5");
    run->add_option("-o,--output", output, "output folder (default out/<scenario name>)");
    front.addThreadsFlag(*run, "threads (default: the scenario's, 0 = all)");
    CLI::Option* runEndTime =
        run->add_option("--end-time", endTime, "simulated end time in s (overrides the scenario)")
            ->check(cli::FinitePositive);
    CLI::Option* runShoeSpeed =
        run->add_option("--shoe-speed", shoeSpeed,
                        "die fill: shoe speed in m/s (overrides the scenario)")
            ->check(cli::FinitePositive);
    run->add_option("--max-memory", maxMemory,
                    "refuse a run estimated to need more (default 80% of RAM), e.g. 8GiB");
    front.addQuietFlag(*run, "no progress output");

    CLI::App* sweep = app.add_subcommand("sweep",
                                         "run a die fill at several shoe speeds and fit "
                                         "the critical-velocity law");
    SweepOptions sweepOptions;
    sweep->add_option("scenario", scenario, "die-fill scenario file (.toml)")->required();
    sweep->add_option("--shoe-speed", speeds, "speeds in m/s, comma-separated")->required();
    sweep->add_option("-o,--output", output, "output folder (default out/sweep_<name>)");
    sweep->add_option("--jobs", sweepOptions.jobs, "runs at once (default: one per core)")
        ->check(cli::WholeNumber);
    CLI::Option* sweepEndTime =
        sweep->add_option("--end-time", endTime, "simulated end time of each run, s")
            ->check(cli::FinitePositive);
    front.addQuietFlag(*sweep, "no progress output");

    return front.run(argc, argv, [&] {
        Progress progress(front.quiet() ? Progress::Mode::Quiet : Progress::Mode::Auto, "sdfdem");
        if (sweep->parsed()) {
            sweepOptions.scenario = scenario;
            sweepOptions.speeds = parseSpeeds(speeds, "--shoe-speed");
            sweepOptions.outputDir = output;
            if (sweepEndTime->count() > 0) sweepOptions.endTime = endTime;
            const SweepResult r = runSweep(sweepOptions, progress);
            printSweepReport(r, stdout);
            return sweepExitCode(r);
        }
        if (scenario.empty() == restart.empty())
            throw UsageError("give a scenario file or --restart CHECKPOINT (one of them)",
                             "e.g. sdfdem run scenarios/validation_drop.toml");
        RunOptions options;
        options.scenario = scenario;
        options.restart = restart;
        options.outputDir = output;
        if (front.threadsGiven()) options.threads = front.threads();
        if (runEndTime->count() > 0) options.endTime = endTime;
        if (runShoeSpeed->count() > 0) options.shoeSpeed = shoeSpeed;
        options.maxMemory = maxMemory;
        initializeOpenVdb();
        installStopSignalHandlers();  // the step loop polls them and writes its checkpoint
        return reportRunEnd(runScenario(options, progress), front.quiet());
    });
}
