#include "solver/run/run_job.h"

#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/memory_size.h"
#include "solver/diefill/die_fill_observer.h"
#include "solver/diefill/die_opening_check.h"
#include "solver/engine/simulation.h"
#include "solver/run/checkpoint.h"
#include "solver/run/overlap_record.h"
#include "solver/run/run_config.h"
#include "solver/run/run_memory.h"
#include "solver/run/run_outputs.h"
#include "solver/run/run_progress.h"
#include "solver/run/run_summary.h"

namespace sdfdem {

namespace {

/// The t = 0 insertions and first forces of a fresh run, or the checkpoint's state.
void startSimulation(Simulation& sim, const RunConfig& config, const RunOptions& options,
                     Progress& progress) {
    if (!config.checkpoint) {
        progress.beginStage("insert", 1);
        sim.initialize();
        progress.endStage();
        return;
    }
    const SimulationState& state = config.checkpoint->state;
    if (state.insertionDone.size() != config.scenario.insertions.size())
        throw InputError(
            fmt::format("{}: the checkpoint's scenario has {} insertions, its state {}",
                        options.restart.string(), config.scenario.insertions.size(),
                        state.insertionDone.size()));
    sim.restore(state);
}

/// The die fill's observer (with its cavity volume), when the scenario is a die fill.
std::optional<DieFillObserver> startDieFill(const RunConfig& config, Simulation& sim,
                                            Progress& progress, bool writes) {
    std::optional<DieFillObserver> dieFill;
    if (!config.scenario.dieFill.enabled) return dieFill;
    checkParcelsPassDieOpening(config.scenario, sim, [&](const std::string& w) {
        progress.warning("sdfdem: warning: " + w);
    });
    progress.beginStage("cavity volume", 1);
    dieFill.emplace(config.scenario, sim, config.outputDir,
                    config.checkpoint ? &config.checkpoint->dieFill : nullptr,
                    config.checkpoint ? config.checkpoint->state.time : 0.0, writes);
    progress.endStage();
    reportDieFillStart(progress, config.scenario, *dieFill);
    return dieFill;
}

/// Steps the simulation; a state that stopped being finite ends the run with what the user can
/// go back to: the last checkpoint, written before the step that failed, if there is one.
void stepOrSayWhereToGoBack(Simulation& sim, const std::filesystem::path& dir) {
    try {
        sim.step();
    } catch (const NonFiniteState& e) {
        const std::filesystem::path checkpoint = dir / "checkpoint.h5";
        std::string back = fmt::format(
            "; no checkpoint was written before it ([output] checkpoint_interval keeps them)");
        if (std::filesystem::exists(checkpoint))
            back = fmt::format("; the last checkpoint, from before it, is {} (step {})",
                               checkpoint.string(), readCheckpoint(checkpoint).state.step);
        throw NonFiniteState(e.what(), e.hint() + back);
    }
}

/// Refuses, before any particle is placed, a run whose estimated memory is above the limit.
/// The limit is the machine's: the `ranksOnNode` ranks of an MPI run on it each hold every
/// particle, and share one copy of the wall grids.
void checkRunMemory(const Scenario& scenario, const std::string& maxMemory, int ranksOnNode) {
    const std::size_t limit =
        maxMemory.empty() ? defaultMemoryLimit() : parseByteSize(maxMemory, "--max-memory");
    const RunMemory need = estimateRunMemory(scenario);
    const double onNode = need.onMachine(ranksOnNode);
    if (!(onNode > static_cast<double>(limit))) return;
    const std::string what =
        ranksOnNode == 1
            ? fmt::format("about {} for its {:.3g} particles and walls", formatBytes(onNode),
                          need.particles)
            : fmt::format(
                  "about {} on this machine: {} for the {:.3g} particles on each of its "
                  "{} MPI ranks, and {} for the wall grids they share",
                  formatBytes(onNode), formatBytes(need.particleBytes), need.particles, ranksOnNode,
                  formatBytes(need.gridBytes));
    throw UsageError(
        fmt::format("{}: the run would need {}, more than the limit of {}", scenario.file.string(),
                    what, formatBytes(static_cast<double>(limit))),
        ranksOnNode == 1 ? "insert fewer or larger particles (a coarse grain), or raise "
                           "--max-memory (default: 80% of the RAM)"
                         : "start fewer ranks on each machine (more threads each: --threads), "
                           "insert fewer or larger particles, or raise --max-memory (default: "
                           "80% of the RAM, for all the ranks on a machine)");
}

std::vector<std::string> wallNames(const Scenario& scenario) {
    std::vector<std::string> names;
    for (const WallSpec& w : scenario.walls) names.push_back(w.name);
    return names;
}

}  // namespace

RunResult runScenario(const RunOptions& options, Progress& progress) {
    const auto wallStart = std::chrono::steady_clock::now();

    // 1. Everything that can be wrong with the input, before any output exists.
    const RunConfig config = resolveRunConfig(options);
    if (config.checkpoint) {
        const std::string note =
            checkpointBuildNote(config.checkpoint->build, thisBuild(), options.restart);
        if (!note.empty()) progress.warning("sdfdem: warning: " + note);
    }
    checkRunDestination(config, options.restart);  // and the destination, before any work
    const Scenario& scenario = config.scenario;
    const RankGroup& ranks = *options.ranks;
    const bool writes = ranks.rank() == 0;
    Simulation sim(
        scenario, [&](const std::string& w) { progress.warning("sdfdem: warning: " + w); }, ranks);
    checkRunMemory(scenario, options.maxMemory, ranks.ranksOnThisNode());  // before any particle
    // The die fill first: a restart mid-stroke must rebuild its lists with the shoe moving.
    std::optional<DieFillObserver> dieFill = startDieFill(config, sim, progress, writes);
    startSimulation(sim, config, options, progress);
    DieFillObserver* const fill = dieFill ? &*dieFill : nullptr;
    reportRunStart(progress, scenario, sim);

    // 2. Outputs: the directory, and the t = 0 row and snapshot of a fresh run.
    const std::uint64_t endStep =
        static_cast<std::uint64_t>(std::llround(scenario.simulation.endTime / sim.timeStep()));
    RunOutputs outputs(config, sim, endStep, fill, writes);

    // 3. The step loop, until end_time, the die fill's end or Ctrl-C.
    // The largest overlap of the whole run (since this process started), against the ≤ 1 % of
    // the diameter a stiffness choice should keep; where and when goes into summary.json.
    OverlapRecord overlaps;
    const std::vector<std::string> walls = wallNames(scenario);
    RunFacts facts;
    facts.restartedFrom = options.restart;
    facts.gridFiles = hashGridFiles(scenario);
    const std::uint64_t firstStep = sim.stepCount();
    StepLoopProgress loop(progress, scenario.simulation.name, sim, endStep);
    while (sim.stepCount() < endStep && !(fill && fill->done())) {
        const std::string phase = fill ? fill->phaseLabel() : "run";  // this step's phase
        // Every rank stops after the same step, whichever got the signal: the step's own
        // agreement on the drift carries it to all.
        sim.askToStop(progress.wasInterrupted());
        stepOrSayWhereToGoBack(sim, config.outputDir);
        overlaps.observe(sim, phase, walls);
        if (fill) fill->afterStep(sim);
        outputs.afterStep(sim);
        loop.afterStep(sim, fill);
        if (sim.stopAgreed()) {
            facts.interrupted = true;
            break;
        }
    }
    facts.loopSeconds = loop.finish();
    facts.steps = sim.stepCount() - firstStep;
    if (ranks.size() > 1)
        facts.leastSecondsInCollectives = leastOverRanks(ranks, ranks.traffic().seconds);

    // 4. The end (or the interruption): last snapshot, pictures, checkpoint, summary.
    outputs.writeLastSnapshot(sim);
    if (fill && !facts.interrupted) {
        progress.beginStage("fill maps, pictures", 1);
        fill->finish(sim);
        progress.endStage();
    }
    outputs.saveCheckpoint(sim);
    facts.snapshots = outputs.snapshotCost();
    facts.totalSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
    if (writes)
        writeRunSummary(config.outputDir / "summary.json",
                        runSummary(scenario, sim, facts, overlaps, fill));
    reportRunEnd(progress, sim, fill, overlaps);

    RunResult r;
    r.outputDir = config.outputDir;
    r.interrupted = facts.interrupted;
    r.steps = facts.steps;
    r.wallClockSeconds = facts.loopSeconds;
    r.stateHash = sim.stateHash();
    r.leak = fill && fill->leaked(sim);
    if (fill) r.fillRatio = fill->job().fillRatio(sim);
    return r;
}

}  // namespace sdfdem
