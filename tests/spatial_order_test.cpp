// kdTreeOrder: a permutation, unique for the positions; its groups are disjoint boxes of space
// in Morton order inside; the halves of a lattice are split by a plane.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "solver/engine/spatial_order.h"

namespace sdfdem {
namespace {

/// The Morton code of cell (i, j, k), bit by bit (independent of the solver's bit tricks).
std::uint64_t mortonOf(std::uint64_t i, std::uint64_t j, std::uint64_t k) {
    std::uint64_t code = 0;
    for (int bit = 0; bit < 21; ++bit) {
        code |= ((i >> bit) & 1u) << (3 * bit);
        code |= ((j >> bit) & 1u) << (3 * bit + 1);
        code |= ((k >> bit) & 1u) << (3 * bit + 2);
    }
    return code;
}

std::vector<Vec3> randomCloud(std::size_t n, const Vec3& size, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Vec3> x(n);
    for (Vec3& p : x) p = Vec3(u(rng), u(rng), u(rng)).cwiseProduct(size);
    return x;
}

void expectPermutation(const std::vector<std::uint32_t>& order, std::size_t n) {
    ASSERT_EQ(order.size(), n);
    std::vector<std::uint32_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (std::uint32_t k = 0; k < n; ++k) ASSERT_EQ(sorted[k], k);
}

TEST(KdTreeOrder, GroupsAreDisjointBoxesInMortonOrderInside) {
    const std::size_t n = 5000, group = 64;
    const double cell = 0.01;
    const std::vector<Vec3> x = randomCloud(n, Vec3(2.0, 1.0, 0.7), 3);
    const std::vector<std::uint32_t> order = kdTreeOrder(x, group, cell);
    expectPermutation(order, n);
    const std::size_t groups = (n + group - 1) / group;
    std::vector<Vec3> lo(groups), hi(groups);
    for (std::size_t g = 0; g < groups; ++g) {
        lo[g] = hi[g] = x[order[g * group]];
        for (std::size_t k = g * group; k < std::min(n, (g + 1) * group); ++k) {
            lo[g] = lo[g].cwiseMin(x[order[k]]);
            hi[g] = hi[g].cwiseMax(x[order[k]]);
        }
    }
    // No particle of one group lies inside the bounding box of another.
    for (std::size_t k = 0; k < n; ++k) {
        const Vec3& p = x[order[k]];
        for (std::size_t g = 0; g < groups; ++g) {
            if (g == k / group) continue;
            const bool inside =
                (p.array() > lo[g].array()).all() && (p.array() < hi[g].array()).all();
            ASSERT_FALSE(inside) << "place " << k << " is inside the box of group " << g;
        }
    }
    // Inside each group the Morton codes of the cells do not decrease.
    Vec3 origin = x[0];
    for (const Vec3& p : x) origin = origin.cwiseMin(p);
    auto code = [&](std::uint32_t slot) {
        const Vec3 c = (x[slot] - origin) / cell;
        return mortonOf(std::uint64_t(c[0]), std::uint64_t(c[1]), std::uint64_t(c[2]));
    };
    for (std::size_t k = 1; k < n; ++k)
        if (k % group != 0) {
            ASSERT_LE(code(order[k - 1]), code(order[k])) << "place " << k;
        }
}

TEST(KdTreeOrder, TheHalvesOfALatticeAreSplitByAPlane) {
    // The benchmark's lattice, 40 × 40 × 32 at spacing 1, in blocks of 512: the first 50
    // blocks and the last 50 (the two threads' shares) meet on one plane of 40 × 32 pairs.
    std::vector<Vec3> x;
    for (int k = 0; k < 32; ++k)
        for (int j = 0; j < 40; ++j)
            for (int i = 0; i < 40; ++i) x.emplace_back(i, j, k);
    const std::vector<std::uint32_t> order = kdTreeOrder(x, 512, 1.1);
    expectPermutation(order, x.size());
    std::vector<int> half(x.size());
    for (std::size_t place = 0; place < x.size(); ++place)
        half[order[place]] = place < x.size() / 2 ? 0 : 1;
    int crossing = 0;
    auto slot = [](int i, int j, int k) { return (k * 40 + j) * 40 + i; };
    for (int k = 0; k < 32; ++k)
        for (int j = 0; j < 40; ++j)
            for (int i = 0; i < 40; ++i) {
                if (i + 1 < 40) crossing += half[slot(i, j, k)] != half[slot(i + 1, j, k)];
                if (j + 1 < 40) crossing += half[slot(i, j, k)] != half[slot(i, j + 1, k)];
                if (k + 1 < 32) crossing += half[slot(i, j, k)] != half[slot(i, j, k + 1)];
            }
    EXPECT_EQ(crossing, 40 * 32);
}

TEST(KdTreeOrder, IsUniqueForThePositionsWithTiesBrokenBySlot) {
    // Equal positions everywhere: nothing but the slots orders them.
    const std::vector<Vec3> same(1000, Vec3(1.0, 2.0, 3.0));
    const std::vector<std::uint32_t> order = kdTreeOrder(same, 64, 0.1);
    for (std::uint32_t k = 0; k < same.size(); ++k) ASSERT_EQ(order[k], k);
    // A cloud ordered twice, and a smaller group size: still permutations, the same each time.
    const std::vector<Vec3> x = randomCloud(3001, Vec3(1.0, 1.0, 1.0), 11);
    EXPECT_EQ(kdTreeOrder(x, 100, 0.05), kdTreeOrder(x, 100, 0.05));
    expectPermutation(kdTreeOrder(x, 1, 0.05), x.size());
    EXPECT_TRUE(kdTreeOrder({}, 512, 1.0).empty());
}

}  // namespace
}  // namespace sdfdem
