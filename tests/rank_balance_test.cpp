// How the ranks compare their busy times and cut by their speeds (rank_balance.h), with the
// ranks played by threads of one process and the busy times given, not measured.
#include <cstdint>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "solver/engine/rank_balance.h"
#include "tests/thread_ranks.h"

namespace sdfdem {
namespace {

/// Each rank r reports busy[r] seconds and work[r] weight; returns every rank's speeds and
/// the imbalance each measured.
struct Compared {
    std::vector<std::vector<double>> speeds;
    std::vector<double> imbalance;
};
Compared compareOnThreads(const std::vector<double>& busy, const std::vector<double>& work,
                          RankBalanceOptions options = {}) {
    const int size = static_cast<int>(busy.size());
    ThreadRanks group(size);
    Compared c{std::vector<std::vector<double>>(busy.size()), std::vector<double>(busy.size())};
    std::vector<std::thread> threads;
    for (int r = 0; r < size; ++r)
        threads.emplace_back([&, r] {
            ThreadRanks::Rank me(group, r);
            RankBalance balance(options);
            balance.addBusy(busy[static_cast<std::size_t>(r)], work[static_cast<std::size_t>(r)]);
            c.imbalance[static_cast<std::size_t>(r)] = balance.compare(me);
            c.speeds[static_cast<std::size_t>(r)] = balance.speeds();
        });
    for (std::thread& t : threads) t.join();
    return c;
}

// Two ranks did the same weight, one in twice the time: speeds 4/3 and 2/3 of their mean, the
// slower's busy time 4/3 of the mean; every rank measures the same.
TEST(RankBalance, SpeedsAreWorkOverBusyTimeTheSameOnEveryRank) {
    const Compared c = compareOnThreads({0.01, 0.02}, {1000.0, 1000.0});
    for (std::size_t r = 0; r < 2; ++r) {
        ASSERT_EQ(c.speeds[r].size(), 2u);
        EXPECT_DOUBLE_EQ(c.speeds[r][0], 4.0 / 3.0);
        EXPECT_DOUBLE_EQ(c.speeds[r][1], 2.0 / 3.0);
        EXPECT_DOUBLE_EQ(c.imbalance[r], 4.0 / 3.0);
    }
    // Cut by those speeds, the first rank takes two thirds of equal blocks: even busy times.
    const std::vector<std::uint64_t> weights(9, 10);
    const std::vector<BlockRange> cut = rankShares(weights, c.speeds[0]);
    EXPECT_EQ(cut[0].last, 6u);
    EXPECT_DOUBLE_EQ(predictedImbalance(weights, cut, c.speeds[0]), 1.0);
    // The even cut (4 blocks and 5) would keep the faster rank waiting: busy times 40 / (4/3)
    // and 50 / (2/3), 30 and 75 units.
    EXPECT_DOUBLE_EQ(predictedImbalance(weights, rankShares(weights, 2), c.speeds[0]),
                     75.0 * 2 / (30.0 + 75.0));
    EXPECT_DOUBLE_EQ(predictedImbalance(weights, rankShares(weights, 2), {}), 50.0 * 2 / 90.0);
}

// A rank without work (an empty subdomain) gets the mean speed of the others, and speeds are
// kept within a factor of four of the mean.
TEST(RankBalance, AnIdleRankGetsTheMeanAndNoSpeedIsExtreme) {
    const Compared idle = compareOnThreads({0.01, 0.0, 0.01}, {100.0, 0.0, 100.0});
    EXPECT_EQ(idle.speeds[1], (std::vector<double>{1.0, 1.0, 1.0}));
    const Compared extreme = compareOnThreads({0.01, 1.0}, {100.0, 100.0});
    // Raw speeds 10,000 and 100 (mean 5,050): 1.98 and 0.0198, the second raised to 0.25.
    EXPECT_DOUBLE_EQ(extreme.speeds[0][0], 10000.0 / 5050.0);
    EXPECT_DOUBLE_EQ(extreme.speeds[0][1], 0.25);
}

// Under leastSeconds of busy time nothing is judged: no speeds, and the time goes on counting
// until the next comparison, which judges the sum.
TEST(RankBalance, TooShortAWindowIsNotJudgedButKept) {
    ThreadRanks group(2);
    std::vector<double> first(2), second(2);
    std::vector<std::size_t> speedsAfterFirst(2);
    std::vector<std::vector<double>> speeds(2);
    std::vector<std::thread> threads;
    for (int r = 0; r < 2; ++r)
        threads.emplace_back([&, r] {
            ThreadRanks::Rank me(group, r);
            RankBalance balance;  // leastSeconds 2 ms
            balance.addBusy(r == 0 ? 0.5e-3 : 1.5e-3, 10.0);
            first[static_cast<std::size_t>(r)] = balance.compare(me);
            speedsAfterFirst[static_cast<std::size_t>(r)] = balance.speeds().size();
            balance.addBusy(r == 0 ? 0.5e-3 : 1.5e-3, 10.0);
            second[static_cast<std::size_t>(r)] = balance.compare(me);
            speeds[static_cast<std::size_t>(r)] = balance.speeds();
            EXPECT_EQ(balance.report().comparisons, 1u);
        });
    for (std::thread& t : threads) t.join();
    for (std::size_t r = 0; r < 2; ++r) {
        EXPECT_EQ(first[r], 0.0);
        EXPECT_EQ(speedsAfterFirst[r], 0u);
        EXPECT_DOUBLE_EQ(second[r], 1.5);  // 3 ms against a mean of 2 ms
        EXPECT_DOUBLE_EQ(speeds[r][0], 1.5);
        EXPECT_DOUBLE_EQ(speeds[r][1], 0.5);
    }
}

// A cut is worth its gather when the ranks wait more than the threshold and the new cut takes
// away a fifth of the wait or more; threshold 0 cuts at every comparison that judged.
TEST(RankBalance, CutsOnlyWhenTheWaitIsLargeAndTheNewCutRemovesIt) {
    const RankBalance balance;  // threshold 1.05
    EXPECT_FALSE(balance.worthCutting(1.04, 1.0));
    EXPECT_TRUE(balance.worthCutting(1.30, 1.02));
    EXPECT_FALSE(balance.worthCutting(1.30, 1.25));  // blocks too coarse to do better
    EXPECT_FALSE(balance.worthCutting(0.0, 1.0));    // not judged
    RankBalanceOptions always;
    always.threshold = 0.0;
    EXPECT_TRUE(RankBalance(always).worthCutting(1.0, 1.0));
    EXPECT_FALSE(RankBalance(always).worthCutting(0.0, 1.0));
}

// A cut must pay for itself: what it would save the slowest rank in one more window like the
// last is at least twice what the last cut cost, the slowest rank's time for it.
TEST(RankBalance, ACutMustSaveTwiceWhatTheLastOneCost) {
    // 5 ms saved: worth a cut that cost 1 ms, not one that cost 10.
    for (const auto& [lastCut, expected] : {std::pair{0.001, true}, std::pair{0.01, false}}) {
        std::vector<int> worth(2);
        ThreadRanks::runOnEach(2, [&](ThreadRanks::Rank& me) {
            const int r = me.rank();
            RankBalance balance;
            balance.countCut(r == 1 ? lastCut : 0.0);  // rank 1's cut was the slower
            balance.addBusy(r == 0 ? 0.02 : 0.03, 100.0);
            const double measured = balance.compare(me);  // 0.03 against 0.025: 1.2
            // The slowest rank's 30 ms would become 30 (1 − 1.0 / 1.2) = 5 ms shorter.
            worth[static_cast<std::size_t>(r)] = balance.worthCutting(measured, 1.0);
        });
        EXPECT_EQ(worth[0], expected) << "last cut " << lastCut << " s";
        EXPECT_EQ(worth[1], expected) << "last cut " << lastCut << " s";
    }
}

}  // namespace
}  // namespace sdfdem
