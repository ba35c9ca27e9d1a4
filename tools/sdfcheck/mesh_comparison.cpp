#include "tools/sdfcheck/mesh_comparison.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <random>

#include <fmt/format.h>
#include <openvdb/tree/LeafManager.h>

#include "core/error.h"
#include "mesh/leaf_nearest.h"
#include "mesh/mesh_distance.h"
#include "mesh/pseudonormal_sign.h"
#include "mesh/winding_number.h"
#include "sdfgrid/voxel_geometry.h"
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
    for (float e : v)
        s.max = std::max(s.max, static_cast<double>(e)), sum += e, sum2 += double(e) * e;
    s.mean = sum / v.size();
    s.rms = std::sqrt(sum2 / v.size());
    const std::size_t k =
        std::min(v.size() - 1, static_cast<std::size_t>(0.99 * (v.size() - 1) + 0.5));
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
    std::vector<VoxelResult> worst;  // the leaf's largest |error|, at most `worst`
    std::vector<std::pair<openvdb::Coord, float>> errors;
};

bool larger(const VoxelResult& a, const VoxelResult& b) {
    const float ea = std::abs(a.error), eb = std::abs(b.error);
    return ea > eb || (ea == eb && a.ijk < b.ijk);
}

// The `count` largest errors seen, as a heap with the smallest of them on top.
void keepWorst(std::vector<VoxelResult>& worst, const VoxelResult& v, std::size_t count) {
    if (worst.size() < count) {
        worst.push_back(v);
        std::push_heap(worst.begin(), worst.end(), larger);
    } else if (larger(v, worst.front())) {
        std::pop_heap(worst.begin(), worst.end(), larger);
        worst.back() = v;
        std::push_heap(worst.begin(), worst.end(), larger);
    }
}

// The leaf search takes voxel (i, j, k) at (i, j, k) h. A grid of another tool may have its
// lattice shifted by t (world = t + ijk h): the mesh is shifted by −t instead, which changes no
// distance. Rotated lattices are refused rather than compared wrongly. Returns t.
Eigen::Vector3d latticeShift(const WallGrid& wall) {
    const double h = wall.voxelM;
    const openvdb::math::Mat4d m = wall.grid->transform().baseMap()->getAffineMap()->getMat4();
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
            if (std::abs(m(r, c) - (r == c ? h : 0.0)) > 1e-9 * h)
                throw UsageError(fmt::format("grid '{}' has a rotated or sheared index space; the "
                                             "mesh comparison needs axis-aligned voxels",
                                             wall.name),
                                 "resample the grid onto an axis-aligned transform");
    return Eigen::Vector3d(m(3, 0), m(3, 1), m(3, 2));
}

using LeafManager = openvdb::tree::LeafManager<const openvdb::FloatTree>;

// The global index of each leaf's first active voxel, in tree order; the last entry is the
// number of active voxels.
std::vector<std::size_t> firstActiveIndices(const LeafManager& leaves) {
    std::vector<std::size_t> firstIndex(leaves.leafCount() + 1, 0);
    for (std::size_t i = 0; i < leaves.leafCount(); ++i)
        firstIndex[i + 1] = firstIndex[i] + leaves.leaf(i).onVoxelCount();
    return firstIndex;
}

// A sample draws global indices of the active voxels (seeded) and marks those; empty: all.
std::vector<char> sampleMask(std::size_t total, const MeshComparisonOptions& o) {
    std::vector<char> chosen;
    if (o.sample > 0 && o.sample < total) {
        std::vector<std::uint32_t> order(total);
        std::iota(order.begin(), order.end(), 0u);
        std::mt19937_64 rng(o.seed);
        std::shuffle(order.begin(), order.end(), rng);
        chosen.assign(total, 0);
        for (std::size_t k = 0; k < o.sample; ++k) chosen[order[k]] = 1;
    }
    return chosen;
}

// The active voxels of a leaf that are compared (all, or the sampled ones).
void chosenVoxels(const openvdb::FloatTree::LeafNodeType& leaf, std::size_t firstIndex,
                  const std::vector<char>& chosen, std::vector<openvdb::Coord>& voxels) {
    voxels.clear();
    std::size_t index = firstIndex;
    for (auto it = leaf.cbeginValueOn(); it; ++it, ++index)
        if (chosen.empty() || chosen[index]) voxels.push_back(it.getCoord());
}

// A grid's voxels against the exact signed distance of the (shifted) mesh.
struct ExactComparison {
    const openvdb::FloatGrid& grid;
    const MeshDistance& distance;
    const PseudonormalSign* pseudo;  // exactly one of pseudo and winding
    const WindingNumber* winding;
    const MeshComparisonOptions& options;
    double h;
    double cap;  // a leaf search's nearest at or beyond this is found again by the tree

    // The voxel's error and gradient angle; `seed` is the nearest triangle of the voxel before.
    template <typename Accessor>
    VoxelResult compareVoxel(const openvdb::Coord& ijk, float value, const Accessor& acc,
                             LeafNearest& search, std::uint32_t& seed) const {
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
        return {ijk, value, static_cast<float>(value - s * n.distance), angle};
    }

    void record(LeafSummary& sum, const VoxelResult& v) const {
        const double exact = static_cast<double>(v.value) - v.error;
        ++sum.compared;
        if (options.keepErrors) sum.errors.emplace_back(v.ijk, v.error);
        const bool signError =
            std::abs(exact) > options.signIgnoreM && (v.value < 0) != (exact < 0);
        if (signError || std::abs(v.error) > options.toleranceM) {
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
        if (options.worst > 0) keepWorst(sum.worst, v, options.worst);
    }

    // The leaf's chosen voxels (reordered), sub-block by sub-block so that each sub-block's
    // candidate list is narrowed once.
    template <typename Accessor>
    void compareLeaf(const openvdb::FloatTree::LeafNodeType& leaf,
                     std::vector<openvdb::Coord>& voxels, const Accessor& acc, LeafNearest& search,
                     LeafSummary& sum) const {
        const auto subBlock = [](const openvdb::Coord& c) {
            return c & ~openvdb::Coord::ValueType(3);
        };
        std::sort(voxels.begin(), voxels.end(),
                  [&](const openvdb::Coord& x, const openvdb::Coord& y) {
                      const openvdb::Coord sx = subBlock(x), sy = subBlock(y);
                      return sx < sy || (sx == sy && x < y);
                  });
        const openvdb::Coord origin = leaf.origin();
        const Eigen::Vector3d centre =
            search.voxelCentre(origin) + Eigen::Vector3d::Constant(3.5 * h);
        const MeshNearest c = distance.nearest(centre);
        search.beginLeaf(origin, c.distance, cap);
        std::uint32_t seed = c.triangle;
        openvdb::Coord sub(std::numeric_limits<int>::min());
        for (const openvdb::Coord& ijk : voxels) {
            const openvdb::Coord subOrigin = subBlock(ijk);
            if (subOrigin != sub) {
                search.beginSubBlock(subOrigin, seed);
                sub = subOrigin;
            }
            const float value = leaf.getValue(ijk);
            if (!std::isfinite(value)) {
                ++sum.nonFinite;
                continue;
            }
            record(sum, compareVoxel(ijk, value, acc, search, seed));
        }
    }
};

// The leaves' summaries merged in tree order: counts, findings, statistics, the worst voxels.
MeshComparison mergeSummaries(std::vector<LeafSummary>& summaries, const MeshComparisonOptions& o,
                              const openvdb::FloatGrid& grid) {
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
        out.worst.push_back(
            {v.ijk, voxelWorld(grid, v.ijk), v.value, static_cast<double>(v.value) - v.error});
    }
    return out;
}

}  // namespace

MeshComparison compareWithMesh(const WallGrid& wall, const TriangleMesh& mesh,
                               const MeshComparisonOptions& o, Progress& progress) {
    const openvdb::FloatGrid& grid = *wall.grid;
    const double h = wall.voxelM;
    const Eigen::Vector3d shift = latticeShift(wall);
    TriangleMesh local = mesh;
    for (auto& v : local.vertices) v -= shift;
    const MeshDistance distance(local);
    std::unique_ptr<PseudonormalSign> pseudo;
    std::unique_ptr<WindingNumber> winding;
    if (o.windingSign)
        winding = std::make_unique<WindingNumber>(local);
    else
        pseudo = std::make_unique<PseudonormalSign>(local);

    // The voxels to compare, leaf by leaf in tree order.
    LeafManager leaves(grid.tree());
    const std::vector<std::size_t> firstIndex = firstActiveIndices(leaves);
    const std::vector<char> chosen = sampleMask(firstIndex.back(), o);
    const double cap =
        std::max(std::abs(static_cast<double>(grid.background())), wall.interiorBandM) + 2.0 * h;
    const ExactComparison compare{grid, distance, pseudo.get(), winding.get(), o, h, cap};
    std::vector<LeafSummary> summaries(leaves.leafCount());
    progress.beginStage("mesh distances", leaves.leafCount());
    const tbb::blocked_range<std::size_t> all(0, leaves.leafCount(), 4);
    tbb::parallel_for(all, [&](const auto& r) {
        if (progress.wasInterrupted()) return;  // a stop signal: leave the rest undone
        auto acc = grid.getConstUnsafeAccessor();
        LeafNearest search(distance, h);
        std::vector<openvdb::Coord> voxels;
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            chosenVoxels(leaves.leaf(i), firstIndex[i], chosen, voxels);
            progress.advance();
            if (voxels.empty()) continue;
            compare.compareLeaf(leaves.leaf(i), voxels, acc, search, summaries[i]);
        }
    });
    progress.endStage();
    if (progress.wasInterrupted()) throw Interrupted();
    return mergeSummaries(summaries, o, grid);
}

}  // namespace sdfdem
