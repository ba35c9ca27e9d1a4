// sdfdem: the DEM solver's command line. A thin main over solver/run_job.h.
//
//   sdfdem run SCENARIO.toml [-o DIR] [--threads N] [--end-time T] [--quiet]
//   sdfdem run --restart DIR/checkpoint.h5 [--end-time T]
//
// Exit codes: 0 done, 1 bad data (an unreadable file), 2 bad scenario or command line,
// 130 interrupted (a checkpoint was written), 3 internal error.
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "core/error.h"
#include "core/progress.h"
#include "sdfgrid/grid_io.h"
#include "solver/run_job.h"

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
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    try {
        if (scenario.empty() == restart.empty())
            throw UsageError("give a scenario file or --restart CHECKPOINT (one of them)",
                             "e.g. sdfdem run scenarios/validation_drop.toml");
        options.scenario = scenario;
        options.restart = restart;
        options.outputDir = output;
        if (endTime >= 0.0) options.endTime = endTime;
        initializeOpenVdb();
        Progress progress(quiet ? Progress::Mode::Quiet : Progress::Mode::Auto, "sdfdem");
        Progress::installInterruptHandler();
        const RunResult r = runScenario(options, progress);
        if (!quiet)
            std::printf("%s %llu steps in %.1f s; results in %s\n",
                        r.interrupted ? "interrupted after" : "done:",
                        static_cast<unsigned long long>(r.steps), r.wallClockSeconds,
                        r.outputDir.string().c_str());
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
