// The files a run writes as it goes: snapshots (snapshots.h5, snapshots.xdmf, walls.h5 with the
// walls' surfaces, snapshot_file.h), series.csv, checkpoint.h5, and for a die fill diefill.h5
// (die_fill_observer.h) — each when OutputCadence says it is due.
//
// A fresh run first removes the files an earlier run left in the directory (so that nothing
// stale is mixed in), then starts every file with the t = 0 series row and snapshot. A restart
// resumes them instead: series.csv and the snapshots keep what was written up to the checkpoint.
//
// Example:
//   RunOutputs outputs(config, sim, endStep, nullptr);   // creates config.outputDir
//   while (sim.stepCount() < endStep) {
//       sim.step();
//       outputs.afterStep(sim);
//   }
//   outputs.writeLastSnapshot(sim);
//   outputs.saveCheckpoint(sim);
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include "solver/output/series_file.h"
#include "solver/output/snapshot_file.h"
#include "solver/run/output_cadence.h"
#include "solver/run/run_config.h"
#include "solver/run/run_summary.h"

namespace sdfdem {

class DieFillObserver;

/// Checks the run's destination before any work: -o DIR is a directory or can be made one,
/// and none of the files the run writes there is its scenario, a wall's grid or (but for a
/// restart's own checkpoint.h5) the checkpoint it restarts from. Throws UsageError naming -o.
/// @param restart  the checkpoint of a restart; empty for a fresh run
void checkRunDestination(const RunConfig& config, const std::filesystem::path& restart);

class RunOutputs {
  public:
    /// Creates the output directory (checked by checkRunDestination before), extracts the walls'
    /// surfaces, and starts or resumes snapshots and series.csv. `config` and `dieFill` must
    /// outlive this.
    /// @param config   the run's scenario, checkpoint (restart) and output directory
    /// @param sim      initialised or restored
    /// @param endStep  the run's last step (no interval checkpoint is taken there)
    /// @param dieFill  the die fill's observer, whose columns the series rows get; may be null
    /// @param writes   false on the ranks of an MPI run but rank 0: they keep the cadence and
    ///                 share the state when an output is due (Simulation::shareState, a
    ///                 collective), and write nothing
    /// @throws UsageError when the directory cannot be written, InputError from the files
    RunOutputs(const RunConfig& config, Simulation& sim, std::uint64_t endStep,
               DieFillObserver* dieFill, bool writes = true);

    /// After a step: the series row, snapshot and checkpoint that are due, in this order.
    void afterStep(Simulation& sim);
    /// The state of the last step, unless it has its snapshot already.
    void writeLastSnapshot(Simulation& sim);
    /// checkpoint.h5 (and diefill.h5) of the state now.
    void saveCheckpoint(Simulation& sim);

    const std::filesystem::path& directory() const { return dir_; }
    const SnapshotCost& snapshotCost() const { return snapshotCost_; }

  private:
    void appendSeries(Simulation& sim);
    void writeSnapshot(Simulation& sim);

    const Scenario& scenario_;
    std::filesystem::path dir_;
    DieFillObserver* dieFill_;
    OutputCadence cadence_;
    std::optional<SnapshotWriter> snapshots_;
    std::optional<SeriesFile> series_;
    SnapshotCost snapshotCost_;
    bool writes_;
};

}  // namespace sdfdem
