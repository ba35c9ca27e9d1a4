#include "tools/sdfcheck/mesh_comparison.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include <fmt/format.h>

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
    double value, exact;
    double angle;  // degrees, < 0 when undefined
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

    // The voxels to compare, grouped by leaf (leaf origins in tree order).
    std::map<openvdb::Coord, std::vector<openvdb::Coord>> byLeaf;
    {
        std::vector<openvdb::Coord> all;
        for (auto it = grid.cbeginValueOn(); it; ++it)
            if (it.isVoxelValue()) all.push_back(it.getCoord());
        if (o.sample > 0 && o.sample < all.size()) {
            std::mt19937_64 rng(o.seed);
            std::shuffle(all.begin(), all.end(), rng);
            all.resize(o.sample);
        }
        for (const auto& c : all) byLeaf[c & ~openvdb::Coord::ValueType(7)].push_back(c);
    }
    std::vector<std::pair<openvdb::Coord, std::vector<openvdb::Coord>>> leaves(byLeaf.begin(),
                                                                               byLeaf.end());
    for (auto& [origin, voxels] : leaves) std::sort(voxels.begin(), voxels.end());

    const double cap = std::max(std::abs(static_cast<double>(grid.background())), wall.interiorBandM) +
                       2.0 * h;
    std::vector<std::vector<VoxelResult>> results(leaves.size());
    progress.beginStage("mesh distances", leaves.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, leaves.size(), 4), [&](const auto& r) {
        auto acc = grid.getConstUnsafeAccessor();
        LeafNearest search(distance, h);
        for (std::size_t i = r.begin(); i != r.end(); ++i) {
            const openvdb::Coord origin = leaves[i].first;
            const Eigen::Vector3d centre = search.voxelCentre(origin) + Eigen::Vector3d::Constant(3.5 * h);
            const MeshNearest c = distance.nearest(centre);
            search.beginLeaf(origin, c.distance, cap);
            std::uint32_t seed = c.triangle;
            openvdb::Coord sub(std::numeric_limits<int>::min());
            for (const openvdb::Coord& ijk : leaves[i].second) {
                const openvdb::Coord subOrigin = ijk & ~openvdb::Coord::ValueType(3);
                if (subOrigin != sub) {
                    search.beginSubBlock(subOrigin, seed);
                    sub = subOrigin;
                }
                const double value = acc.getValue(ijk);
                if (!std::isfinite(value)) {
                    results[i].push_back({ijk, value, 0.0, -1.0});
                    continue;
                }
                const Eigen::Vector3d p = search.voxelCentre(ijk);
                MeshNearest n = search.nearest(p, seed);
                if (n.distance >= cap) n = distance.nearest(p, seed);
                seed = n.triangle;
                const double s = pseudo ? pseudo->sign(p, n) : ((*winding)(p) > 0.5 ? -1.0 : 1.0);
                const double exact = s * n.distance;
                double angle = -1.0;
                Eigen::Vector3d g;
                if (n.distance > 0.5 * h && centralGradient(acc, ijk, h, g) && g.norm() > 0) {
                    const Eigen::Vector3d direction = s * (p - n.point) / n.distance;
                    const double cosine = std::clamp(g.normalized().dot(direction), -1.0, 1.0);
                    angle = std::acos(cosine) * 180.0 / M_PI;
                }
                results[i].push_back({ijk, value, exact, angle});
            }
            progress.advance();
        }
    });
    progress.endStage();

    MeshComparison out;
    std::vector<double> all, angles;
    std::vector<std::vector<double>> bands;
    std::vector<VoxelResult> flat;
    for (const auto& list : results)
        for (const VoxelResult& v : list) {
            if (!std::isfinite(v.value)) {
                ++out.skippedNonFinite;
                continue;
            }
            ++out.compared;
            const double error = v.value - v.exact;
            out.errors.emplace_back(v.ijk, static_cast<float>(error));
            const bool signError =
                std::abs(v.exact) > o.signIgnoreM && (v.value < 0) != (v.exact < 0);
            const VoxelFinding f{v.ijk, voxelWorld(grid, v.ijk), v.value, v.exact};
            if (signError) {
                ++out.signErrors;
                if (out.signErrorAt.size() < 100) out.signErrorAt.push_back(f);
            } else if (std::abs(error) > o.toleranceM) {
                ++out.distanceErrors;
                if (out.distanceErrorAt.size() < 100) out.distanceErrorAt.push_back(f);
            }
            all.push_back(std::abs(error));
            const auto band = static_cast<std::size_t>(std::abs(v.exact) / h);
            if (bands.size() <= band) bands.resize(band + 1);
            bands[band].push_back(std::abs(error));
            if (v.angle >= 0) angles.push_back(v.angle);
            flat.push_back(v);
        }
    out.overall = statsOf(all);
    for (auto& b : bands) out.byBand.push_back(statsOf(b));
    out.angleDegrees = statsOf(angles);
    std::partial_sort(flat.begin(), flat.begin() + std::min(o.worst, flat.size()), flat.end(),
                      [](const VoxelResult& a, const VoxelResult& b) {
                          const double ea = std::abs(a.value - a.exact), eb = std::abs(b.value - b.exact);
                          return ea > eb || (ea == eb && a.ijk < b.ijk);
                      });
    for (std::size_t i = 0; i < std::min(o.worst, flat.size()); ++i)
        out.worst.push_back({flat[i].ijk, voxelWorld(grid, flat[i].ijk), flat[i].value, flat[i].exact});
    return out;
}

}  // namespace sdfdem
