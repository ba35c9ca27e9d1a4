#include "solver/run/run_config.h"

#include <cmath>

#include <fmt/format.h>

#include "core/error.h"
#include "core/thread_count.h"

namespace sdfdem {

namespace {

/// The scenario of a fresh run from its file; of a restart from the checkpoint's copy, which
/// still names the file it came from.
Scenario readScenario(const RunOptions& options, const std::optional<Checkpoint>& checkpoint) {
    if (!checkpoint) return loadScenarioFile(options.scenario);
    Scenario scenario = parseScenario(checkpoint->scenarioText, checkpoint->scenarioFile);
    scenario.file = checkpoint->scenarioFile;
    return scenario;
}

void applyOverrides(const RunOptions& options, const std::optional<Checkpoint>& checkpoint,
                    Scenario& scenario) {
    // --threads was checked by the program; the scenario's count is checked here, as it.
    if (options.threads >= 0)
        scenario.simulation.threads = options.threads;
    else
        scenario.simulation.threads =
            checkedThreadCount(scenario.simulation.threads, "sdfdem",
                               fmt::format("{}: [simulation] threads =", scenario.file.string()));
    // A restart goes on to the end the interrupted run was heading for, unless told otherwise.
    if (checkpoint) scenario.simulation.endTime = checkpoint->endTime;
    if (options.endTime) {
        const double t = *options.endTime;
        if (!(t > 0.0 && std::isfinite(t)))
            throw UsageError(fmt::format("--end-time {}: must be a finite time > 0 (s)", t));
        if (checkpoint && t < checkpoint->state.time)
            throw UsageError(
                fmt::format("--end-time {}: the checkpoint is already at t = {:.6g} s", t,
                            checkpoint->state.time),
                "give a later end time, or none to go on to the interrupted run's end");
        scenario.simulation.endTime = t;
    }
    if (options.shoeSpeed) {
        if (!scenario.dieFill.enabled)
            throw UsageError(
                fmt::format("--shoe-speed: {} has no [die_fill] section", scenario.file.string()));
        if (!(*options.shoeSpeed > 0.0 && std::isfinite(*options.shoeSpeed)))
            throw UsageError(fmt::format("--shoe-speed {}: must be a finite speed > 0 (m/s)",
                                         *options.shoeSpeed));
        scenario.dieFill.shoeSpeed = *options.shoeSpeed;
    }
}

}  // namespace

RunConfig resolveRunConfig(const RunOptions& options) {
    RunConfig config;
    if (!options.restart.empty()) config.checkpoint = readCheckpoint(options.restart);
    config.scenario = readScenario(options, config.checkpoint);
    applyOverrides(options, config.checkpoint, config.scenario);
    config.outputDir = options.outputDir;
    if (config.outputDir.empty())
        config.outputDir = config.checkpoint
                               ? options.restart.parent_path()
                               : std::filesystem::path("out") / config.scenario.simulation.name;
    return config;
}

}  // namespace sdfdem
