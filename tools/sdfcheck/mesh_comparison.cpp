#include "tools/sdfcheck/mesh_comparison.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <memory>
#include <random>

#include <fmt/format.h>
#include <openvdb/tree/LeafManager.h>

#include "core/error.h"
#include "tools/mesh2sdf/leaf_nearest.h"
#include "tools/mesh2sdf/mesh_distance.h"
#include "tools/mesh2sdf/pseudonormal_sign.h"
#include "tools/mesh2sdf/winding_number.h"
#include "tools/sdfcheck/level_set_checks.h"

namespace sdfdem {

namespace {

struct VoxelResult {
    openvdb::Coord ijk;
    float value;
    float error;  // value − exact, computed in double
    float angle;  // degrees, < 0 when undefined
};

ErrorStats statsOf(std::vector<double> v) {
    ErrorStats s;
    s.voxels = v.size();
    if (v.empty()) return s;
    double sum = 0, sum2 = 0;
    for (double e : v) s.max = std::max(s.max, e), sum += e, sum2 += e * e;
    s.mean = sum / v.size();
    s.rms = std::sqrt(sum2 / v.size());
    s.p99 = quantile(v, 0.99);
    return s;
}

}  // namespace

MeshComparison compareWithMesh(const WallGrid& wall, const TriangleMesh& mesh,
                               const MeshComparisonOptions& o, Progress& progress) {
    const openvdb::FloatGrid& grid = *wall.grid;
    const double h = wall.voxelM;
    // The leaf search takes voxel (i, j, k) at (i, j, k) h. A grid of another tool may have
    // its lattice shifted by t (world = t + ijk h): the mesh is shifted by −t instead, which
    // changes no distance. Rotated lattices are refused rather than compared wrongly.
    const openvdb::math::Mat4d m = grid.transform().baseMap()->getAffineMap()->getMat4();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (std::abs(m(r, c) - (r == c ? h : 0.0)) > 1e-9 * h)
                throw UsageError(fmt::format("grid '{}' has a rotated or sheared index space; the "
                                             "mesh comparison needs axis-aligned voxels",
                                             wall.name),
                                 "resample the grid onto an axis-aligned transform");
    const Eigen::Vector3d shift(m(3, 0), m(3, 1), m(3, 2));
    TriangleMesh local = mesh;
    for (auto& v : local.vertices) v -= shift;
    const MeshDistance distance(local);
    std::unique_ptr<PseudonormalSign> pseudo;
    std::unique_ptr<WindingNumber> winding;
    if (o.windingSign) winding = std::make_unique<WindingNumber>(local);
    else pseudo = std::make_unique<PseudonormalSign>(local);

    // The voxels to compare, leaf by leaf in tree order. A sample draws global indices of the
    // active voxels (seeded) and takes those.
    openvdb::tree::LeafManager<const openvdb::FloatTree> leaves(grid.tree());
    std::vector<std::size_t> firstIndex(leaves.leafCount() + 1, 0);
    for (std::size_t i = 0; i < leaves.leafCount(); ++i)
        firstIndex[i + 1] = firstIndex[i] + leaves.leaf(i).onVoxelCount();
    const std::size_t total = firstIndex.back();
    std::vector<char> chosen;
    if (o.sample > 0 && o.sample < total) {
        std::vector<std::uint32_t> order(total);
        std::iota(order.begin(), order.end(), 0u);
        std::mt19937_64 rng(o.seed);
        std::shuffle(order.begin(), order.end(), rng);
        chosen.assign(total, 0);
        for (std::size_t k = 0; k < o.sample; ++k) chosen[order[k]] = 1;
    }

    const double cap = std::max(std::abs(static_cast<double>(grid.background())), wall.interiorBandM) +
                       2.0 * h;
    std::vector<std::vector<VoxelResult>> results(leaves.leafCount());
    progress.beginStage("mesh distances", leaves.leafCount());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.leafCount(), 4), [&](const auto& r) {
        auto acc = grid.getConstUnsafeAccessor();
        LeafNearest search(distance, h);
        std::vector<openvdb::Coord> voxels;
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const auto& leaf = leaves.leaf(i);
            voxels.clear();
            std::size_t index = firstIndex[i];
            for (auto it = leaf.cbeginValueOn(); it; ++it, ++index)
                if (chosen.empty() || chosen[index]) voxels.push_back(it.getCoord());
            progress.advance();
            if (voxels.empty()) continue;
            // Sub-block by sub-block, so that each sub-block's list is narrowed once.
            std::sort(voxels.begin(), voxels.end(), [](const openvdb::Coord& x, const openvdb::Coord& y) {
                const openvdb::Coord sx = x & ~openvdb::Coord::ValueType(3), sy = y & ~openvdb::Coord::ValueType(3);
                return sx < sy || (sx == sy && x < y);
            });
            const openvdb::Coord origin = leaf.origin();
            const Eigen::Vector3d centre = search.voxelCentre(origin) + Eigen::Vector3d::Constant(3.5 * h);
            const MeshNearest c = distance.nearest(centre);
            search.beginLeaf(origin, c.distance, cap);
            std::uint32_t seed = c.triangle;
            openvdb::Coord sub(std::numeric_limits<int>::min());
            results[i].reserve(voxels.size());
            for (const openvdb::Coord& ijk : voxels) {
                const openvdb::Coord subOrigin = ijk & ~openvdb::Coord::ValueType(3);
                if (subOrigin != sub) {
                    search.beginSubBlock(subOrigin, seed);
                    sub = subOrigin;
                }
                const float value = leaf.getValue(ijk);
                if (!std::isfinite(value)) {
                    results[i].push_back({ijk, value, 0.0f, -1.0f});
                    continue;
                }
                const Eigen::Vector3d p = search.voxelCentre(ijk);
                MeshNearest n = search.nearest(p, seed);
                if (n.distance >= cap) n = distance.nearest(p, seed);
                seed = n.triangle;
                const double s = pseudo ? pseudo->sign(p, n) : ((*winding)(p) > 0.5 ? -1.0 : 1.0);
                float angle = -1.0f;
                Eigen::Vector3d g;
                if (n.distance > 0.5 * h && centralGradient(acc, ijk, h, g) && g.norm() > 0) {
                    const Eigen::Vector3d direction = s * (p - n.point) / n.distance;
                    const double cosine = std::clamp(g.normalized().dot(direction), -1.0, 1.0);
                    angle = static_cast<float>(std::acos(cosine) * 180.0 / M_PI);
                }
                // The exact value is kept in double as a difference: value − exact is the error.
                results[i].push_back({ijk, value, static_cast<float>(value - s * n.distance), angle});
            }
        }
    });
    progress.endStage();

MeshComparison out;
    std::vector<double> all, angles;
    std::vector<std::vector<double>> bands;
    std::vector<std::pair<float, const VoxelResult*>> ranked;
    for (const auto& list : results)
        for (const VoxelResult& v : list) {
            if (!std::isfinite(v.value)) {
                ++out.skippedNonFinite;
                continue;
            }
            ++out.compared;
            const double error = v.error;
            const double exact = static_cast<double>(v.value) - error;
            if (o.keepErrors) out.errors.emplace_back(v.ijk, v.error);
            const bool signError = std::abs(exact) > o.signIgnoreM && (v.value < 0) != (exact < 0);
            const VoxelFinding f{v.ijk, voxelWorld(grid, v.ijk), v.value, exact};
            if (signError) {
                ++out.signErrors;
                if (out.signErrorAt.size() < 100) out.signErrorAt.push_back(f);
            } else if (std::abs(error) > o.toleranceM) {
                ++out.distanceErrors;
                if (out.distanceErrorAt.size() < 100) out.distanceErrorAt.push_back(f);
            }
            all.push_back(std::abs(error));
            const auto band = static_cast<std::size_t>(std::abs(exact) / h);
            if (bands.size() <= band) bands.resize(band + 1);
            bands[band].push_back(std::abs(error));
            if (v.angle >= 0) angles.push_back(v.angle);
            ranked.emplace_back(std::abs(v.error), &v);
        }
    out.overall = statsOf(std::move(all));
    for (auto& b : bands) out.byBand.push_back(statsOf(std::move(b)));
    out.angleDegrees = statsOf(std::move(angles));
    const std::size_t worst = std::min(o.worst, ranked.size());
    std::partial_sort(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(worst), ranked.end(),
                      [](const auto& a, const auto& b) {
                          return a.first > b.first || (a.first == b.first && a.second->ijk < b.second->ijk);
                      });
    for (std::size_t i = 0; i < worst; ++i) {
        const VoxelResult& v = *ranked[i].second;
        out.worst.push_back({v.ijk, voxelWorld(grid, v.ijk), v.value, static_cast<double>(v.value) - v.error});
    }
    return out;
}

}  // namespace sdfdem
