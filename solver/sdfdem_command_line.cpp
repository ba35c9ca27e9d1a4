// sdfdem's subcommands and flags (sdfdem_command_line.h).
#include "solver/sdfdem_command_line.h"

#include "cli/number_checks.h"
#include "core/error.h"

namespace sdfdem {

RunOptions SdfdemCommandLine::runOptions(const cli::ProgramFront& front) const {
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
    return options;
}

SweepOptions SdfdemCommandLine::sweepOptions() const {
    SweepOptions options = sweep;
    options.scenario = scenario;
    options.speeds = parseSpeeds(speeds, "--shoe-speed");
    options.outputDir = output;
    if (sweepEndTime->count() > 0) options.endTime = endTime;
    return options;
}

namespace {

void declareRun(CLI::App& app, cli::ProgramFront& front, SdfdemCommandLine& line) {
    CLI::App* run = app.add_subcommand("run", "run a scenario (or continue from a checkpoint)");
    run->add_option("scenario", line.scenario, "scenario file (.toml)");
    run->add_option("--restart", line.restart, "continue from this checkpoint.h5");
    run->add_option("-o,--output", line.output, "output folder (default out/<scenario name>)");
    front.addThreadsFlag(*run, "threads (default: the scenario's, 0 = all)");
    line.runEndTime = run->add_option("--end-time", line.endTime,
                                      "simulated end time in s (overrides the scenario)")
                          ->check(cli::FinitePositive);
    line.runShoeSpeed = run->add_option("--shoe-speed", line.shoeSpeed,
                                        "die fill: shoe speed in m/s (overrides the scenario)")
                            ->check(cli::FinitePositive);
    run->add_option("--max-memory", line.maxMemory,
                    "refuse a run estimated to need more (default 80% of RAM), e.g. 8GiB");
    front.addQuietFlag(*run, "no progress output");
}

void declareSweep(CLI::App& app, cli::ProgramFront& front, SdfdemCommandLine& line) {
    CLI::App* sweep = app.add_subcommand("sweep",
                                         "run a die fill at several shoe speeds and fit "
                                         "the critical-velocity law");
    line.sweepCommand = sweep;
    sweep->add_option("scenario", line.scenario, "die-fill scenario file (.toml)")->required();
    sweep->add_option("--shoe-speed", line.speeds, "speeds in m/s, comma-separated")->required();
    sweep->add_option("-o,--output", line.output, "output folder (default out/sweep_<name>)");
    sweep->add_option("--jobs", line.sweep.jobs, "runs at once (default: one per core)")
        ->check(cli::WholeNumber);
    line.sweepEndTime =
        sweep->add_option("--end-time", line.endTime, "simulated end time of each run, s")
            ->check(cli::FinitePositive);
    front.addQuietFlag(*sweep, "no progress output");
}

}  // namespace

void declareSdfdemCommandLine(CLI::App& app, cli::ProgramFront& front, SdfdemCommandLine& line) {
    app.require_subcommand(1);
    declareRun(app, front, line);
    declareSweep(app, front, line);
}

}  // namespace sdfdem
