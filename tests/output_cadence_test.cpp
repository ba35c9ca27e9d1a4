// When a run's outputs are due (solver/run/output_cadence.h): the first step at or past each
// multiple of an interval, one output per step however many multiples it passes, every 100
// steps without an interval, a die fill's measure interval, no interval checkpoint at the last
// step, and a restart's counters continued.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "solver/run/output_cadence.h"

namespace sdfdem {
namespace {

/// The steps 1 … steps at which the series is due with time step dt, writing whenever it is.
std::vector<std::uint64_t> seriesSteps(OutputCadence& cadence, double dt, std::uint64_t steps) {
    std::vector<std::uint64_t> written;
    for (std::uint64_t s = 1; s <= steps; ++s) {
        const double t = static_cast<double>(s) * dt;
        if (!cadence.seriesDue(t, s)) continue;
        written.push_back(s);
        cadence.seriesWritten(t);
    }
    return written;
}

TEST(OutputCadence, SeriesRowsAtTheFirstStepWithinHalfAStepOfEachMultiple) {
    Scenario s;
    s.output.seriesInterval = 0.01;
    const double dt = 0.003;
    OutputCadence cadence(s, dt, 1000, OutputCounters{});
    cadence.startFresh();
    // k · 0.01 − dt/2: 0.0085 → step 3 (t = 0.009), 0.0185 → step 7 (0.021, step 6 is 0.018),
    // 0.0285 → 10, 0.0385 → 13, 0.0485 → 17.
    EXPECT_EQ(seriesSteps(cadence, dt, 17), (std::vector<std::uint64_t>{3, 7, 10, 13, 17}));
    EXPECT_EQ(cadence.counters().nextSeries, 6u);
}

TEST(OutputCadence, AStepPastSeveralMultiplesWritesOneRow) {
    Scenario s;
    s.output.seriesInterval = 0.001;
    const double dt = 0.0025;  // 2.5 intervals per step
    OutputCadence cadence(s, dt, 1000, OutputCounters{});
    cadence.startFresh();
    EXPECT_EQ(seriesSteps(cadence, dt, 6), (std::vector<std::uint64_t>{1, 2, 3, 4, 5, 6}));
    // After t = 0.015 the next is k = 17: 0.016 is within half a step, so this step took it.
    EXPECT_EQ(cadence.counters().nextSeries, 17u);
}

TEST(OutputCadence, WithoutAnIntervalEvery100StepsAndADieFillAtItsMeasureInterval) {
    Scenario plain;
    OutputCadence every100(plain, 1e-3, 1000, OutputCounters{});
    every100.startFresh();
    EXPECT_EQ(seriesSteps(every100, 1e-3, 350), (std::vector<std::uint64_t>{100, 200, 300}));

    Scenario fill;
    fill.dieFill.enabled = true;
    fill.dieFill.measureInterval = 0.05;
    OutputCadence measured(fill, 1e-2, 1000, OutputCounters{});
    measured.startFresh();
    EXPECT_EQ(seriesSteps(measured, 1e-2, 16), (std::vector<std::uint64_t>{5, 10, 15}));
}

TEST(OutputCadence, SnapshotsOnlyWithAnIntervalAndTheLastOneOnlyIfNotWritten) {
    Scenario none;
    OutputCadence without(none, 1e-3, 100, OutputCounters{});
    without.startFresh();
    for (std::uint64_t s = 1; s <= 100; ++s)
        EXPECT_FALSE(without.snapshotDue(static_cast<double>(s) * 1e-3)) << s;

    Scenario s;
    s.output.snapshotInterval = 0.01;
    OutputCadence cadence(s, 1e-3, 100, OutputCounters{});
    cadence.snapshotWritten(0);  // the t = 0 snapshot
    cadence.startFresh();
    EXPECT_TRUE(cadence.hasSnapshotOf(0));
    EXPECT_FALSE(cadence.snapshotDue(0.009));
    ASSERT_TRUE(cadence.snapshotDue(0.00999));  // step 10, its time rounded below 0.01
    cadence.snapshotWritten(10);
    cadence.advanceSnapshots(0.00999);
    EXPECT_EQ(cadence.counters().nextSnapshot, 2u);
    EXPECT_TRUE(cadence.hasSnapshotOf(10));
    EXPECT_FALSE(cadence.hasSnapshotOf(11));
}

TEST(OutputCadence, NoIntervalCheckpointAtTheLastStepAndTheCounterAdvancesFirst) {
    Scenario s;
    s.output.checkpointInterval = 0.05;
    const double dt = 0.01;
    OutputCadence cadence(s, dt, 10, OutputCounters{});
    cadence.startFresh();
    EXPECT_EQ(cadence.counters().nextCheckpoint, 1u);
    EXPECT_FALSE(cadence.checkpointDue(0.04, 4));
    ASSERT_TRUE(cadence.checkpointDue(0.05, 5));
    cadence.advanceCheckpoints(0.05);
    EXPECT_EQ(cadence.counters().nextCheckpoint, 2u);  // what the checkpoint at t = 0.05 stores
    // t = 0.1 is a multiple, but step 10 is the end, which writes its own checkpoint.
    EXPECT_FALSE(cadence.checkpointDue(0.1, 10));
}

TEST(OutputCadence, ARestartContinuesTheCheckpointsCounters) {
    Scenario s;
    s.output.seriesInterval = 0.01;
    s.output.snapshotInterval = 0.02;
    OutputCounters counters;
    counters.nextSeries = 4;
    counters.nextSnapshot = 2;
    counters.lastSnapshotStep = 30;
    const double dt = 1e-3;
    OutputCadence cadence(s, dt, 1000, counters);  // restarted at step 30, t = 0.03
    EXPECT_TRUE(cadence.hasSnapshotOf(30));
    EXPECT_FALSE(cadence.seriesDue(0.031, 31));
    EXPECT_TRUE(cadence.seriesDue(0.040, 40));
    EXPECT_FALSE(cadence.snapshotDue(0.031));
    EXPECT_TRUE(cadence.snapshotDue(0.040));
}

}  // namespace
}  // namespace sdfdem
