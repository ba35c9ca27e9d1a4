#include "solver/engine/spatial_order.h"

#include <algorithm>
#include <numeric>

namespace sdfdem {

namespace {

using Iter = std::vector<std::uint32_t>::iterator;

/// Spreads the low 21 bits of v so that two zero bits follow each one (for Morton codes).
std::uint64_t spreadBits(std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffULL;
    v = (v | v << 16) & 0x1f0000ff0000ffULL;
    v = (v | v << 8) & 0x100f00f00f00f00fULL;
    v = (v | v << 4) & 0x10c30c30c30c30c3ULL;
    v = (v | v << 2) & 0x1249249249249249ULL;
    return v;
}

/// Orders the slots [first, last) in place. A node of more than one group is split across its
/// longest side between groups, half of its whole groups below, and both parts are ordered
/// alike; a group (or the last, partial one) is sorted by Morton code. `first` is at a multiple
/// of `group` from the start, and so are both parts. The depth is log2 of the groups.
void splitNode(const std::vector<Vec3>& x, const std::vector<std::uint64_t>& morton,
               std::size_t group, Iter first, Iter last) {
    while (static_cast<std::size_t>(last - first) > group) {
        Vec3 lo = x[*first], hi = lo;
        for (Iter it = first; it != last; ++it) {
            lo = lo.cwiseMin(x[*it]);
            hi = hi.cwiseMax(x[*it]);
        }
        int axis = 0;
        const Vec3 extent = hi - lo;
        if (extent[1] > extent[axis]) axis = 1;
        if (extent[2] > extent[axis]) axis = 2;
        const std::size_t count = static_cast<std::size_t>(last - first);
        const std::size_t groups = (count + group - 1) / group;
        const Iter mid = first + static_cast<std::ptrdiff_t>(groups / 2 * group);
        // A strict total order (coordinate, then slot): the split, and so the whole order, is
        // unique, whatever nth_element does with equal keys.
        std::nth_element(first, mid, last, [&](std::uint32_t a, std::uint32_t b) {
            const double xa = x[a][axis], xb = x[b][axis];
            return xa < xb || (xa == xb && a < b);
        });
        splitNode(x, morton, group, first, mid);
        first = mid;  // the upper half, without another level of recursion
    }
    std::sort(first, last, [&](std::uint32_t a, std::uint32_t b) {
        return morton[a] < morton[b] || (morton[a] == morton[b] && a < b);
    });
}

}  // namespace

std::vector<std::uint32_t> kdTreeOrder(const std::vector<Vec3>& positions, std::size_t group,
                                       double cell) {
    std::vector<std::uint32_t> order(positions.size());
    std::iota(order.begin(), order.end(), 0u);
    if (positions.empty()) return order;
    Vec3 lo = positions[0];
    for (const Vec3& p : positions) lo = lo.cwiseMin(p);
    // Cell coordinates from 0, clamped to the 21 bits a code holds per axis (a NaN too: the
    // conversion of an out-of-range double is undefined).
    auto coordinate = [](double c) {
        return static_cast<std::uint64_t>(c < 2097151.0 ? c : 2097151.0);
    };
    std::vector<std::uint64_t> morton(positions.size());
    for (std::size_t k = 0; k < positions.size(); ++k) {
        const Vec3 c = (positions[k] - lo) / cell;
        morton[k] = spreadBits(coordinate(c[0])) | spreadBits(coordinate(c[1])) << 1 |
                    spreadBits(coordinate(c[2])) << 2;
    }
    splitNode(positions, morton, std::max<std::size_t>(group, 1), order.begin(), order.end());
    return order;
}

}  // namespace sdfdem
