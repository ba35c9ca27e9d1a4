#include "solver/engine/neighbor_list.h"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "core/error.h"

namespace sdfdem {

namespace {

/// A uniform grid of cubic cells over the particles' bounding box. Cells are at least as wide
/// as the largest interaction distance 2 r_max + skin, so neighbours are in the 27 cells around.
struct CellGrid {
    Vec3 origin;
    double size = 1.0;
    std::int64_t nx = 1, ny = 1, nz = 1;

    CellGrid(const std::vector<Vec3>& x, const std::vector<double>& r, double skin) {
        Vec3 lo = Vec3::Constant(0.0), hi = Vec3::Constant(0.0);
        double rMax = 0.0;
        if (!x.empty()) lo = hi = x[0];
        for (std::size_t k = 0; k < x.size(); ++k) {
            lo = lo.cwiseMin(x[k]);
            hi = hi.cwiseMax(x[k]);
            rMax = std::max(rMax, r[k]);
        }
        size = std::max(2.0 * rMax + skin, 1e-12);
        // A few far-flung particles must not make the dense cell array huge: at most ~8 cells
        // per particle, by widening the cells (correct, only slower).
        const double maxCells = 8.0 * static_cast<double>(std::max<std::size_t>(x.size(), 64));
        for (;;) {
            const Vec3 extent = (hi - lo) / size;
            const double cells = (std::floor(extent.x()) + 1) * (std::floor(extent.y()) + 1) *
                                 (std::floor(extent.z()) + 1);
            if (cells <= maxCells) break;
            size *= 1.5;
        }
        origin = lo;
        nx = static_cast<std::int64_t>(std::floor((hi.x() - lo.x()) / size)) + 1;
        ny = static_cast<std::int64_t>(std::floor((hi.y() - lo.y()) / size)) + 1;
        nz = static_cast<std::int64_t>(std::floor((hi.z() - lo.z()) / size)) + 1;
    }

    std::int64_t count() const { return nx * ny * nz; }

    void coords(const Vec3& p, std::int64_t& i, std::int64_t& j, std::int64_t& k) const {
        i = std::clamp<std::int64_t>(static_cast<std::int64_t>((p.x() - origin.x()) / size), 0,
                                     nx - 1);
        j = std::clamp<std::int64_t>(static_cast<std::int64_t>((p.y() - origin.y()) / size), 0,
                                     ny - 1);
        k = std::clamp<std::int64_t>(static_cast<std::int64_t>((p.z() - origin.z()) / size), 0,
                                     nz - 1);
    }
    std::int64_t index(const Vec3& p) const {
        std::int64_t i, j, k;
        coords(p, i, j, k);
        return (k * ny + j) * nx + i;
    }
};

/// Stable counting sort of slots by cell: start[c] .. start[c+1] index into `items`.
void sortByCell(const CellGrid& grid, const std::vector<Vec3>& x, std::vector<std::uint32_t>& start,
                std::vector<std::uint32_t>& items, std::vector<std::int64_t>& cellOf) {
    const std::size_t n = x.size();
    cellOf.resize(n);
    start.assign(static_cast<std::size_t>(grid.count()) + 1, 0);
    for (std::size_t p = 0; p < n; ++p) {
        cellOf[p] = grid.index(x[p]);
        ++start[static_cast<std::size_t>(cellOf[p]) + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    items.resize(n);
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t p = 0; p < n; ++p)
        items[fill[static_cast<std::size_t>(cellOf[p])]++] = static_cast<std::uint32_t>(p);
}

}  // namespace

PairHistoryIndex::PairHistoryIndex(const std::vector<PairHistory>& history) : history_(history) {
    if (history.empty()) return;
    first_.assign(static_cast<std::size_t>(history.back().idLow) + 2, 0);
    for (const PairHistory& h : history) ++first_[static_cast<std::size_t>(h.idLow) + 1];
    for (std::size_t k = 1; k < first_.size(); ++k) first_[k] += first_[k - 1];
}

const Vec3* PairHistoryIndex::find(std::uint64_t a, std::uint64_t b) const {
    if (a > b) std::swap(a, b);
    if (a + 1 >= first_.size()) return nullptr;
    for (std::uint32_t k = first_[a]; k < first_[a + 1]; ++k)
        if (history_[k].idHigh == b) return &history_[k].spring;
    return nullptr;
}

void NeighborList::build(const std::vector<Vec3>& x, const std::vector<double>& r,
                         const std::vector<std::uint64_t>& ids, double skin,
                         const std::vector<PairHistory>& history) {
    const std::size_t n = x.size();
    blocks_ = static_cast<std::uint32_t>((n + kBlockSize - 1) / kBlockSize);
    CellGrid grid(x, r, skin);
    std::vector<std::uint32_t> cellStart, cellItems;
    std::vector<std::int64_t> cellOf;
    sortByCell(grid, x, cellStart, cellItems, cellOf);
    const PairHistoryIndex carried(history);

    struct Found {
        std::vector<PairContact> pairs;
        std::vector<Vec3> springs;
        std::vector<std::uint8_t> touching;  ///< the pair touched at the last force pass
    };
    std::vector<Found> blockWithin(blocks_), blockCross(blocks_);
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, blocks_, 1), [&](const auto& range) {
        for (std::uint32_t b = range.begin(); b != range.end(); ++b) {
            Found& in = blockWithin[b];
            Found& out = blockCross[b];
            const std::uint32_t first = b * kBlockSize;
            const std::uint32_t last = std::min<std::uint32_t>(first + kBlockSize, n);
            for (std::uint32_t i = first; i < last; ++i) {
                std::int64_t ci, cj, ck;
                grid.coords(x[i], ci, cj, ck);
                for (std::int64_t dk = -1; dk <= 1; ++dk) {
                    const std::int64_t k = ck + dk;
                    if (k < 0 || k >= grid.nz) continue;
                    for (std::int64_t dj = -1; dj <= 1; ++dj) {
                        const std::int64_t j = cj + dj;
                        if (j < 0 || j >= grid.ny) continue;
                        for (std::int64_t di = -1; di <= 1; ++di) {
                            const std::int64_t ii = ci + di;
                            if (ii < 0 || ii >= grid.nx) continue;
                            const std::size_t c =
                                static_cast<std::size_t>((k * grid.ny + j) * grid.nx + ii);
                            for (std::uint32_t s = cellStart[c]; s < cellStart[c + 1]; ++s) {
                                const std::uint32_t q = cellItems[s];
                                if (q <= i) continue;
                                const double reach = r[i] + r[q] + skin;
                                if ((x[i] - x[q]).squaredNorm() >= reach * reach) continue;
                                // History is stored as seen from the lower id; flip it when
                                // that is slot q.
                                const Vec3* h = carried.find(ids[i], ids[q]);
                                const Vec3 spring =
                                    h ? (ids[i] < ids[q] ? *h : Vec3(-*h)) : Vec3::Zero();
                                Found& f = q / kBlockSize == b ? in : out;
                                f.pairs.push_back({i, q});
                                f.springs.push_back(spring);
                                f.touching.push_back(h != nullptr);
                            }
                        }
                    }
                }
            }
        }
    });

    auto gather = [&](std::vector<Found>& found, std::vector<PairContact>& pairs,
                      std::vector<Vec3>& springs, std::vector<std::uint8_t>& touching,
                      std::vector<std::uint32_t>& start) {
        pairs.clear();
        springs.clear();
        touching.clear();
        start.assign(blocks_ + 1, 0);
        for (std::uint32_t b = 0; b < blocks_; ++b) {
            start[b] = static_cast<std::uint32_t>(pairs.size());
            pairs.insert(pairs.end(), found[b].pairs.begin(), found[b].pairs.end());
            springs.insert(springs.end(), found[b].springs.begin(), found[b].springs.end());
            touching.insert(touching.end(), found[b].touching.begin(), found[b].touching.end());
        }
        start[blocks_] = static_cast<std::uint32_t>(pairs.size());
    };
    gather(blockWithin, within, withinSpring, withinTouching, withinStart);
    gather(blockCross, cross, crossSpring, crossTouching, crossStart);

    // Incidence of cross pairs per block, ascending by pair (two passes: count, fill).
    incidenceStart.assign(blocks_ + 1, 0);
    for (const PairContact& p : cross) {
        ++incidenceStart[p.i / kBlockSize + 1];
        ++incidenceStart[p.j / kBlockSize + 1];
    }
    for (std::uint32_t b = 1; b <= blocks_; ++b) incidenceStart[b] += incidenceStart[b - 1];
    incidence.resize(incidenceStart[blocks_]);
    std::vector<std::uint32_t> fill(incidenceStart.begin(), incidenceStart.end() - 1);
    for (std::uint32_t c = 0; c < cross.size(); ++c) {
        incidence[fill[cross[c].i / kBlockSize]++] = 2 * c;
        incidence[fill[cross[c].j / kBlockSize]++] = 2 * c + 1;
    }
}

std::vector<PairHistory> NeighborList::history(const std::vector<std::uint64_t>& ids) const {
    std::vector<PairHistory> h;
    // The pairs that touched at the last force pass (the flag it keeps), springs or not: a JKR
    // contact past δ = 0 holds only while it lasts.
    auto collect = [&](const std::vector<PairContact>& list, const std::vector<Vec3>& springs,
                       const std::vector<std::uint8_t>& touching) {
        for (std::size_t p = 0; p < list.size(); ++p) {
            if (!touching[p]) continue;
            const std::uint64_t a = ids[list[p].i], b = ids[list[p].j];
            h.push_back({std::min(a, b), std::max(a, b), a < b ? springs[p] : Vec3(-springs[p])});
        }
    };
    collect(within, withinSpring, withinTouching);
    collect(cross, crossSpring, crossTouching);
    std::sort(h.begin(), h.end(), [](const PairHistory& u, const PairHistory& v) {
        return u.idLow < v.idLow || (u.idLow == v.idLow && u.idHigh < v.idHigh);
    });
    return h;
}

}  // namespace sdfdem
