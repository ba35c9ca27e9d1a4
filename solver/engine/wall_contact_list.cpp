#include "solver/engine/wall_contact_list.h"

#include <algorithm>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "solver/engine/neighbor_list.h"

namespace sdfdem {

namespace {

bool historyLess(const WallHistory& a, std::uint64_t id, std::uint32_t wall) {
    return a.id < id || (a.id == id && a.wall < wall);
}

const Vec3* findWallHistory(const std::vector<WallHistory>& h, std::uint64_t id,
                            std::uint32_t wall) {
    std::size_t lo = 0, hi = h.size();
    while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (historyLess(h[mid], id, wall))
            lo = mid + 1;
        else
            hi = mid;
    }
    if (lo < h.size() && h[lo].id == id && h[lo].wall == wall) return &h[lo].spring;
    return nullptr;
}

}  // namespace

std::uint32_t WallContactList::previousContact(std::uint64_t id, std::uint32_t wall) const {
    const auto at = std::lower_bound(previous_.begin(), previous_.end(), Previous{id, wall, 0},
                                     [](const Previous& a, const Previous& b) {
                                         return a.id < b.id || (a.id == b.id && a.wall < b.wall);
                                     });
    return at != previous_.end() && at->id == id && at->wall == wall ? at->index : ~0u;
}

void WallContactList::build(const std::vector<Vec3>& x, const std::vector<double>& r,
                            const std::vector<std::uint64_t>& ids, double skin,
                            const std::vector<Wall>& walls,
                            const std::vector<WallKinematics>& kinematics,
                            const std::vector<WallHistory>& history) {
    const std::size_t n = x.size();
    const std::uint32_t blocks = static_cast<std::uint32_t>((n + kBlockSize - 1) / kBlockSize);
    std::vector<std::vector<WallContact>> perBlock(blocks);
    std::vector<std::vector<WallCell>> perBlockCells(blocks);
    std::vector<std::vector<std::uint64_t>> perBlockIds(blocks);
    previous_.clear();
    if (contactIds_.size() == contacts.size())  // else the list was not built here: none
        for (std::uint32_t k = 0; k < contacts.size(); ++k)
            previous_.push_back({contactIds_[k], contacts[k].wall, k});
    std::sort(previous_.begin(), previous_.end(), [](const Previous& a, const Previous& b) {
        return a.id < b.id || (a.id == b.id && a.wall < b.wall);
    });
    tbb::parallel_for(tbb::blocked_range<std::uint32_t>(0, blocks, 1), [&](const auto& range) {
        for (std::uint32_t b = range.begin(); b != range.end(); ++b) {
            const std::uint32_t first = b * kBlockSize;
            const std::uint32_t last = std::min<std::uint32_t>(first + kBlockSize, n);
            for (std::uint32_t p = first; p < last; ++p) {
                for (std::uint32_t w = 0; w < walls.size(); ++w) {
                    const Vec3 q = kinematics[w].pose.toWall(x[p]);
                    const double reach = r[p] + skin;
                    if (walls[w].shape.farOutside(q, reach) ||
                        walls[w].shape.surelyBeyond(q, reach))
                        continue;
                    WallSample s;
                    // The particle's cell of the last list, if it had one with this wall:
                    // sample() reloads it only if the particle has left it.
                    const std::uint32_t before = previousContact(ids[p], w);
                    WallCell cell = before != ~0u ? cells[before] : WallCell{};
                    // A moving plane may reach any particle: keep them all.
                    const bool movingPlane = walls[w].shape.isPlane() && !walls[w].motion.isFixed();
                    if (!movingPlane) {
                        if (!walls[w].shape.sample(q, cell, s) || s.phi >= reach) continue;
                    }
                    const Vec3* h = findWallHistory(history, ids[p], w);
                    perBlock[b].push_back({p, static_cast<std::uint16_t>(w),
                                           static_cast<std::uint8_t>(h != nullptr),
                                           h ? *h : Vec3::Zero()});
                    perBlockCells[b].push_back(cell);
                    perBlockIds[b].push_back(ids[p]);
                }
            }
        }
    });
    contacts.clear();
    cells.clear();
    contactIds_.clear();
    previous_.clear();
    blockStart.assign(blocks + 1, 0);
    for (std::uint32_t b = 0; b < blocks; ++b) {
        blockStart[b] = static_cast<std::uint32_t>(contacts.size());
        contacts.insert(contacts.end(), perBlock[b].begin(), perBlock[b].end());
        cells.insert(cells.end(), perBlockCells[b].begin(), perBlockCells[b].end());
        contactIds_.insert(contactIds_.end(), perBlockIds[b].begin(), perBlockIds[b].end());
    }
    blockStart[blocks] = static_cast<std::uint32_t>(contacts.size());
}

std::vector<WallHistory> WallContactList::history(const std::vector<std::uint64_t>& ids) const {
    std::vector<WallHistory> h;
    for (const WallContact& c : contacts)
        if (c.touching) h.push_back({ids[c.particle], c.wall, c.spring});
    std::sort(h.begin(), h.end(), [](const WallHistory& a, const WallHistory& b) {
        return historyLess(a, b.id, b.wall);
    });
    return h;
}

}  // namespace sdfdem
