#include "tools/mesh2sdf/narrow_band.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <array>
#include <limits>
#include <memory>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <openvdb/tools/SignedFloodFill.h>

#include "core/error.h"
#include "tools/mesh2sdf/pseudonormal_sign.h"
#include "tools/mesh2sdf/winding_number.h"

namespace sdfdem {

using LeafT = openvdb::FloatTree::LeafNodeType;

namespace {

constexpr int kLeafDim = 8;
constexpr int kBlockDim = 32;  // topology blocks: 4³ leaves
constexpr int kSubDim = 4;     // sub-blocks of a leaf with their own candidate lists
constexpr double kNoCap = std::numeric_limits<double>::infinity();

struct CandidateLeaf {
    openvdb::Coord origin;
    std::uint32_t triangle;  // nearest triangle of the leaf centre
    double centreDistance;
};

// A triangle gathered for a leaf, with what the per-voxel scan needs at hand.
struct LeafTriangle {
    double bound;            // a lower bound of the distance from the list's centre: sort key
    Eigen::Vector3d sphere;  // bounding sphere (centroid, max corner distance): a cheap bound
    double sphereRadius;
    Eigen::Vector3d normal;  // unit normal and plane offset: |n·p − n·a| ≤ d(p, t)
    double planeOffset;
    std::uint32_t index;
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
        : distance_(distance), mesh_(distance.mesh()), sign_(sign), options_(options),
          leafHalf_(0.5 * (kLeafDim - 1) * std::sqrt(3.0) * options.voxelM),
          subHalf_(0.5 * (kSubDim - 1) * std::sqrt(3.0) * options.voxelM) {}

    /// The leaf's values and active mask; nullptr when no voxel is in the band.
    std::unique_ptr<LeafT> build(const CandidateLeaf& leaf, std::size_t& active) {
        const double h = options_.voxelM;
        const bool candidates = options_.search == NearestSearch::LeafCandidates;
        const Eigen::Vector3d centre = worldOf(leaf.origin, 0.5 * (kLeafDim - 1));
        const double band = std::max(options_.exteriorBandM, options_.interiorBandM);
        if (candidates) gather(leaf, centre, band);

        auto node = std::make_unique<LeafT>(leaf.origin, static_cast<float>(options_.exteriorBandM));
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
            const openvdb::Coord subOrigin = leaf.origin.offsetBy(si, sj, sk);
            const Eigen::Vector3d subCentre = worldOf(subOrigin, 0.5 * (kSubDim - 1));
            if (candidates) narrow(subCentre, centre, previous, band);
            for (int i = si; i < si + kSubDim; ++i)
            for (int j = sj; j < sj + kSubDim; ++j)
            for (int k = sk; k < sk + kSubDim; ++k) {
                const openvdb::Coord ijk = leaf.origin.offsetBy(i, j, k);
                const openvdb::Index offset = LeafT::coordToOffset(ijk);
                const Eigen::Vector3d p(ijk.x() * h, ijk.y() * h, ijk.z() * h);
                MeshNearest nearest;
                if (candidates) {
                    // A capped scan that ends below the cap is exact (every break test it made
                    // compared with the true best); one that does not says "beyond the band".
                    nearest = scan(sub_, p, subCentre, previous, band);
                    if (nearest.distance >= band) {
                        double inherited = 0.0;
                        if (!sign_.needsNearest()) inherited = sign_(p, nearest);
                        else if (propagate) inherited = neighbourSign(i, j, k);
                        if (inherited != 0.0) {
                            signs_[offset] = inherited;
                            far_[offset] = band > h ? band : 0.0;
                            node->setValueOff(offset, inherited < 0 ? inside : outside);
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
                if (value < options_.exteriorBandM && value > -options_.interiorBandM) {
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
    Eigen::Vector3d worldOf(const openvdb::Coord& c, double offset) const {
        const double h = options_.voxelM;
        return Eigen::Vector3d((c.x() + offset) * h, (c.y() + offset) * h, (c.z() + offset) * h);
    }

    // Every voxel p of the leaf has |p − c| ≤ h (half-diagonal) and a nearest distance
    // d(p) ≤ d₀ + h, so its nearest triangle t has d(c, t) ≤ d(p) + |p − c| ≤ d₀ + 2h; and
    // only voxels with d(p) < band need it, whose t has d(c, t) < band + h. The list is
    // sorted by the lower bound d(c, t).
    void gather(const CandidateLeaf& leaf, const Eigen::Vector3d& centre, double band) {
        const double radius = std::min(leaf.centreDistance + 2.0 * leafHalf_, band + leafHalf_);
        const Eigen::Vector3d r = Eigen::Vector3d::Constant(radius);
        indices_.clear();
        distance_.trianglesInBox(centre - r, centre + r, indices_);
        leaf_.clear();
        for (std::uint32_t t : indices_) {
            const Eigen::Vector3d &a = mesh_.corner(t, 0), &b = mesh_.corner(t, 1),
                                  &c = mesh_.corner(t, 2);
            const double dc = std::sqrt(closestPointOnTriangle(centre, a, b, c).squaredDistance);
            if (dc > radius) continue;
            const Eigen::Vector3d g = (a + b + c) / 3.0;
            const double sr = std::sqrt(std::max({(a - g).squaredNorm(), (b - g).squaredNorm(),
                                                  (c - g).squaredNorm()}));
            Eigen::Vector3d n = (b - a).cross(c - a);
            const double length = n.norm();
            n = length > 0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
            leaf_.push_back({dc, g, sr, n, n.dot(a), t});
        }
        sortByBound(leaf_);
    }

    // The same argument one level down, for a sub-block of kSubDim³ voxels with centre s:
    // its voxels' nearest triangles satisfy d(s, t) ≤ min(d(s) + 2h_s, band + h_s). The bound of each is
    // max(d(c, t) − |s − c|, |s − g_t| − r_t) ≤ d(s, t), taken from the leaf list without an
    // exact distance; the sub-block list is sorted by it.
    void narrow(const Eigen::Vector3d& subCentre, const Eigen::Vector3d& centre,
                std::uint32_t seed, double band) {
        const double offset = (subCentre - centre).norm();
        const double limit = std::min(
            scan(leaf_, subCentre, centre, seed, kNoCap).distance + 2.0 * subHalf_,
            band + subHalf_);
        sub_.clear();
        for (const LeafTriangle& t : leaf_) {
            if (t.bound - offset > limit) break;
            const double bound =
                std::max(t.bound - offset, (subCentre - t.sphere).norm() - t.sphereRadius);
            if (bound > limit) continue;
            LeafTriangle u = t;
            u.bound = bound;
            sub_.push_back(u);
        }
        sortByBound(sub_);
    }

    static void sortByBound(std::vector<LeafTriangle>& list) {
        std::sort(list.begin(), list.end(), [](const LeafTriangle& x, const LeafTriangle& y) {
            return x.bound < y.bound || (x.bound == y.bound && x.index < y.index);
        });
    }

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

    // The nearest triangle of `list` (sorted by a lower bound of d(centre, t)). With a cap,
    // the scan stops once no triangle can be nearer than the cap; a result at or beyond the
    // cap then only says "farther than the cap". The seed gives the first upper bound.
    MeshNearest scan(const std::vector<LeafTriangle>& list, const Eigen::Vector3d& p,
                     const Eigen::Vector3d& centre, std::uint32_t seed, double cap) const {
        const TriangleClosestPoint first = closestPointOnTriangle(
            p, mesh_.corner(seed, 0), mesh_.corner(seed, 1), mesh_.corner(seed, 2));
        MeshNearest best{seed, first.point, std::sqrt(first.squaredDistance), first.feature};
        double best2 = first.squaredDistance;
        const double offset = (p - centre).norm();
        for (const LeafTriangle& t : list) {
            // d(p, t) ≥ d(centre, t) − |p − centre| ≥ bound − offset, and bounds ascend.
            if (t.bound - offset >= std::min(best.distance, cap)) break;
            if (std::abs(t.normal.dot(p) - t.planeOffset) >= best.distance) continue;
            if ((p - t.sphere).norm() - t.sphereRadius >= best.distance) continue;
            if (t.index == best.triangle) continue;
            const TriangleClosestPoint c = closestPointOnTriangle(
                p, mesh_.corner(t.index, 0), mesh_.corner(t.index, 1), mesh_.corner(t.index, 2));
            if (c.squaredDistance < best2) {
                best2 = c.squaredDistance;
                best = {t.index, c.point, std::sqrt(c.squaredDistance), c.feature};
            }
        }
        return best;
    }

    const MeshDistance& distance_;
    const TriangleMesh& mesh_;
    const SignOracle& sign_;
    const NarrowBandOptions& options_;
    const double leafHalf_, subHalf_;
    std::vector<std::uint32_t> indices_;
    std::vector<LeafTriangle> leaf_, sub_;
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

std::size_t leafBytes(std::size_t leaves) { return leaves * (sizeof(LeafT) + 96); }

std::size_t estimateNarrowBandBytes(const MeshDiagnosis& d, const NarrowBandOptions& o,
                                    bool winding) {
    const double h = o.voxelM;
    // Active voxels ≈ surface area × band thickness / h³; leaves are about a third full in a
    // band six voxels thick (OpenVDB's own level sets of the bunny: 38%), allocate for 25%.
    const double active = d.surfaceArea * (o.exteriorBandM + o.interiorBandM) / (h * h * h);
    const double leaves = active / (512.0 * 0.25) + 1.0;
    double bytes = leafBytes(static_cast<std::size_t>(leaves));
    bytes += d.vertices * (sizeof(Eigen::Vector3d) * 2.0 + 16.0);  // mesh + normals
    bytes += d.triangles * (12.0 + MeshDistance::bytesPerTriangle() + 24.0 + 72.0);
    if (winding) bytes += d.triangles * (60.0 + 2.0 * 128.0 / 8.0);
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
