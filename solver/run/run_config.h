// The inputs of one run, resolved before anything is written: the scenario (from its file, or
// the copy a checkpoint embeds), the command line's overrides applied and checked, the
// checkpoint itself when restarting, and the output directory.
//
// A restart goes on to the end time the interrupted run was heading for (stored in the
// checkpoint) unless --end-time says otherwise; its outputs stay beside its checkpoint unless
// -o says otherwise.
//
// Example:
//   RunOptions o;
//   o.scenario = "scenarios/diefill_cylinder.toml";
//   o.shoeSpeed = 0.2;
//   const RunConfig c = resolveRunConfig(o);
//   // c.scenario.dieFill.shoeSpeed == 0.2, c.outputDir == "out/diefill_cylinder"
#pragma once

#include <filesystem>
#include <optional>

#include "solver/run/checkpoint.h"
#include "solver/run/run_job.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

struct RunConfig {
    Scenario scenario;                     ///< with the overrides applied
    std::optional<Checkpoint> checkpoint;  ///< set when restarting
    std::filesystem::path outputDir;
};

/// Reads the scenario or the checkpoint and applies --threads, --end-time and --shoe-speed.
/// Touches no output.
/// @param options  the command line's choices
/// @return the scenario to run, the checkpoint (restart only) and the output directory
/// @throws UsageError for an end time or shoe speed ≤ 0, or a shoe speed without [die_fill];
///         InputError / UsageError from reading the scenario or the checkpoint
RunConfig resolveRunConfig(const RunOptions& options);

}  // namespace sdfdem
