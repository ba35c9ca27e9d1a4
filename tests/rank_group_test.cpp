// How a run's blocks are dealt to MPI ranks (rank_group.h) and their results shared between them
// (block_exchange.h), with the ranks played by threads of one process.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "solver/engine/block_exchange.h"
#include "solver/engine/rank_group.h"
#include "tests/thread_ranks.h"

namespace sdfdem {
namespace {

/// Every block in exactly one range, in rank order.
void expectContiguousCover(const std::vector<BlockRange>& shares, std::size_t blocks) {
    std::uint32_t next = 0;
    for (const BlockRange& b : shares) {
        EXPECT_EQ(b.first, next);
        EXPECT_LE(b.first, b.last);
        next = b.last;
    }
    EXPECT_EQ(next, blocks);
}

// With equal weights, every block goes to one rank and no two ranks' counts differ by more
// than one block (or, with fewer blocks than ranks, some ranks have none).
TEST(RankShares, EqualWeightsGiveEqualContiguousBlockCounts) {
    for (std::size_t blocks : {0u, 1u, 2u, 7u, 64u, 1001u})
        for (int ranks : {1, 2, 3, 4, 7, 16}) {
            SCOPED_TRACE(std::to_string(blocks) + " blocks, " + std::to_string(ranks) + " ranks");
            const std::vector<BlockRange> shares =
                rankShares(std::vector<std::uint64_t>(blocks, 5), ranks);
            ASSERT_EQ(shares.size(), static_cast<std::size_t>(ranks));
            expectContiguousCover(shares, blocks);
            std::uint32_t smallest = ~0u, largest = 0;
            for (const BlockRange& b : shares) {
                smallest = std::min(smallest, b.last - b.first);
                largest = std::max(largest, b.last - b.first);
            }
            EXPECT_LE(largest - smallest, 1u);
        }
}

// Uneven weights (the dense powder in the shoe against a few falling particles): each rank's
// sum is within one block's weight of the mean, and the heavy blocks are spread out.
TEST(RankShares, EachRanksWeightIsWithinABlockOfTheMean) {
    std::vector<std::uint64_t> weights;
    for (int b = 0; b < 40; ++b) weights.push_back(b < 10 ? 9000 + 37 * b : 600 + (b % 7) * 50);
    std::uint64_t total = 0, heaviest = 0;
    for (std::uint64_t w : weights) total += w, heaviest = std::max(heaviest, w);
    for (int ranks : {2, 3, 4, 5}) {
        SCOPED_TRACE(std::to_string(ranks) + " ranks");
        const std::vector<BlockRange> shares = rankShares(weights, ranks);
        expectContiguousCover(shares, weights.size());
        const double mean = static_cast<double>(total) / ranks;
        for (const BlockRange& r : shares) {
            std::uint64_t w = 0;
            for (std::uint32_t b = r.first; b < r.last; ++b) w += weights[b];
            EXPECT_LE(std::abs(static_cast<double>(w) - mean), static_cast<double>(heaviest))
                << "blocks [" << r.first << ", " << r.last << ")";
        }
    }
    // Equal counts would give the first of two ranks the 10 heavy blocks and 10 light: 87 % of
    // the weight. Cut by weight, its share ends inside the heavy ones.
    const std::vector<BlockRange> two = rankShares(weights, 2);
    EXPECT_LT(two[0].last, 10u);
}

// Ranks of different speeds: each rank's share of the weight is within a block's weight of
// W s_r / Σ s, so that their busy times W_r / s_r are even; equal speeds cut as rankShares by
// count does, whatever the unit of the speeds.
TEST(RankShares, FasterRanksGetMoreWeightInProportion) {
    const std::vector<BlockRange> two = rankShares(std::vector<std::uint64_t>(8, 1), {1.0, 3.0});
    EXPECT_EQ(two[0].last, 2u);
    EXPECT_EQ(two[1].last, 8u);
    std::vector<std::uint64_t> weights;
    for (int b = 0; b < 60; ++b) weights.push_back(100 + (b * 7919) % 400);
    std::uint64_t total = 0, heaviest = 0;
    for (std::uint64_t w : weights) total += w, heaviest = std::max(heaviest, w);
    for (const std::vector<double>& speeds :
         {std::vector<double>{1.0, 2.0, 1.0}, {0.3, 0.3, 0.9, 1.5}, {5.0, 1.0}}) {
        const std::vector<BlockRange> shares = rankShares(weights, speeds);
        ASSERT_EQ(shares.size(), speeds.size());
        expectContiguousCover(shares, weights.size());
        double speedSum = 0.0;
        for (double sp : speeds) speedSum += sp;
        for (std::size_t r = 0; r < shares.size(); ++r) {
            std::uint64_t w = 0;
            for (std::uint32_t b = shares[r].first; b < shares[r].last; ++b) w += weights[b];
            const double fair = static_cast<double>(total) * speeds[r] / speedSum;
            EXPECT_LE(std::abs(static_cast<double>(w) - fair), static_cast<double>(heaviest))
                << "rank " << r << " of speed " << speeds[r];
        }
    }
    for (int ranks : {1, 2, 3, 7}) {
        const std::vector<BlockRange> byCount = rankShares(weights, ranks);
        const std::vector<BlockRange> bySpeed =
            rankShares(weights, std::vector<double>(static_cast<std::size_t>(ranks), 4.0));
        for (int r = 0; r < ranks; ++r) {
            EXPECT_EQ(byCount[r].first, bySpeed[r].first);
            EXPECT_EQ(byCount[r].last, bySpeed[r].last);
        }
    }
}

// Each rank fills only its own blocks' slices of two arrays of different element types and
// slicings; after the exchange every rank holds every slice, as if it had filled them all.
TEST(BlockExchange, GivesEveryRankTheSlicesEachRankFilledForItsBlocks) {
    constexpr std::uint32_t kBlocks = 7;
    constexpr int kRanks = 3;
    const auto perBlock = [](BlockRange r) { return Span{r.first * 3u, r.last * 3u}; };
    const auto uneven = [](BlockRange r) { return Span{r.first * r.first, r.last * r.last}; };
    ThreadRanks group(kRanks);
    const std::vector<BlockRange> shares =
        rankShares(std::vector<std::uint64_t>(kBlocks, 1), kRanks);
    std::vector<std::vector<double>> a(kRanks, std::vector<double>(kBlocks * 3, -1.0));
    std::vector<std::vector<std::uint8_t>> b(kRanks, std::vector<std::uint8_t>(kBlocks * kBlocks));
    std::vector<std::thread> threads;
    for (int r = 0; r < kRanks; ++r)
        threads.emplace_back([&, r] {
            ThreadRanks::Rank me(group, r);
            const BlockRange own = shares[static_cast<std::size_t>(r)];
            const Span sa = perBlock(own), sb = uneven(own);
            for (std::size_t k = sa.first; k < sa.last; ++k) a[r][k] = 0.5 * static_cast<double>(k);
            for (std::size_t k = sb.first; k < sb.last; ++k) b[r][k] = static_cast<std::uint8_t>(k);
            BlockExchange x;
            x.add(a[r].data(), perBlock);
            x.add(b[r].data(), uneven);
            x.run(me, shares);
        });
    for (std::thread& t : threads) t.join();
    for (int r = 0; r < kRanks; ++r) {
        for (std::size_t k = 0; k < a[r].size(); ++k)
            EXPECT_EQ(a[r][k], 0.5 * static_cast<double>(k)) << "rank " << r << ", element " << k;
        for (std::size_t k = 0; k < b[r].size(); ++k)
            EXPECT_EQ(b[r][k], static_cast<std::uint8_t>(k)) << "rank " << r << ", element " << k;
    }
}

}  // namespace
}  // namespace sdfdem
