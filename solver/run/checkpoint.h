// checkpoint.h5: the full state of a run, so that `sdfdem run --restart checkpoint.h5`
// continues exactly as if the run had not stopped (docs/design.md, "Threads, and why results
// are bit-identical").
//
// Besides positions and velocities that means the forces of the last evaluation (the next
// half-kick uses them), every tangential spring, the positions at the last neighbour rebuild
// (the restarted run rebuilds the same lists from them, so forces are summed in the same order)
// and the output counters. The scenario's text is embedded, so a checkpoint restarts on its own.
//
// Example:
//   writeCheckpoint("out/run/checkpoint.h5",
//                   {sim.state(), counters, scenario.simulation.endTime, DieFillState{},
//                    std::filesystem::absolute(scenario.file), scenario.text, thisBuild()});
//   Checkpoint c = readCheckpoint("out/run/checkpoint.h5");
#pragma once

#include <filesystem>
#include <string>

#include "solver/diefill/die_fill.h"
#include "solver/engine/simulation.h"
#include "solver/output/build_attributes.h"

namespace sdfdem {

/// Where the outputs of a run stand, so a restart continues their numbering.
struct OutputCounters {
    std::uint64_t nextSnapshot = 0;  ///< index k of the next snapshot at k · interval
    std::uint64_t nextSeries = 0;
    std::uint64_t nextCheckpoint = 1;
    std::uint64_t lastSnapshotStep = ~0ull;  ///< step of the last snapshot written
};

struct Checkpoint {
    SimulationState state;
    OutputCounters counters;
    double endTime = 0.0;                ///< the run's end time (with --end-time applied)
    DieFillState dieFill;                ///< the die-filling job's phase (when it has one)
    std::filesystem::path scenarioFile;  ///< absolute
    std::string scenarioText;
    BuildRecord build;  ///< the build that wrote it (sdfdem writes thisBuild())
};

/// Writes atomically (temporary file, then rename).
void writeCheckpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

/// Throws InputError naming the file and dataset when it is not an sdfdem checkpoint.
Checkpoint readCheckpoint(const std::filesystem::path& path);

/// Whether the running build may continue a checkpoint written by `written`. A run continues
/// bit-identically only within one build of the same sources; the SIMD level does not matter
/// (an SSE2 and an AVX2 build end a run in the same state: tests/determinism_test.cpp).
/// - another commit: throws UsageError (exit 2) with both commits and the fix (the build that wrote
/// it,
///   or the scenario from the start);
/// - the same commit: continues; returns a warning when that cannot be checked (uncommitted
///   changes, an unknown commit, a checkpoint from before builds were recorded);
/// - a different SIMD level only: continues, and says why.
/// @return a warning to print, or empty
std::string checkpointBuildNote(const BuildRecord& written, const BuildRecord& running,
                                const std::filesystem::path& checkpoint);

}  // namespace sdfdem
