#include "solver/run/output_cadence.h"

#include <cmath>

namespace sdfdem {

namespace {

/// Series rows every this many steps when there is no series interval.
constexpr std::uint64_t kSeriesEvery = 100;

}  // namespace

OutputCadence::OutputCadence(const Scenario& scenario, double dt, std::uint64_t endStep,
                             const OutputCounters& counters)
    : seriesInterval_(scenario.output.seriesInterval),
      snapshotInterval_(scenario.output.snapshotInterval),
      checkpointInterval_(scenario.output.checkpointInterval),
      dt_(dt),
      endStep_(endStep),
      counters_(counters) {
    if (scenario.dieFill.enabled && seriesInterval_ <= 0.0)
        seriesInterval_ = scenario.dieFill.measureInterval;
}

void OutputCadence::startFresh() {
    counters_.nextSeries = 1;
    counters_.nextSnapshot = 1;
}

bool OutputCadence::due(double time, double interval, std::uint64_t k) const {
    return time >= static_cast<double>(k) * interval - 0.5 * dt_;
}

std::uint64_t OutputCadence::indexAfter(double time, double interval) const {
    return static_cast<std::uint64_t>(std::floor((time + 0.5 * dt_) / interval)) + 1;
}

bool OutputCadence::seriesDue(double time, std::uint64_t step) const {
    return seriesInterval_ > 0.0 ? due(time, seriesInterval_, counters_.nextSeries)
                                 : step % kSeriesEvery == 0;
}

void OutputCadence::seriesWritten(double time) {
    counters_.nextSeries =
        seriesInterval_ > 0.0 ? indexAfter(time, seriesInterval_) : counters_.nextSeries + 1;
}

bool OutputCadence::snapshotDue(double time) const {
    return snapshotInterval_ > 0.0 && due(time, snapshotInterval_, counters_.nextSnapshot);
}

void OutputCadence::advanceSnapshots(double time) {
    counters_.nextSnapshot = indexAfter(time, snapshotInterval_);
}

bool OutputCadence::checkpointDue(double time, std::uint64_t step) const {
    return checkpointInterval_ > 0.0 && due(time, checkpointInterval_, counters_.nextCheckpoint) &&
           step < endStep_;
}

void OutputCadence::advanceCheckpoints(double time) {
    counters_.nextCheckpoint = indexAfter(time, checkpointInterval_);
}

}  // namespace sdfdem
