#include "solver/run/run_config.h"

#include <fmt/format.h>

#include "core/error.h"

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
    if (options.threads >= 0) scenario.simulation.threads = options.threads;
    // A restart goes on to the end the interrupted run was heading for, unless told otherwise.
    if (checkpoint) scenario.simulation.endTime = checkpoint->endTime;
    if (options.endTime) {
        if (!(*options.endTime > 0.0))
            throw UsageError(fmt::format("--end-time {} must be > 0", *options.endTime));
        scenario.simulation.endTime = *options.endTime;
    }
    if (options.shoeSpeed) {
        if (!scenario.dieFill.enabled)
            throw UsageError(
                fmt::format("--shoe-speed: {} has no [die_fill] section", scenario.file.string()));
        if (!(*options.shoeSpeed > 0.0))
            throw UsageError(fmt::format("--shoe-speed {} must be > 0 (m/s)", *options.shoeSpeed));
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
