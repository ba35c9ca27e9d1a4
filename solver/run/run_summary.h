// summary.json: what a run did, for the user and for scripts (`sdfdem sweep` reads each run's
// fill ratio from it). Written atomically at the end of a run, and after an interrupt.
//
//   scenario   its file (absolute), name and full text
//   inputs     time step, end time, contact time and their ratio, skin, threads, seed, number of
//              walls, the checkpoint restarted from ("" for a fresh run)
//   interrupted, wall_clock_s (the step loop), total_wall_clock_s, steps (of this process),
//   particles, steps_per_s, particle_steps_per_s, neighbour_rebuilds, simd (the build's level)
//   final      time, step, kinetic energy, particle counts (inserted, lost, their ids and where
//              they left), contacts, the largest overlaps (last step, whole run), state_sha256
//   overlap    the run's largest overlaps by phase and kind (overlap_record.h)
//   die_fill   (a die fill only) phase, shoe speed, cavity volume, the phases' times, projected
//              area mid-stroke, bulk density, die mass, fill ratio δ and the mass balance
//
// Example:
//   const nlohmann::json j = runSummary(scenario, sim, facts, overlaps, nullptr);
//   writeRunSummary(dir / "summary.json", j);
#pragma once

#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "solver/engine/simulation.h"

namespace sdfdem {

class DieFillObserver;
class OverlapRecord;

/// What this process's snapshots cost: for summary.json, and for judging the compression.
struct SnapshotCost {
    std::uint64_t written = 0;  ///< snapshot files written by this process
    std::uint64_t bytes = 0;    ///< their sizes on disk (index files and walls.h5 not counted)
    double seconds = 0.0;       ///< wall clock spent gathering and writing them
};

/// What the simulation does not hold about the run.
/// An input file of a run and the SHA-256 of its bytes.
struct HashedFile {
    std::filesystem::path path;
    std::string sha256;
};

/// Each grid file the scenario's walls read (once each, in the walls' order), hashed.
std::vector<HashedFile> hashGridFiles(const Scenario& scenario);

struct RunFacts {
    std::filesystem::path restartedFrom;  ///< the checkpoint, or empty for a fresh run
    bool interrupted = false;
    std::uint64_t steps = 0;            ///< steps taken by this process
    double loopSeconds = 0.0;           ///< wall clock of the step loop
    double totalSeconds = 0.0;          ///< wall clock of the whole run so far
    std::vector<HashedFile> gridFiles;  ///< hashGridFiles, as the run started
    SnapshotCost snapshots;             ///< RunOutputs::snapshotCost at the end
    /// On MPI ranks: the least seconds any rank spent in the step's collectives. The slowest
    /// rank waits for nobody, so this is nearly what moving the bytes cost; rank 0's own time
    /// also holds its waiting for the slowest. 0 in one process.
    double leastSecondsInCollectives = 0.0;
};

/// Collective: the least of every rank's `seconds` (one allgather; `seconds` in one process).
double leastOverRanks(const RankGroup& ranks, double seconds);

/// @param scenario  as run (with the command line's overrides)
/// @param sim       at the end of the run
/// @param dieFill   the die fill's observer, or null
nlohmann::json runSummary(const Scenario& scenario, const Simulation& sim, const RunFacts& facts,
                          const OverlapRecord& overlaps, const DieFillObserver* dieFill);

/// Writes `summary` (indented by 2) atomically. @throws UsageError when it cannot be written
void writeRunSummary(const std::filesystem::path& path, const nlohmann::json& summary);

}  // namespace sdfdem
