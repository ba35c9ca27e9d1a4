#include "tools/mesh2sdf/narrow_band.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>
#include <openvdb/tools/SignedFloodFill.h>
#include <Eigen/Geometry>

#include "core/error.h"
#include "mesh/leaf_nearest.h"
#include "mesh/pseudonormal_sign.h"
#include "mesh/winding_number.h"

namespace sdfdem {

using LeafT = openvdb::FloatTree::LeafNodeType;

namespace {

constexpr int kLeafDim = LeafNearest::kLeafDim;
constexpr int kSubDim = LeafNearest::kSubDim;
constexpr int kBlockDim = 32;  // topology blocks: 4³ leaves

struct CandidateLeaf {
    openvdb::Coord origin;
    std::uint32_t triangle;  // nearest triangle of the leaf centre
    double centreDistance;
};

class SignOracle {
  public:
    SignOracle(const PseudonormalSign* p, const WindingNumber* w) : pseudo_(p), winding_(w) {}
    double operator()(const Eigen::Vector3d& p, const MeshNearest& nearest) const {
        if (pseudo_) return pseudo_->sign(p, nearest);
        return (*winding_)(p) > 0.5 ? -1.0 : 1.0;
    }
    /// Pseudonormals need the nearest feature; the winding number needs only the point.
    bool needsNearest() const { return pseudo_ != nullptr; }

  private:
    const PseudonormalSign* pseudo_;
    const WindingNumber* winding_;
};

class LeafBuilder {
  public:
    LeafBuilder(const MeshDistance& distance, const SignOracle& sign,
                const NarrowBandOptions& options)
        : distance_(distance), sign_(sign), options_(options), search_(distance, options.voxelM) {}

    /// The leaf's values and active mask; nullptr when no voxel is in the band.
    std::unique_ptr<LeafT> build(const CandidateLeaf& leaf, std::size_t& active) {
        const double h = options_.voxelM;
        const bool candidates = options_.search == NearestSearch::LeafCandidates;
        const double band = std::max(options_.exteriorBandM, options_.interiorBandM);
        if (candidates) search_.beginLeaf(leaf.origin, leaf.centreDistance, band);

        auto node =
            std::make_unique<LeafT>(leaf.origin, static_cast<float>(options_.exteriorBandM));
        const float outside = static_cast<float>(options_.exteriorBandM);
        const float inside = static_cast<float>(-options_.interiorBandM);
        // A voxel farther than `band` from the mesh is inactive: only its sign is needed, so the
        // candidate lists are capped at the band. With pseudonormals (a closed surface) the
        // open ball of radius d(q) about a voxel q holds no surface, so a neighbour p at
        // distance h < d(q) lies on q's side: such voxels inherit the sign. Others get it from
        // one seeded tree query (pseudonormals) or from the winding number, which needs no
        // nearest point.
        const bool propagate = sign_.needsNearest() && band > h * (1.0 + 1e-9);
        far_.fill(0.0);
        signs_.fill(0.0);
        std::uint32_t previous = leaf.triangle;
        std::size_t count = 0;
        for (int si = 0; si < kLeafDim; si += kSubDim)
            for (int sj = 0; sj < kLeafDim; sj += kSubDim)
                for (int sk = 0; sk < kLeafDim; sk += kSubDim) {
                    if (candidates)
                        search_.beginSubBlock(leaf.origin.offsetBy(si, sj, sk), previous);
                    for (int i = si; i < si + kSubDim; ++i)
                        for (int j = sj; j < sj + kSubDim; ++j)
                            for (int k = sk; k < sk + kSubDim; ++k) {
                                const openvdb::Coord ijk = leaf.origin.offsetBy(i, j, k);
                                const openvdb::Index offset = LeafT::coordToOffset(ijk);
                                const Eigen::Vector3d p(ijk.x() * h, ijk.y() * h, ijk.z() * h);
                                MeshNearest nearest;
                                if (candidates) {
                                    // A capped scan that ends below the cap is exact (every break
                                    // test it made compared with the true best); one that does not
                                    // says "beyond the band".
                                    nearest = search_.nearest(p, previous);
                                    if (nearest.distance >= band) {
                                        double inherited = 0.0;
                                        if (!sign_.needsNearest())
                                            inherited = sign_(p, nearest);
                                        else if (propagate)
                                            inherited = neighbourSign(i, j, k);
                                        if (inherited != 0.0) {
                                            signs_[offset] = inherited;
                                            far_[offset] = band > h ? band : 0.0;
                                            node->setValueOff(offset,
                                                              inherited < 0 ? inside : outside);
                                            continue;
                                        }
                                        nearest = distance_.nearest(p, previous);
                                    }
                                } else {
                                    nearest = distance_.nearest(p, previous);
                                }
                                previous = nearest.triangle;
                                const double s = sign_(p, nearest);
                                const double value = s * nearest.distance;
                                signs_[offset] = s;
                                far_[offset] = nearest.distance > h ? nearest.distance : 0.0;
                                if (value < options_.exteriorBandM &&
                                    value > -options_.interiorBandM) {
                                    node->setValueOn(offset, static_cast<float>(value));
                                    ++count;
                                } else {
                                    node->setValueOff(offset, value < 0 ? inside : outside);
                                }
                            }
                }
        active = count;
        if (count == 0) return nullptr;
        return node;
    }

  private:
    // The sign of an already computed face neighbour whose distance exceeds the voxel size;
    // 0 when there is none.
    double neighbourSign(int i, int j, int k) const {
        const int n[6][3] = {{i, j, k - 1}, {i, j - 1, k}, {i - 1, j, k},
                             {i, j, k + 1}, {i, j + 1, k}, {i + 1, j, k}};
        for (const auto& c : n) {
            if (c[0] < 0 || c[1] < 0 || c[2] < 0 || c[0] >= kLeafDim || c[1] >= kLeafDim ||
                c[2] >= kLeafDim)
                continue;
            const openvdb::Index o = (c[0] << 6) | (c[1] << 3) | c[2];
            if (far_[o] > 0.0 && signs_[o] != 0.0) return signs_[o];
        }
        return 0.0;
    }

    const MeshDistance& distance_;
    const SignOracle& sign_;
    const NarrowBandOptions& options_;
    LeafNearest search_;
    std::array<double, LeafT::SIZE> far_{};    // |d| when known to exceed h, else 0
    std::array<double, LeafT::SIZE> signs_{};  // 0 until computed
};

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<CandidateLeaf> findCandidateLeaves(const MeshDistance& distance,
                                               const NarrowBandOptions& options,
                                               Progress& progress) {
    const double h = options.voxelM;
    const double band = std::max(options.exteriorBandM, options.interiorBandM);
    const BoundingBox box = boundingBox(distance.mesh());
    // OpenVDB addresses voxels with 32-bit coordinates.
    const double span = ((box.max - box.min).maxCoeff() + 2.0 * band) / h;
    if (!(span < 1e9))
        throw UsageError(fmt::format("the grid would span {:.3g} voxels along an axis, more than "
                                     "OpenVDB's 32-bit coordinates address",
                                     span),
                         "choose a narrower --band or a larger --voxel");
    auto blockIndex = [&](double x, bool up) {
        const double v = up ? std::ceil(x / h) : std::floor(x / h);
        return static_cast<int>(std::floor(v / kBlockDim));
    };
    openvdb::Coord lo, hi;
    for (int a = 0; a < 3; ++a) {
        lo[a] = blockIndex(box.min[a] - band, false);
        hi[a] = blockIndex(box.max[a] + band, true);
    }
    const openvdb::Coord dims = hi - lo + openvdb::Coord(1);
    const std::size_t blocks = std::size_t(dims.x()) * dims.y() * dims.z();
    const double blockHalf = 0.5 * (kBlockDim - 1) * std::sqrt(3.0) * h;
    const double leafHalf = 0.5 * (kLeafDim - 1) * std::sqrt(3.0) * h;

    progress.beginStage("band topology", blocks);
    std::vector<std::vector<CandidateLeaf>> perBlock(blocks);
    std::atomic<bool> interrupted{false};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 16), [&](const auto& range) {
        if (progress.wasInterrupted()) {
            interrupted = true;
            return;
        }
        for (std::size_t b = range.begin(); b != range.end(); ++b) {
            const int bx = static_cast<int>(b / (std::size_t(dims.y()) * dims.z()));
            const int by = static_cast<int>((b / dims.z()) % dims.y());
            const int bz = static_cast<int>(b % dims.z());
            const openvdb::Coord origin((lo.x() + bx) * kBlockDim, (lo.y() + by) * kBlockDim,
                                        (lo.z() + bz) * kBlockDim);
            const double c = 0.5 * (kBlockDim - 1);
            const Eigen::Vector3d centre((origin.x() + c) * h, (origin.y() + c) * h,
                                         (origin.z() + c) * h);
            const MeshNearest coarse = distance.nearest(centre);
            if (coarse.distance - blockHalf >= band) continue;
            for (int i = 0; i < kBlockDim; i += kLeafDim)
                for (int j = 0; j < kBlockDim; j += kLeafDim)
                    for (int k = 0; k < kBlockDim; k += kLeafDim) {
                        const openvdb::Coord leaf = origin.offsetBy(i, j, k);
                        const double l = 0.5 * (kLeafDim - 1);
                        const Eigen::Vector3d lc((leaf.x() + l) * h, (leaf.y() + l) * h,
                                                 (leaf.z() + l) * h);
                        const MeshNearest n = distance.nearest(lc, coarse.triangle);
                        if (n.distance - leafHalf < band)
                            perBlock[b].push_back({leaf, n.triangle, n.distance});
                    }
        }
        progress.advance(range.size());
    });
    progress.endStage();
    if (interrupted) throw Interrupted();
    std::vector<CandidateLeaf> leaves;
    for (auto& v : perBlock) leaves.insert(leaves.end(), v.begin(), v.end());
    return leaves;
}

}  // namespace

std::size_t leafBytes(std::size_t leaves) {
    return leaves * (sizeof(LeafT) + 96);
}

std::size_t estimateNarrowBandBytes(const MeshDiagnosis& d, const NarrowBandOptions& o,
                                    bool winding) {
    const double h = o.voxelM;
    const double e = o.exteriorBandM, in = o.interiorBandM;
    // Active voxels: the band's volume over h³. A band thin against the part is its surface
    // area times the thickness; a wider one grows as the part's offset surfaces do (Steiner's
    // formula for a convex body, V(b) = V + A b + M b² + 4π/3 b³ with M ≤ π × its diameter),
    // so the outer terms keep a band of 10⁶ voxels from being estimated as a thin one.
    const double diameter = (d.bbox.max - d.bbox.min).norm();
    const double bandVolume =
        d.surfaceArea * (e + in) + M_PI * diameter * e * e + 4.0 / 3.0 * M_PI * e * e * e;
    // Leaves are about a third full in a band six voxels thick (OpenVDB's own level sets of
    // the bunny: 38%); allocate for 25%.
    const double leaves = bandVolume / (h * h * h) / (512.0 * 0.25) + 1.0;
    double bytes = leaves * (sizeof(LeafT) + 96.0);
    bytes += d.vertices * (sizeof(Eigen::Vector3d) * 2.0 + 16.0);  // mesh + normals
    bytes += d.triangles * (12.0 + MeshDistance::bytesPerTriangle() + 24.0 + 72.0);
    if (winding) bytes += d.triangles * (60.0 + 2.0 * 128.0 / 8.0);
    // Beyond what a size_t holds (a band of 1e19 voxels): as much as can be said.
    if (!(bytes < 1.8e19)) return std::numeric_limits<std::size_t>::max();
    return static_cast<std::size_t>(bytes);
}

openvdb::FloatGrid::Ptr buildNarrowBand(const MeshDistance& distance,
                                        const PseudonormalSign* pseudonormals,
                                        const WindingNumber* winding,
                                        const NarrowBandOptions& options, Progress& progress,
                                        NarrowBandStats* stats) {
    SDFDEM_ASSERT((pseudonormals != nullptr) != (winding != nullptr),
                  "exactly one sign method must be given");
    SDFDEM_ASSERT(options.voxelM > 0 && options.exteriorBandM > 0 && options.interiorBandM > 0,
                  "voxel and bands must be positive");
    NarrowBandStats local;
    NarrowBandStats& st = stats ? *stats : local;

    auto start = std::chrono::steady_clock::now();
    const std::vector<CandidateLeaf> candidates = findCandidateLeaves(distance, options, progress);
    st.candidateLeaves = candidates.size();
    st.topologySeconds = secondsSince(start);
    if (options.maxLeafBytes > 0 && leafBytes(candidates.size()) > options.maxLeafBytes) {
        throw UsageError(
            fmt::format("the grid needs {} leaves of 8³ voxels, {:.1f} GiB, more than the "
                        "{:.1f} GiB allowed",
                        candidates.size(), leafBytes(candidates.size()) / 1073741824.0,
                        options.maxLeafBytes / 1073741824.0),
            "choose a larger --voxel or a narrower --band, or raise --max-memory");
    }

    start = std::chrono::steady_clock::now();
    const SignOracle sign(pseudonormals, winding);
    std::vector<std::unique_ptr<LeafT>> leaves(candidates.size());
    std::vector<std::size_t> activeCounts(candidates.size(), 0);
    std::atomic<bool> interrupted{false};
    progress.beginStage("distances", candidates.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), 8),
                      [&](const auto& range) {
                          if (progress.wasInterrupted()) {
                              interrupted = true;
                              return;
                          }
                          LeafBuilder builder(distance, sign, options);
                          for (std::size_t i = range.begin(); i != range.end(); ++i)
                              leaves[i] = builder.build(candidates[i], activeCounts[i]);
                          progress.advance(range.size());
                      });
    progress.endStage();
    if (interrupted) throw Interrupted();

    auto grid = openvdb::FloatGrid::create(static_cast<float>(options.exteriorBandM));
    openvdb::FloatTree& tree = grid->tree();
    for (std::size_t i = 0; i < leaves.size(); ++i) {
        if (!leaves[i]) continue;
        st.activeVoxels += activeCounts[i];
        ++st.leaves;
        tree.addLeaf(leaves[i].release());
    }
    // Leaves hold exact signs already (minLevel 1 leaves them alone); the flood fill gives the
    // tiles between them ±band from their neighbours' signs.
    openvdb::tools::signedFloodFillWithValues(tree, static_cast<float>(options.exteriorBandM),
                                              static_cast<float>(options.interiorBandM),
                                              /*threaded=*/true, /*grainSize=*/1,
                                              /*minLevel=*/1);
    st.distanceSeconds = secondsSince(start);

    grid->setTransform(openvdb::math::Transform::createLinearTransform(options.voxelM));
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    grid->setName(options.gridName);
    grid->setSaveFloatAsHalf(false);
    return grid;
}

}  // namespace sdfdem
