#include "tools/sdfcheck/thin_features.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_set>

#include <openvdb/tree/LeafManager.h>

#include "tools/sdfcheck/check_item.h"

namespace sdfdem {

namespace {

enum Kind { kWall = 0, kUnresolvedGap = 1, kNarrowGap = 2 };
const char* kKindNames[] = {"thin wall", "unresolved gap", "narrow gap"};

struct Flag {
    openvdb::Coord ijk;
    int kind;
    double width;
};

struct CoordHash {
    std::size_t operator()(const openvdb::Coord& c) const {
        return (std::size_t(std::uint32_t(c.x())) * 73856093u) ^
               (std::size_t(std::uint32_t(c.y())) * 19349663u) ^
               (std::size_t(std::uint32_t(c.z())) * 83492791u);
    }
};

}  // namespace

ThinFeatureReport findThinFeatures(const WallGrid& wall, double diameter, Progress& progress) {
    const openvdb::FloatGrid& grid = *wall.grid;
    const double h = wall.voxelM;
    const double wallLimit = 2.0 * h;
    const double gapLimit = std::max(2.0 * h, diameter);
    openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(grid.tree());
    std::vector<std::vector<Flag>> perLeaf(leaves.leafCount());
    progress.beginStage("thin features", leaves.leafCount());

    auto classify = [&](double s, double width) -> int {
        if (s < 0) return width < wallLimit ? kWall : -1;
        if (width < 2.0 * h) return kUnresolvedGap;
        return width < gapLimit ? kNarrowGap : -1;
    };

    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.leafCount(), 16), [&](const auto& r) {
        auto acc = grid.getConstUnsafeAccessor();
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            for (auto it = leaves.leaf(i).cbeginValueOn(); it; ++it) {
                const double v = *it;
                if (!std::isfinite(v) || v == 0) continue;
                const double s = v < 0 ? -1.0 : 1.0;
                const openvdb::Coord ijk = it.getCoord();
                double best = std::numeric_limits<double>::infinity();
                for (int a = 0; a < 3; ++a) {
                    openvdb::Coord up = ijk, down = ijk;
                    up[a] += 1;
                    down[a] -= 1;
                    float fu, fd;
                    const bool hasUp = acc.probeValue(up, fu) && std::isfinite(fu);
                    const bool hasDown = acc.probeValue(down, fd) && std::isfinite(fd);
                    Eigen::Vector3d g0, gu, gd;
                    // Unresolved sheet between x and x + e.
                    if (hasUp && (fu < 0) == (v < 0) && s * (v + fu) < h * (1 - 1e-3) &&
                        centralGradient(acc, ijk, h, g0) && centralGradient(acc, up, h, gu) &&
                        g0.normalized().dot(gu.normalized()) < -0.7)
                        best = std::min(best, 0.0);
                    // Ridge at x.
                    if (!hasUp || !hasDown) continue;
                    if (!(s * v >= s * fu && s * v >= s * fd)) continue;
                    if (!centralGradient(acc, up, h, gu) || !centralGradient(acc, down, h, gd))
                        continue;
                    const Eigen::Vector3d nu = gu.normalized(), nd = gd.normalized();
                    if (nu.dot(nd) >= -0.7) continue;
                    const double slope = 0.5 * (std::abs(nu[a]) + std::abs(nd[a]));
                    best = std::min(best, s * (fu + fd) + 2.0 * slope * h);
                }
                if (!std::isfinite(best)) continue;
                // A sheet thinner than a voxel between two voxels of one sign is of the other
                // material: solid between free-space voxels, free space between solid ones.
                const double material = best == 0.0 ? -s : s;
                const int kind = classify(material, best);
                if (kind >= 0) perLeaf[i].push_back({ijk, kind, best});
            }
            progress.advance();
        }
    });
    progress.endStage();

    ThinFeatureReport report;
    std::unordered_map<openvdb::Coord, std::pair<int, double>, CoordHash> flagged;
    std::vector<openvdb::Coord> order;
    for (const auto& list : perLeaf)
        for (const Flag& f : list) {
            flagged.emplace(f.ijk, std::make_pair(f.kind, f.width));
            order.push_back(f.ijk);
            if (f.kind == kWall) ++report.thinWallVoxels;
            else if (f.kind == kUnresolvedGap) ++report.unresolvedGapVoxels;
            else ++report.narrowGapVoxels;
        }
    // 26-connected regions of one kind, seeded in leaf order (deterministic).
    std::unordered_set<openvdb::Coord, CoordHash> seen;
    for (const openvdb::Coord& start : order) {
        if (seen.count(start)) continue;
        const int kind = flagged[start].first;
        ThinRegion region;
        region.kind = kKindNames[kind];
        region.minWidthM = std::numeric_limits<double>::infinity();
        region.centroid.setZero();
        region.lo = region.hi = voxelWorld(grid, start);
        std::vector<openvdb::Coord> stack{start};
        seen.insert(start);
        while (!stack.empty()) {
            const openvdb::Coord c = stack.back();
            stack.pop_back();
            const Eigen::Vector3d w = voxelWorld(grid, c);
            ++region.voxels;
            region.centroid += w;
            region.lo = region.lo.cwiseMin(w);
            region.hi = region.hi.cwiseMax(w);
            region.minWidthM = std::min(region.minWidthM, flagged[c].second);
            for (int dx = -1; dx <= 1; ++dx)
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dz = -1; dz <= 1; ++dz) {
                        const openvdb::Coord n = c.offsetBy(dx, dy, dz);
                        auto it = flagged.find(n);
                        if (it == flagged.end() || it->second.first != kind || seen.count(n))
                            continue;
                        seen.insert(n);
                        stack.push_back(n);
                    }
        }
        region.centroid /= static_cast<double>(region.voxels);
        report.regions.push_back(region);
    }
    std::stable_sort(report.regions.begin(), report.regions.end(),
                     [](const ThinRegion& a, const ThinRegion& b) { return a.voxels > b.voxels; });
    return report;
}

}  // namespace sdfdem
