// A fixed-hash determinism test, as Box2D's cross-platform determinism test does it: a small
// but complete run (tests/data/determinism.toml: 300 spheres poured into a box of planes with
// sliding and rolling friction, settling, then pushed by a moving wall) must end in exactly the
// state whose SHA-256 is committed below. The test is built twice, against the engine at the
// build's SIMD level (AVX2 on a machine that runs it) and against sdfdem_engine_sse2 at the
// x86-64 baseline, and both must give the same constant: the pair batches
// (solver/engine/pair_force_batch.h) compute bit for bit the scalar law at any SIMD width.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "solver/engine/simulation.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {
namespace {

// The final Simulation::stateHash() of tests/data/determinism.toml, equal to state_sha256 in
// the summary.json of `sdfdem run tests/data/determinism.toml`.
//
// A change of the physics (the contact law, the integration, the order of a sum, the
// insertion's draws) changes this hash: such a change updates the constant in the same commit
// and says in the commit message why the state changed. A refactor must leave it alone.
constexpr const char* kFinalStateHash =
    "e40ce4218c1827c555ce485b1b13fe96737179647db9a89b57c093ad345d5ab6";

TEST(Determinism, FixedScenarioEndsInTheCommittedStateHash) {
    const Scenario scenario = loadScenarioFile(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
    Simulation sim(scenario);
    sim.initialize();
    // As many steps as `sdfdem run` takes to reach end_time.
    const double dt = scenario.simulation.timeStep;
    const auto steps = static_cast<std::uint64_t>(std::llround(scenario.simulation.endTime / dt));
    std::uint64_t mostPairContacts = 0;
    while (sim.stepCount() < steps) {
        sim.step();
        mostPairContacts = std::max(mostPairContacts, sim.statistics().pairContacts);
    }

    // The run did what it is there for: every sphere inserted and kept, a bed with several
    // contacts per sphere (the pair batches), and the pusher moved in by 0.4 mm and touching.
    EXPECT_EQ(sim.insertedCount(), 300u);
    EXPECT_TRUE(sim.lost().empty());
    EXPECT_GT(mostPairContacts, 300u);
    EXPECT_GT(sim.statistics().wallContacts, 0u);
    const double pusher = 0.004 - 0.02 * (0.06 - 0.04);
    const Particles& p = sim.particles();
    double reach = -1.0;
    for (std::size_t k = 0; k < p.size(); ++k)
        reach = std::max(reach, p.position[k].x() + p.radius[k]);
    EXPECT_GT(reach, pusher);  // overlapping the pusher where it stopped
    EXPECT_LT(reach, pusher + 0.02 * 0.8e-3);

    EXPECT_EQ(sim.stateHash(), kFinalStateHash) << "engine built at SIMD " << SDFDEM_SIMD_LEVEL;
}

// Bit-identical whatever the thread count (docs/design.md, "Threads, and why results are
// bit-identical"): the scenario's two threads above, one, and three — more than this machine's
// two cores, which the program would lower but the engine takes as asked.
TEST(Determinism, OneAndThreeThreadsEndInTheSameStateHash) {
    for (int threads : {1, 3}) {
        Scenario scenario = loadScenarioFile(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
        scenario.simulation.threads = threads;
        Simulation sim(scenario);
        sim.initialize();
        const auto steps = static_cast<std::uint64_t>(
            std::llround(scenario.simulation.endTime / scenario.simulation.timeStep));
        while (sim.stepCount() < steps) sim.step();
        EXPECT_EQ(sim.stateHash(), kFinalStateHash) << threads << " threads";
    }
}

TEST(Determinism, EngineBuiltAtTheSimdLevelItNames) {
    // The test is compiled with its engine's flags: -march=x86-64-v3 for AVX2, none for SSE2.
#ifdef __AVX2__
    EXPECT_STREQ(SDFDEM_SIMD_LEVEL, "AVX2");
#else
    EXPECT_STREQ(SDFDEM_SIMD_LEVEL, "SSE2");
#endif
}

}  // namespace
}  // namespace sdfdem
