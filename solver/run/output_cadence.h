// When the outputs of a run are due: series rows, snapshots and checkpoints.
//
// An output with an interval is due at the times k · interval, each taken by the first step at
// or past it (within half a step, so that the rounding of k · interval never skips one); the
// next k then follows from the time reached, so a step that jumps past several multiples writes
// one output, not a burst. Series rows without an interval come every 100 steps (a die fill
// without one uses its measure_interval). Checkpoints with an interval are not taken at the last
// step, which writes its own. The indices k are OutputCounters, stored in a checkpoint, so a
// restart continues their numbering.
//
// Example:
//   OutputCadence cadence(scenario, sim.timeStep(), endStep, OutputCounters{});
//   cadence.startFresh();       // after writing the t = 0 row and snapshot
//   sim.step();
//   if (cadence.seriesDue(sim.time(), sim.stepCount())) {
//       series.append(sim);
//       cadence.seriesWritten(sim.time());
//   }
#pragma once

#include <cstdint>

#include "solver/run/checkpoint.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

class OutputCadence {
  public:
    /// @param scenario  its [output] intervals, and whether it is a die fill
    /// @param dt        the time step, s
    /// @param endStep   the run's last step
    /// @param counters  where the outputs stand: zero for a fresh run, a checkpoint's otherwise
    OutputCadence(const Scenario& scenario, double dt, std::uint64_t endStep,
                  const OutputCounters& counters);

    /// A fresh run has written its t = 0 series row and snapshot: the next ones are k = 1.
    void startFresh();

    bool seriesDue(double time, std::uint64_t step) const;
    void seriesWritten(double time);

    bool snapshotDue(double time) const;
    /// A snapshot was written at `step` (a due one, or the last one of the run).
    void snapshotWritten(std::uint64_t step) { counters_.lastSnapshotStep = step; }
    /// After a due snapshot: the next one is the first multiple of the interval after `time`.
    void advanceSnapshots(double time);
    /// True when the last snapshot written is of `step`.
    bool hasSnapshotOf(std::uint64_t step) const { return counters_.lastSnapshotStep == step; }

    bool checkpointDue(double time, std::uint64_t step) const;
    /// Counts the due checkpoint; call before writing it, so that it stores the next index.
    void advanceCheckpoints(double time);

    const OutputCounters& counters() const { return counters_; }

  private:
    /// Output times are k · interval, reached by the first step at or past them.
    bool due(double time, double interval, std::uint64_t k) const;
    /// The index of the first multiple of `interval` after `time` (half a step's tolerance).
    std::uint64_t indexAfter(double time, double interval) const;

    double seriesInterval_, snapshotInterval_, checkpointInterval_;
    double dt_;
    std::uint64_t endStep_;
    OutputCounters counters_;
};

}  // namespace sdfdem
