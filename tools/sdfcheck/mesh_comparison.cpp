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
#include "mesh/leaf_nearest.h"
#include "mesh/mesh_distance.h"
#include "mesh/pseudonormal_sign.h"
#include "mesh/winding_number.h"
#include "tools/sdfcheck/level_set_checks.h"

namespace sdfdem {

namespace {

struct VoxelResult {
    openvdb::Coord ijk;
    float value;
    float error;  // value − exact, computed in double
    float angle;  // degrees, < 0 when undefined
};

// Statistics of |errors| (or angles), reordering the values in place for the percentile.
ErrorStats statsOf(std::vector<float>& v) {
    ErrorStats s;
    s.voxels = v.size();
    if (v.empty()) return s;
    double sum = 0, sum2 = 0;
    for (float e : v) s.max = std::max(s.max, static_cast<double>(e)), sum += e, sum2 += double(e) * e;
    s.mean = sum / v.size();
    s.rms = std::sqrt(sum2 / v.size());
    const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(0.99 * (v.size() - 1) + 0.5));
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
    s.p99 = v[k];
    return s;
}

// What one leaf contributes; leaves are merged in tree order, so the result does not depend
// on the thread count.
struct LeafSummary {
    std::size_t compared = 0, nonFinite = 0, signErrors = 0, distanceErrors = 0;
    std::vector<VoxelFinding> signAt, distanceAt;
    std::vector<std::vector<float>> bands;  // |error| by |d| band
    std::vector<float> angles;
    std::vector<VoxelResult> worst;          // the leaf's largest |error|, at most `worst`
    std::vector<std::pair<openvdb::Coord, float>> errors;
};

bool larger(const VoxelResult& a, const VoxelResult& b) {
    const float ea = std::abs(a.error), eb = std::abs(b.error);
    return ea > eb || (ea == eb && a.ijk < b.ijk);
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
    std::vector<LeafSummary> summaries(leaves.leafCount());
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
            LeafSummary& sum = summaries[i];
            auto record = [&](const VoxelResult& v) {
                const double exact = static_cast<double>(v.value) - v.error;
                ++sum.compared;
                if (o.keepErrors) sum.errors.emplace_back(v.ijk, v.error);
                const bool signError = std::abs(exact) > o.signIgnoreM && (v.value < 0) != (exact < 0);
                if (signError || std::abs(v.error) > o.toleranceM) {
                    const VoxelFinding f{v.ijk, voxelWorld(grid, v.ijk), v.value, exact};
                    if (signError) {
                        ++sum.signErrors;
                        if (sum.signAt.size() < 100) sum.signAt.push_back(f);
                    } else {
                        ++sum.distanceErrors;
                        if (sum.distanceAt.size() < 100) sum.distanceAt.push_back(f);
                    }
                }
                const auto band = static_cast<std::size_t>(std::abs(exact) / h);
                if (sum.bands.size() <= band) sum.bands.resize(band + 1);
                sum.bands[band].push_back(std::abs(v.error));
                if (v.angle >= 0) sum.angles.push_back(v.angle);
                if (o.worst > 0) {
                    if (sum.worst.size() < o.worst) {
                        sum.worst.push_back(v);
                        std::push_heap(sum.worst.begin(), sum.worst.end(), larger);
                    } else if (larger(v, sum.worst.front())) {
                        std::pop_heap(sum.worst.begin(), sum.worst.end(), larger);
                        sum.worst.back() = v;
                        std::push_heap(sum.worst.begin(), sum.worst.end(), larger);
                    }
                }
            };
            for (const openvdb::Coord& ijk : voxels) {
                const openvdb::Coord subOrigin = ijk & ~openvdb::Coord::ValueType(3);
                if (subOrigin != sub) {
                    search.beginSubBlock(subOrigin, seed);
                    sub = subOrigin;
                }
                const float value = leaf.getValue(ijk);
                if (!std::isfinite(value)) {
                    ++sum.nonFinite;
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
                record({ijk, value, static_cast<float>(value - s * n.distance), angle});
            }
        }
    });
    progress.endStage();

MeshComparison out;
    std::vector<float> all, angles;
    std::vector<std::vector<float>> bands;
    std::vector<VoxelResult> worst;
    for (LeafSummary& sum : summaries) {
        out.compared += sum.compared;
        out.skippedNonFinite += sum.nonFinite;
        out.signErrors += sum.signErrors;
        out.distanceErrors += sum.distanceErrors;
        for (const auto& f : sum.signAt)
            if (out.signErrorAt.size() < 100) out.signErrorAt.push_back(f);
        for (const auto& f : sum.distanceAt)
            if (out.distanceErrorAt.size() < 100) out.distanceErrorAt.push_back(f);
        if (bands.size() < sum.bands.size()) bands.resize(sum.bands.size());
        for (std::size_t b = 0; b < sum.bands.size(); ++b) {
            bands[b].insert(bands[b].end(), sum.bands[b].begin(), sum.bands[b].end());
            all.insert(all.end(), sum.bands[b].begin(), sum.bands[b].end());
            std::vector<float>().swap(sum.bands[b]);
        }
        angles.insert(angles.end(), sum.angles.begin(), sum.angles.end());
        std::vector<float>().swap(sum.angles);
        worst.insert(worst.end(), sum.worst.begin(), sum.worst.end());
        out.errors.insert(out.errors.end(), sum.errors.begin(), sum.errors.end());
    }
    out.overall = statsOf(all);
    for (auto& b : bands) out.byBand.push_back(statsOf(b));
    out.angleDegrees = statsOf(angles);
    std::sort(worst.begin(), worst.end(), larger);
    for (std::size_t i = 0; i < std::min(o.worst, worst.size()); ++i) {
        const VoxelResult& v = worst[i];
        out.worst.push_back({v.ijk, voxelWorld(grid, v.ijk), v.value, static_cast<double>(v.value) - v.error});
    }
    return out;
}

}  // namespace sdfdem
