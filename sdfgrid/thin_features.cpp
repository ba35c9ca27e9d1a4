#include "sdfgrid/thin_features.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_set>

#include <openvdb/tools/Interpolation.h>
#include <openvdb/tree/LeafManager.h>

#include "core/error.h"
#include "sdfgrid/voxel_geometry.h"

namespace sdfdem {

namespace {

enum Kind { kWall = 0, kUnresolvedGap = 1, kNarrowGap = 2 };
const char* kKindNames[] = {"thin wall", "unresolved gap", "narrow gap"};

struct Flag {
    openvdb::Coord ijk;
    int kind;
    double width;
};

// The narrowest free-space width one leaf's rays measured (index space).
struct Opening {
    double width = std::numeric_limits<double>::infinity();
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
};

struct CoordHash {
    std::size_t operator()(const openvdb::Coord& c) const {
        return (std::size_t(std::uint32_t(c.x())) * 73856093u) ^
               (std::size_t(std::uint32_t(c.y())) * 19349663u) ^
               (std::size_t(std::uint32_t(c.z())) * 83492791u);
    }
};

// The kind of a feature of this width on this side of the wall (material < 0: solid), or −1
// when it is wide enough.
struct FeatureLimits {
    double h;              // the voxel
    double wallLimit;      // solid thinner than this is a thin wall
    double gapLimit;       // free space thinner than this is a narrow gap
    double openingSearch;  // free space is measured up to this width

    int classify(double material, double width) const {
        if (material < 0) return width < wallLimit ? kWall : -1;
        if (width < 2.0 * h) return kUnresolvedGap;
        return width < gapLimit ? kNarrowGap : -1;
    }
};

// Trilinear φ at an index-space position (voxel centres at integers).
template <typename Accessor>
double sampleIndex(const Accessor& acc, const Eigen::Vector3d& x) {
    return static_cast<double>(
        openvdb::tools::BoxSampler::sample(acc, openvdb::Vec3R(x.x(), x.y(), x.z())));
}

// Unresolved sheets between voxel ijk (value v, side s, unit gradient n0) and its +x, +y, +z
// neighbours: the same sign, nearer to each other's surface than a voxel, opposite gradients.
template <typename Accessor>
void flagSheets(const Accessor& acc, const openvdb::Coord& ijk, double v, double s,
                const Eigen::Vector3d& n0, const FeatureLimits& limits, std::vector<Flag>& flags) {
    const double h = limits.h;
    for (int a = 0; a < 3; ++a) {
        openvdb::Coord up = ijk;
        up[a] += 1;
        float fu;
        Eigen::Vector3d gu;
        if (acc.probeValue(up, fu) && std::isfinite(fu) && (fu < 0) == (v < 0) &&
            s * (v + fu) < h * (1 - 1e-3) && centralGradient(acc, up, h, gu) &&
            n0.dot(gu.normalized()) < -0.7) {
            const int kind = limits.classify(-s, 0.0);
            if (kind >= 0) flags.push_back({ijk, kind, 0.0});
        }
    }
}

// A ray from surface-layer voxel ijk across its own material (index space: voxels), marched by
// sphere tracing until it crosses a surface that faces it; the feature is flagged at the ray's
// midpoint when it is thin enough; a free-space width is kept when it is the leaf's narrowest.
template <typename Accessor>
void flagAlongRay(const Accessor& acc, const openvdb::Coord& ijk, double v, double s,
                  const Eigen::Vector3d& n0, const FeatureLimits& limits, std::vector<Flag>& flags,
                  Opening& narrowest) {
    const double h = limits.h;
    const double limit =
        (s < 0 ? limits.wallLimit : std::max(limits.gapLimit, limits.openingSearch)) / h;
    const Eigen::Vector3d start(ijk.x(), ijk.y(), ijk.z());
    const Eigen::Vector3d direction = s * n0;
    const double behind = s * v / h;  // distance back to the wall x sits on
    double t = 0.0, previous = s * v / h;
    for (int step = 0; step < 10000 && t + behind < limit; ++step) {
        const double advance = std::max(previous, 0.5);
        const double next = t + advance;
        const double f = s * sampleIndex(acc, start + next * direction) / h;
        if (f <= 0.0) {
            const double crossing = t + advance * previous / (previous - f);
            const double width = crossing + behind;
            const Eigen::Vector3d end = start + crossing * direction;
            const double e = 0.5;
            Eigen::Vector3d ge;
            for (int a = 0; a < 3; ++a) {
                Eigen::Vector3d d = Eigen::Vector3d::Zero();
                d[a] = e;
                ge[a] = sampleIndex(acc, end + d) - sampleIndex(acc, end - d);
            }
            if (width < limit && ge.norm() > 0 && s * ge.normalized().dot(direction) < -0.7) {
                const int kind = limits.classify(s, width * h);
                const Eigen::Vector3d mid = start + (0.5 * width - behind) * direction;
                if (s > 0 && width < narrowest.width) narrowest = {width, mid};
                if (kind >= 0)
                    flags.push_back({openvdb::Coord(static_cast<int>(std::lround(mid.x())),
                                                    static_cast<int>(std::lround(mid.y())),
                                                    static_cast<int>(std::lround(mid.z()))),
                                     kind, width * h});
            }
            return;
        }
        t = next;
        previous = f;
    }
}

// Flags the thin features seen from every active voxel of one leaf.
template <typename Leaf, typename Accessor>
void flagLeaf(const Leaf& leaf, const Accessor& acc, const FeatureLimits& limits,
              std::vector<Flag>& flags, Opening& narrowest) {
    const double h = limits.h;
    for (auto it = leaf.cbeginValueOn(); it; ++it) {
        const double v = *it;
        if (!std::isfinite(v) || v == 0) continue;
        const double s = v < 0 ? -1.0 : 1.0;
        // Only the surface layer, the voxels at most one voxel from the wall: a sheet's pair
        // lies nearer, and a wall through voxel centres has its layer at exactly one voxel.
        if (s * v > h * (1 + 1e-6)) continue;
        const openvdb::Coord ijk = it.getCoord();
        Eigen::Vector3d g0;
        if (!centralGradient(acc, ijk, h, g0) || g0.norm() == 0) continue;
        const Eigen::Vector3d n0 = g0.normalized();
        flagSheets(acc, ijk, v, s, n0, limits, flags);
        flagAlongRay(acc, ijk, v, s, n0, limits, flags, narrowest);
    }
}

using FlagMap = std::unordered_map<openvdb::Coord, std::pair<int, double>, CoordHash>;

// The region of one kind 26-connected to `start`, marking its voxels seen.
ThinRegion growRegion(const openvdb::Coord& start, FlagMap& flagged,
                      std::unordered_set<openvdb::Coord, CoordHash>& seen,
                      const openvdb::FloatGrid& grid) {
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
                    if (it == flagged.end() || it->second.first != kind || seen.count(n)) continue;
                    seen.insert(n);
                    stack.push_back(n);
                }
    }
    region.centroid /= static_cast<double>(region.voxels);
    return region;
}

// The flags of all leaves counted once per voxel and grouped into regions, largest first.
ThinFeatureReport groupFlags(const std::vector<std::vector<Flag>>& perLeaf,
                             const openvdb::FloatGrid& grid) {
    ThinFeatureReport report;
    FlagMap flagged;
    std::vector<openvdb::Coord> order;
    for (const auto& list : perLeaf)
        for (const Flag& f : list) {
            auto [it, inserted] = flagged.emplace(f.ijk, std::make_pair(f.kind, f.width));
            if (!inserted) {  // rays from both walls meet at the same midpoint
                if (f.kind == it->second.first)
                    it->second.second = std::min(it->second.second, f.width);
                continue;
            }
            order.push_back(f.ijk);
            if (f.kind == kWall)
                ++report.thinWallVoxels;
            else if (f.kind == kUnresolvedGap)
                ++report.unresolvedGapVoxels;
            else
                ++report.narrowGapVoxels;
        }
    // 26-connected regions of one kind, seeded in leaf order (deterministic).
    std::unordered_set<openvdb::Coord, CoordHash> seen;
    for (const openvdb::Coord& start : order)
        if (!seen.count(start)) report.regions.push_back(growRegion(start, flagged, seen, grid));
    std::stable_sort(report.regions.begin(), report.regions.end(),
                     [](const ThinRegion& a, const ThinRegion& b) { return a.voxels > b.voxels; });
    return report;
}

}  // namespace

ThinFeatureReport findThinFeatures(const WallGrid& wall, const ThinFeatureOptions& options,
                                   Progress& progress) {
    const openvdb::FloatGrid& grid = *wall.grid;
    const double h = wall.voxelM;
    const FeatureLimits limits{h, 2.0 * h, std::max(2.0 * h, options.particleDiameterM),
                               options.openingSearchM};
    openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(grid.tree());
    std::vector<std::vector<Flag>> perLeaf(leaves.leafCount());
    std::vector<Opening> narrowest(leaves.leafCount());
    progress.beginStage("thin features", leaves.leafCount());
    const tbb::blocked_range<std::size_t> all(0, leaves.leafCount(), 16);
    tbb::parallel_for(all, [&](const auto& r) {
        if (progress.wasInterrupted()) return;  // a stop signal: leave the rest undone
        auto acc = grid.getConstUnsafeAccessor();
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            flagLeaf(leaves.leaf(i), acc, limits, perLeaf[i], narrowest[i]);
            progress.advance();
        }
    });
    progress.endStage();
    if (progress.wasInterrupted()) throw Interrupted();
    ThinFeatureReport report = groupFlags(perLeaf, grid);
    // In leaf order, the first of equal widths: the same answer for any thread count.
    Opening least;
    for (const Opening& o : narrowest)
        if (o.width < least.width) least = o;
    if (std::isfinite(least.width)) {
        report.narrowestOpeningM = least.width * h;
        const openvdb::Vec3d at =
            grid.indexToWorld(openvdb::Vec3d(least.mid.x(), least.mid.y(), least.mid.z()));
        report.narrowestOpeningAt = Eigen::Vector3d(at.x(), at.y(), at.z());
    }
    return report;
}

}  // namespace sdfdem
