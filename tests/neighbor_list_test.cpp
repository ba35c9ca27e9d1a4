// The neighbour list's carried springs: PairHistoryIndex finds every spring of a sorted history
// by its two ids, in either order, and nothing else.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "solver/engine/neighbor_list.h"

namespace sdfdem {
namespace {

TEST(PairHistoryIndex, FindsEverySpringByItsIdsAndNothingElse) {
    // Random pairs among 300 ids, some ids with many springs, some with none.
    std::mt19937_64 rng(7);
    std::set<std::pair<std::uint64_t, std::uint64_t>> pairs;
    while (pairs.size() < 900) {
        const std::uint64_t a = rng() % 300, b = rng() % 300;
        if (a != b) pairs.insert({std::min(a, b), std::max(a, b)});
    }
    std::vector<PairHistory> history;
    for (const auto& [low, high] : pairs)  // std::set iterates sorted by (low, high)
        history.push_back({low, high, Vec3(double(low), double(high), 1.0)});
    const PairHistoryIndex index(history);
    for (std::uint64_t a = 0; a < 310; ++a)
        for (std::uint64_t b = 0; b < 310; ++b) {
            const Vec3* s = index.find(a, b);
            const bool stored = pairs.count({std::min(a, b), std::max(a, b)}) > 0;
            ASSERT_EQ(s != nullptr, stored) << a << " " << b;
            if (s) {
                EXPECT_EQ(s->x(), double(std::min(a, b)));
                EXPECT_EQ(s->y(), double(std::max(a, b)));
            }
        }
}

TEST(PairHistoryIndex, AnEmptyHistoryFindsNothing) {
    const std::vector<PairHistory> none;
    const PairHistoryIndex index(none);
    EXPECT_EQ(index.find(0, 1), nullptr);
    EXPECT_EQ(index.find(5, 2), nullptr);
}

}  // namespace
}  // namespace sdfdem
