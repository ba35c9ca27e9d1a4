// `sdfdem run`: a scenario from file to finished output directory.
//
// Order of work, so that bad input never leaves a half-written directory: resolve the inputs
// (run_config.h: the scenario or the checkpoint read, the overrides checked), load and check
// every wall, check the time step, do the t = 0 insertions (or restore the checkpoint's state)
// and integrate a die fill's cavity volume — all before the output directory is touched. Then
// the outputs (run_outputs.h), the step loop with series rows, snapshots and checkpoints when
// they are due (output_cadence.h) and a die fill's front views (die_fill_observer.h), and at
// the end a last snapshot, a die fill's pictures, checkpoint.h5 and summary.json (run_summary.h,
// written atomically). Ctrl-C stops at the end of the current step, writes a checkpoint and the
// summary (no pictures), and the program exits with 130. Under MPI every rank runs this, in
// step with the others; rank 0 alone writes, and a stop signal on any rank stops all of them
// at the end of the same step.
//
// Example:
//   RunOptions o;
//   o.scenario = "scenarios/validation_drop.toml";
//   RunResult r = runScenario(o, progress);
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/progress.h"
#include "solver/engine/rank_group.h"

namespace sdfdem {

struct RunOptions {
    std::filesystem::path scenario;   ///< the scenario file (unless restarting)
    std::filesystem::path restart;    ///< a checkpoint.h5 to continue from
    std::filesystem::path outputDir;  ///< empty: out/<name> (restart: the checkpoint's folder)
    int threads = -1;                 ///< < 0: the scenario's setting
    std::optional<double> endTime;    ///< overrides [simulation] end_time
    std::optional<double> shoeSpeed;  ///< overrides [die_fill] shoe_speed
    std::string maxMemory;            ///< --max-memory ("8GiB"); empty: 80% of the RAM
    /// The ranks of an MPI run (rank_group.h): each makes the same run, rank 0 writes it.
    const RankGroup* ranks = &singleProcess();
};

struct RunResult {
    std::filesystem::path outputDir;
    bool interrupted = false;
    std::uint64_t steps = 0;
    double wallClockSeconds = 0.0;
    std::string stateHash;
    bool leak = false;       ///< die fill: the mass balance failed or particles entered walls
    double fillRatio = 0.0;  ///< die fill: δ at the end
};

RunResult runScenario(const RunOptions& options, Progress& progress);

}  // namespace sdfdem
