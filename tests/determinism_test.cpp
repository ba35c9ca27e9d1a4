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
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "solver/engine/simulation.h"
#include "solver/scenario/scenario.h"
#include "tests/thread_ranks.h"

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

/// The box of tests/data/determinism.toml with a stream of 0.5 mm spheres poured into it while
/// the pusher moves: 2,000 of them, four blocks when it ends (fewer than ranks at first); or as
/// many as 100,000 a second pour until `stop`.
Scenario pourIntoTheBox(const std::string& stop = "0.02") {
    std::ifstream in(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    const std::size_t from = text.find("[[insertion]]"), to = text.find("[output]");
    text.replace(from, to - from,
                 "[[insertion]]\nname = \"fill\"\nmaterial = \"glass\"\n"
                 "diameter = { distribution = \"normal\", mean = 0.5e-3, std = 0.05e-3, "
                 "min = 0.4e-3, max = 0.6e-3 }\npattern = \"stream\"\n"
                 "region = { min = [-0.0035, -0.0035, 0.006], max = [0.0035, 0.0035, 0.018] }\n"
                 "rate = 100000.0\nstop = " +
                     stop + "\nvelocity = [0.0, 0.0, -0.3]\n");
    for (const auto& [a, b] :
         {std::pair<std::string, std::string>{"time_step = 3e-6", "time_step = 1.5e-6"},
          {"end_time = 0.06", "end_time = 0.024"},
          {"start = 0.04, stop = 0.06", "start = 0.02, stop = 0.024"},
          {"threads = 2", "threads = 1"}})
        text.replace(text.find(a), a.size(), b);
    return parseScenario(text, "pour_into_the_box.toml");
}

// The same run shared between 3 ranks (played by threads: the engine sees only its
// RankGroup) ends in the plain process's state, and matches it wherever it is looked at
// between: each rank advances its own blocks and the halo of the others', and shareState()
// gives every rank the whole state. Unshared, the particles are refused, not stale. The ranks
// compare their busy times every 7 steps and cut again by the speeds measured each time
// (rank_balance.h): threads on two cores run at any speed, so blocks change ranks between
// rebuilds, at random, and the result does not move.
TEST(Determinism, RanksPlayedByThreadsEndInThePlainProcesssStateHash) {
    const Scenario scenario = pourIntoTheBox();
    const auto steps = static_cast<std::uint64_t>(
        std::llround(scenario.simulation.endTime / scenario.simulation.timeStep));
    constexpr std::uint64_t kLookEvery = 997;
    std::vector<double> energy;  // the plain run's kinetic energy at every look
    Simulation plain(scenario);
    plain.initialize();
    energy.push_back(plain.particles().kineticEnergy());
    while (plain.stepCount() < steps) {
        plain.step();
        if (plain.stepCount() % kLookEvery == 0)
            energy.push_back(plain.particles().kineticEnergy());
    }
    ASSERT_GT(plain.particles().size(), 3u * 512u) << "more than three blocks";
    const std::string expected = plain.stateHash();
    for (const int size : {3}) {  // two ranks are tested under mpirun (mpi_ranks_test.cpp)
        ThreadRanks group(size);
        std::vector<std::string> hashes(static_cast<std::size_t>(size));
        std::vector<int> energiesMatched(static_cast<std::size_t>(size), 0);
        std::vector<int> refused(static_cast<std::size_t>(size), 0);
        std::vector<int> movedBySpeed(static_cast<std::size_t>(size), 0);
        std::vector<std::thread> threads;
        for (int r = 0; r < size; ++r)
            threads.emplace_back([&, r] {
                ThreadRanks::Rank me(group, r);
                Simulation sim(scenario, {}, me);
                RankBalanceOptions balance;
                balance.checkEvery = 7;
                balance.threshold = 0.0;  // cut again at every comparison
                balance.leastSeconds = 0.0;
                sim.setRankBalance(balance);
                sim.initialize();
                std::size_t look = 0;
                const auto lookAtAll = [&] {
                    try {
                        (void)sim.particles();
                    } catch (const std::logic_error&) {
                        ++refused[static_cast<std::size_t>(r)];
                    }
                    sim.shareState();
                    if (sim.particles().kineticEnergy() == energy[look++])
                        ++energiesMatched[static_cast<std::size_t>(r)];
                };
                lookAtAll();  // before the first step: the forces of initialize()
                const auto sameCut = [](const std::vector<BlockRange>& a,
                                        const std::vector<BlockRange>& b) {
                    for (std::size_t k = 0; k < a.size(); ++k)
                        if (a[k].first != b[k].first || a[k].last != b[k].last) return false;
                    return a.size() == b.size();
                };
                while (sim.stepCount() < steps) {
                    const std::vector<BlockRange> before = sim.blockShares();
                    const std::uint64_t rebuilds = sim.rebuildCount();
                    const std::uint64_t cuts = sim.rankLoad().cutsBySpeed;
                    sim.step();
                    if (sim.rankLoad().cutsBySpeed > cuts && sim.rebuildCount() == rebuilds &&
                        !sameCut(before, sim.blockShares()))
                        ++movedBySpeed[static_cast<std::size_t>(r)];
                    if (sim.stepCount() % kLookEvery == 0) lookAtAll();
                }
                sim.shareState();
                hashes[static_cast<std::size_t>(r)] = sim.stateHash();
            });
        for (std::thread& t : threads) t.join();
        for (int r = 0; r < size; ++r) {
            SCOPED_TRACE(std::to_string(size) + " ranks, rank " + std::to_string(r));
            EXPECT_EQ(hashes[static_cast<std::size_t>(r)], expected);
            EXPECT_EQ(energiesMatched[static_cast<std::size_t>(r)],
                      static_cast<int>(energy.size()));
            // Looked at on a step without a rebuild, a rank's copy of the others is stale.
            EXPECT_GT(refused[static_cast<std::size_t>(r)], 0);
            EXPECT_GT(movedBySpeed[static_cast<std::size_t>(r)], 0);
            EXPECT_EQ(movedBySpeed[static_cast<std::size_t>(r)], movedBySpeed[0]);
        }
    }
}

// 300 spheres poured fill one block, not a whole one: on 3 ranks the last rank has no block,
// after the end of the particles, and the gathers of the state still give every rank the plain
// process's state.
TEST(Determinism, ARankWithNoBlockAfterTheLastParticleSharesTheRestOfTheState) {
    const Scenario scenario = pourIntoTheBox("0.003");
    constexpr std::uint64_t kSteps = 4000;
    Simulation plain(scenario);
    plain.initialize();
    while (plain.stepCount() < kSteps) plain.step();
    ASSERT_GT(plain.particles().size(), 0u);
    ASSERT_LT(plain.particles().size(), 512u) << "one block, not full";
    const std::string expected = plain.stateHash();
    constexpr int kRanks = 3;
    std::vector<std::string> hashes(kRanks), lastShares(kRanks);
    ThreadRanks::runOnEach(kRanks, [&](ThreadRanks::Rank& me) {
        const int r = me.rank();
        Simulation sim(scenario, {}, me);
        sim.setRankBalance(RankBalanceOptions{0, 1.05, 2e-3});  // the cut by weight alone
        sim.initialize();
        while (sim.stepCount() < kSteps) sim.step();
        const BlockRange last = sim.blockShares().back();
        lastShares[static_cast<std::size_t>(r)] =
            std::to_string(last.first) + "-" + std::to_string(last.last);
        sim.shareState();
        hashes[static_cast<std::size_t>(r)] = sim.stateHash();
    });
    for (int r = 0; r < kRanks; ++r) {
        SCOPED_TRACE("rank " + std::to_string(r));
        EXPECT_EQ(lastShares[static_cast<std::size_t>(r)], "1-1") << "the last rank has none";
        EXPECT_EQ(hashes[static_cast<std::size_t>(r)], expected);
    }
}

// The particles of the largest overlaps, which summary.json reports, come to every rank with
// the statistics: at every step the same bits as the plain process's particleAt().
TEST(Determinism, EveryRankHasTheParticlesOfTheLargestOverlapsAsOneProcessHasThem) {
    Scenario scenario = loadScenarioFile(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
    scenario.simulation.threads = 1;
    constexpr std::uint64_t kSteps = 8000;
    const auto same = [](const Simulation::ParticleAt& a, const Simulation::ParticleAt& b) {
        return a.id == b.id && a.position == b.position && a.velocity == b.velocity;
    };
    std::vector<Simulation::ParticleAt> expected;  // pair, wall at every step
    Simulation plain(scenario);
    plain.initialize();
    std::uint64_t stepsWithBoth = 0;
    while (plain.stepCount() < kSteps) {
        plain.step();
        const StepStatistics& st = plain.statistics();
        const bool both = st.maxPairOverlap.slot != OverlapExtreme::kNoSlot &&
                          st.maxWallOverlap.slot != OverlapExtreme::kNoSlot;
        stepsWithBoth += both ? 1 : 0;
        for (const bool wall : {false, true}) {
            const OverlapExtreme& e = wall ? st.maxWallOverlap : st.maxPairOverlap;
            expected.push_back(e.slot == OverlapExtreme::kNoSlot ? Simulation::ParticleAt{}
                                                                 : plain.particleAt(e.slot));
            const Simulation::ParticleAt got = plain.maxOverlapParticle(wall);
            EXPECT_TRUE(same(expected.back(), got)) << "step " << plain.stepCount();
        }
    }
    ASSERT_GT(stepsWithBoth, kSteps / 2) << "the spheres touch the walls and each other";
    constexpr int kRanks = 3;
    std::vector<std::uint64_t> matched(kRanks, 0);
    ThreadRanks::runOnEach(kRanks, [&](ThreadRanks::Rank& me) {
        const int r = me.rank();
        Simulation sim(scenario, {}, me);
        sim.initialize();
        std::size_t k = 0;
        while (sim.stepCount() < kSteps) {
            sim.step();
            for (const bool wall : {false, true})
                if (same(sim.maxOverlapParticle(wall), expected[k++]))
                    ++matched[static_cast<std::size_t>(r)];
        }
    });
    for (int r = 0; r < kRanks; ++r)
        EXPECT_EQ(matched[static_cast<std::size_t>(r)], expected.size()) << "rank " << r;
}

// A stop wished by one rank reaches every rank in the next step's agreement, and only then.
TEST(Determinism, EveryRankLearnsInTheSameStepThatOneAskedToStop) {
    const Scenario scenario = pourIntoTheBox("0.003");
    constexpr int kRanks = 3;
    std::vector<std::string> seen(kRanks);
    ThreadRanks::runOnEach(kRanks, [&](ThreadRanks::Rank& me) {
        const int r = me.rank();
        Simulation sim(scenario, {}, me);
        sim.initialize();
        std::string& log = seen[static_cast<std::size_t>(r)];
        for (int k = 0; k < 6; ++k) {
            sim.askToStop(r == 1 && k == 3);  // rank 1 wishes it before its fourth step
            sim.step();
            log += sim.stopAgreed() ? '1' : '0';
        }
    });
    for (int r = 0; r < kRanks; ++r) EXPECT_EQ(seen[static_cast<std::size_t>(r)], "000100") << r;
    Simulation plain(scenario);
    plain.initialize();
    plain.askToStop(true);
    plain.step();
    EXPECT_TRUE(plain.stopAgreed());
    plain.askToStop(false);
    plain.step();
    EXPECT_FALSE(plain.stopAgreed());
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
