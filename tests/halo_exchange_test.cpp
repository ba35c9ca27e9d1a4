// What the ranks send each other between rebuilds (halo_exchange.h), with the ranks played by
// threads: each rank's ghosts are exactly the other ranks' particles within reach of its own,
// counted here by testing every pair of particles, and after the exchange they hold their
// owners' values; the pairs it mirrors and the blocks that wait for ghosts are those the lists
// say.
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "solver/engine/halo_exchange.h"
#include "solver/engine/neighbor_list.h"
#include "solver/engine/rank_group.h"
#include "solver/engine/spatial_order.h"
#include "tests/thread_ranks.h"

namespace sdfdem {
namespace {

constexpr double kRadius = 0.5e-3, kSkin = 0.1e-3;

/// 3,000 spheres at random in a 20 × 20 × 10 mm box, in k-d tree order (compact blocks).
std::vector<Vec3> packing() {
    std::mt19937_64 draw(20261225);
    const auto unit = [&] { return static_cast<double>(draw() >> 11) * 0x1.0p-53; };
    std::vector<Vec3> x;
    for (int k = 0; k < 3000; ++k) x.emplace_back(0.02 * unit(), 0.02 * unit(), 0.01 * unit());
    const std::vector<std::uint32_t> order = kdTreeOrder(x, kBlockSize, 2 * kRadius + kSkin);
    std::vector<Vec3> sorted;
    for (const std::uint32_t k : order) sorted.push_back(x[k]);
    return sorted;
}

/// The value rank-owned particle k is given by its owner.
Vec3 ownersValue(std::uint32_t k, int which) {
    return Vec3(k + 0.25 * which, -1.0 * k, 1e-3 * k + which);
}

std::uint32_t rankOf(std::uint32_t slot, const std::vector<BlockRange>& shares) {
    for (std::uint32_t r = 0; r < shares.size(); ++r)
        if (slot / kBlockSize >= shares[r].first && slot / kBlockSize < shares[r].last) return r;
    return ~0u;
}

TEST(HaloExchange, EachRankGetsTheStateOfTheOtherRanksParticlesWithinReachOfItsOwn) {
    const std::vector<Vec3> x0 = packing();
    const std::uint32_t n = static_cast<std::uint32_t>(x0.size());
    const std::vector<double> radius(n, kRadius);
    std::vector<std::uint64_t> ids(n);
    for (std::uint32_t k = 0; k < n; ++k) ids[k] = k;
    NeighborList pairs;
    pairs.build(x0, radius, ids, kSkin, {});
    ASSERT_GE(pairs.blockCount(), 5u);

    for (const int size : {2, 3, 4}) {
        SCOPED_TRACE(std::to_string(size) + " ranks");
        const std::vector<BlockRange> shares =
            rankShares(std::vector<std::uint64_t>(pairs.blockCount(), 1), size);
        // The ghosts of rank r, from every pair of spheres closer than 2r + skin: the other
        // ranks' particles of the pairs with one of r's.
        std::vector<std::set<std::uint32_t>> expected(static_cast<std::size_t>(size));
        for (std::uint32_t a = 0; a < n; ++a)
            for (std::uint32_t b = a + 1; b < n; ++b)
                if ((x0[a] - x0[b]).norm() < 2 * kRadius + kSkin &&
                    rankOf(a, shares) != rankOf(b, shares)) {
                    expected[rankOf(a, shares)].insert(b);
                    expected[rankOf(b, shares)].insert(a);
                }

        ThreadRanks group(size);
        std::vector<std::string> failures(static_cast<std::size_t>(size));
        std::vector<std::size_t> ghostsSeen(static_cast<std::size_t>(size));
        std::vector<std::thread> threads;
        for (int r = 0; r < size; ++r)
            threads.emplace_back([&, r] {
                ThreadRanks::Rank me(group, r);
                const std::uint32_t self = static_cast<std::uint32_t>(r);
                const double nan = std::numeric_limits<double>::quiet_NaN();
                std::vector<Vec3> x(n, Vec3::Constant(nan)), v = x, w = x;
                for (std::uint32_t k = 0; k < n; ++k)
                    if (rankOf(k, shares) == self)
                        x[k] = ownersValue(k, 0), v[k] = ownersValue(k, 1),
                        w[k] = ownersValue(k, 2);
                HaloExchange halo;
                halo.build(pairs, shares, r);
                halo.startKinematics(me, x.data(), v.data(), w.data());
                halo.finishKinematics(me, x.data(), v.data(), w.data());
                std::string& fail = failures[static_cast<std::size_t>(r)];
                for (std::uint32_t k = 0; k < n; ++k) {
                    if (rankOf(k, shares) == self || !x[k].allFinite()) continue;
                    ++ghostsSeen[static_cast<std::size_t>(r)];
                    if (!expected[self].count(k) || x[k] != ownersValue(k, 0) ||
                        v[k] != ownersValue(k, 1) || w[k] != ownersValue(k, 2))
                        fail += " ghost " + std::to_string(k);
                }
                // Mirrored: exactly the cross pairs another rank owns whose j is this rank's.
                std::vector<std::uint32_t> mirrored;
                std::set<std::uint32_t> waiting;
                for (std::uint32_t p = 0; p < pairs.cross.size(); ++p) {
                    const std::uint32_t ri = rankOf(pairs.cross[p].i, shares);
                    const std::uint32_t rj = rankOf(pairs.cross[p].j, shares);
                    if (ri != self && rj == self) mirrored.push_back(p);
                    if (ri == self && rj != self) waiting.insert(pairs.cross[p].i / kBlockSize);
                }
                if (halo.mirroredPairs() != mirrored) fail += " mirrored";
                const std::vector<std::uint32_t> waitingList(waiting.begin(), waiting.end());
                if (halo.blocksWaitingForGhosts() != waitingList) fail += " waiting";
                for (std::uint32_t b = 0; b < pairs.blockCount(); ++b)
                    if (halo.waitsForGhosts(b) != (waiting.count(b) > 0))
                        fail += " waits " + std::to_string(b);
                if (halo.ghostsPerRank()[self] != expected[self].size()) fail += " count";
                // 72 bytes a ghost: x, v, ω.
                if (halo.haloBytesPerRank()[self] != 72 * expected[self].size()) fail += " bytes";
            });
        for (std::thread& t : threads) t.join();
        std::size_t total = 0;
        for (int r = 0; r < size; ++r) {
            EXPECT_EQ(failures[static_cast<std::size_t>(r)], "") << "rank " << r;
            EXPECT_EQ(ghostsSeen[static_cast<std::size_t>(r)],
                      expected[static_cast<std::size_t>(r)].size())
                << "rank " << r;
            total += expected[static_cast<std::size_t>(r)].size();
        }
        EXPECT_GT(total, 0u) << "the cuts cross some pairs";
        EXPECT_LT(total, n / 2) << "the ghosts are a halo, not everything";
    }
}

}  // namespace
}  // namespace sdfdem
