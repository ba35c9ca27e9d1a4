// sdfdem: the DEM solver's command line. A thin main over solver/run/run_job.h.
//
//   sdfdem run SCENARIO.toml [-o DIR] [--threads N] [--end-time T] [--quiet]
//   sdfdem run --restart DIR/checkpoint.h5 [--end-time T]
//   sdfdem sweep SCENARIO.toml --shoe-speed 0.05,0.1,0.2,0.4 [-o DIR] [--jobs N]
//
// Exit codes: 0 done, 1 bad data (an unreadable file) or a die fill whose mass balance
// failed, 2 bad scenario or command line,
// 130 interrupted (a checkpoint was written), 3 internal error.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "core/error.h"
#include "core/progress.h"
#include "core/stop_signal.h"
#include "sdfgrid/grid_io.h"
#include "solver/run/run_job.h"
#include "solver/diefill/sweep_job.h"

int main(int argc, char** argv) {
    using namespace sdfdem;
    CLI::App app{"sdfdem: DEM simulation of spheres against signed-distance walls"};
    app.require_subcommand(1);
    CLI::App* run = app.add_subcommand("run", "run a scenario (or continue from a checkpoint)");
    RunOptions options;
    std::string scenario, restart, output;
    double endTime = -1.0;
    bool quiet = false;
    run->add_option("scenario", scenario, "scenario file (.toml)");
    run->add_option("--restart", restart, "continue from this checkpoint.h5");
    run->add_option("-o,--output", output, "output folder (default out/<scenario name>)");
    run->add_option("--threads", options.threads, "threads (default: the scenario's, 0 = all)");
    run->add_option("--end-time", endTime, "simulated end time in s (overrides the scenario)");
    run->add_flag("-q,--quiet", quiet, "no progress output");
    double shoeSpeed = -1.0;
    run->add_option("--shoe-speed", shoeSpeed, "die fill: shoe speed in m/s (overrides the scenario)");

    CLI::App* sweep = app.add_subcommand("sweep", "run a die fill at several shoe speeds and fit "
                                                  "the critical-velocity law");
    SweepOptions sweepOptions;
    std::string sweepScenario, speeds, sweepOutput;
    sweep->add_option("scenario", sweepScenario, "die-fill scenario file (.toml)")->required();
    sweep->add_option("--shoe-speed", speeds, "speeds in m/s, comma-separated")->required();
    sweep->add_option("-o,--output", sweepOutput, "output folder (default out/sweep_<name>)");
    sweep->add_option("--jobs", sweepOptions.jobs, "runs at once (default: one per core)");
    sweep->add_option("--end-time", endTime, "simulated end time of each run, s");
    sweep->add_flag("-q,--quiet", quiet, "no progress output");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        if (sweep->parsed()) {
            sweepOptions.scenario = sweepScenario;
            sweepOptions.speeds = parseSpeeds(speeds, "--shoe-speed");
            sweepOptions.outputDir = sweepOutput;
            if (endTime >= 0.0) sweepOptions.endTime = endTime;
            Progress progress(quiet ? Progress::Mode::Quiet : Progress::Mode::Auto, "sdfdem");
            const SweepResult r = runSweep(sweepOptions, progress);
            std::printf("shoe speed (m/s)  fill ratio\n");
            for (const SweepPoint& p : r.points)
                std::printf("%16.4g  %s\n", p.speed,
                            p.ok ? fmt::format("{:.4f}", p.fillRatio).c_str() : "failed");
            if (r.fit) {
                std::printf("%s\n", r.fit->message.c_str());
                if (r.fit->ok())
                    std::printf("critical velocity v_c = %.4g ± %.2g m/s, exponent n = %.3g ± %.2g\n",
                                r.fit->vc, r.fit->vcStdError, r.fit->n, r.fit->nStdError);
            } else {
                std::printf("fewer than 3 successful runs: no fit\n");
            }
            std::printf("results in %s (sweep.csv)\n", r.outputDir.string().c_str());
            for (const SweepPoint& p : r.points)
                if (!p.ok) return 1;
            return 0;
        }
        if (shoeSpeed > 0.0) options.shoeSpeed = shoeSpeed;
        if (scenario.empty() == restart.empty())
            throw UsageError("give a scenario file or --restart CHECKPOINT (one of them)",
                             "e.g. sdfdem run scenarios/validation_drop.toml");
        options.scenario = scenario;
        options.restart = restart;
        options.outputDir = output;
        if (endTime >= 0.0) options.endTime = endTime;
        initializeOpenVdb();
        Progress progress(quiet ? Progress::Mode::Quiet : Progress::Mode::Auto, "sdfdem");
        installStopSignalHandlers();
        const RunResult r = runScenario(options, progress);
        if (!quiet)
            std::printf("%s %llu steps in %.1f s; results in %s\n",
                        r.interrupted ? "interrupted after" : "done:",
                        static_cast<unsigned long long>(r.steps), r.wallClockSeconds,
                        r.outputDir.string().c_str());
        if (r.leak) {
            std::fprintf(stderr,
                         "sdfdem: the mass balance failed or particles entered a wall; the "
                         "results are not trustworthy (exit 1)\n");
            return 1;
        }
        if (r.interrupted) {
            std::fprintf(stderr, "sdfdem: interrupted; continue with: sdfdem run --restart %s\n",
                         (r.outputDir / "checkpoint.h5").string().c_str());
            return 130;
        }
        return 0;
    } catch (const InputError& e) {
        std::fprintf(stderr, "sdfdem: error: %s\n", e.what());
        if (!e.hint().empty()) std::fprintf(stderr, "  hint: %s\n", e.hint().c_str());
        return e.exitCode();
    } catch (const Interrupted&) {
        return 130;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sdfdem: internal error: %s\n", e.what());
        return 3;
    }
}
