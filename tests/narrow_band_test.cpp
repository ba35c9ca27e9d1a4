// The exact narrow band against analytic signed distances and an independent brute force.
#include "tools/mesh2sdf/narrow_band.h"

#include <gtest/gtest.h>

#include <functional>
#include <numeric>
#include <random>

#include <tbb/parallel_for.h>

#include "mesh/mesh_diagnosis.h"
#include "mesh/mesh_import.h"
#include "mesh/pseudonormal_sign.h"
#include "mesh/winding_number.h"
#include "test_meshes.h"

namespace sdfdem {
namespace {

using Eigen::Vector3d;
using ExactSdf = std::function<double(const Vector3d&)>;

struct Band {
    double voxel, exterior, interior;
};

openvdb::FloatGrid::Ptr buildGrid(const TriangleMesh& mesh, const Band& b, bool winding,
                                  NearestSearch search = NearestSearch::LeafCandidates) {
    openvdb::initialize();
    MeshDistance distance(mesh);
    PseudonormalSign pseudo(mesh);
    WindingNumber wn(mesh);
    NarrowBandOptions o;
    o.voxelM = b.voxel;
    o.exteriorBandM = b.exterior;
    o.interiorBandM = b.interior;
    o.search = search;
    Progress quiet;
    return buildNarrowBand(distance, winding ? nullptr : &pseudo, winding ? &wn : nullptr, o,
                           quiet);
}

Vector3d worldOf(const openvdb::Coord& c, double h) {
    return Vector3d(c.x(), c.y(), c.z()) * h;
}

struct Comparison {
    std::size_t active = 0, checked = 0, signErrors = 0, missing = 0, extra = 0, wrongInactive = 0;
    double maxErrorVoxels = 0;
};

// Every voxel of the box `region` (index space) against the exact field: active values equal
// within the error, every voxel inside the band active, every voxel outside it inactive with
// the right sign. Voxels within `skip` of something the caller excludes are passed over.
Comparison compareEverywhere(const openvdb::FloatGrid& grid, const ExactSdf& exact, const Band& b,
                             const openvdb::CoordBBox& region,
                             const std::function<bool(const Vector3d&)>& skip = {}) {
    Comparison c;
    const double h = b.voxel;
    auto acc = grid.getConstAccessor();
    for (auto it = region.begin(); it; ++it) {
        const openvdb::Coord ijk = *it;
        const Vector3d p = worldOf(ijk, h);
        if (skip && skip(p)) continue;
        const double d = exact(p);
        const bool on = acc.isValueOn(ijk);
        const double value = acc.getValue(ijk);
        const double margin = 1e-6 * h;
        if (on) {
            ++c.active;
            c.maxErrorVoxels = std::max(c.maxErrorVoxels, std::abs(value - d) / h);
            if (std::abs(d) > 1e-3 * h && (value < 0) != (d < 0)) ++c.signErrors;
            if (d >= b.exterior + margin || d <= -b.interior - margin) ++c.extra;
        } else {
            if (d < b.exterior - margin && d > -b.interior + margin) ++c.missing;
            if (std::abs(d) > 1e-3 * h && (value < 0) != (d < 0)) ++c.wrongInactive;
        }
        ++c.checked;
    }
    return c;
}

openvdb::CoordBBox regionAround(const BoundingBox& box, double margin, double h) {
    openvdb::CoordBBox r;
    for (int a = 0; a < 3; ++a) {
        r.min()[a] = static_cast<int>(std::floor((box.min[a] - margin) / h));
        r.max()[a] = static_cast<int>(std::ceil((box.max[a] + margin) / h));
    }
    return r;
}

void expectExact(const Comparison& c) {
    EXPECT_GT(c.active, 1000u);
    EXPECT_LE(c.maxErrorVoxels, 1e-4);
    EXPECT_EQ(c.signErrors, 0u);
    EXPECT_EQ(c.missing, 0u) << "voxels inside the band that are not active";
    EXPECT_EQ(c.extra, 0u) << "active voxels outside the band";
    EXPECT_EQ(c.wrongInactive, 0u) << "inactive voxels with the wrong sign";
}

TEST(NarrowBand, AxisAlignedBoxEqualsTheBoxSdf) {
    const Vector3d lo(-0.0123, -0.0071, -0.0049), hi(0.0101, 0.0077, 0.0063);
    const TriangleMesh box = test::makeBox(lo, hi);
    const Band b{0.0005, 0.0015, 0.0012};
    for (auto search : {NearestSearch::LeafCandidates, NearestSearch::SeededTree}) {
        auto grid = buildGrid(box, b, false, search);
        const auto c = compareEverywhere(
            *grid, [&](const Vector3d& p) { return test::boxSdf(p, lo, hi); }, b,
            regionAround(boundingBox(box), 0.01, b.voxel));
        expectExact(c);
    }
}

TEST(NarrowBand, RotatedBoxEqualsTheBoxSdfInItsFrame) {
    const Vector3d lo(-0.011, -0.006, -0.004), hi(0.009, 0.007, 0.005);
    Eigen::Affine3d pose = Eigen::Translation3d(0.0013, -0.0021, 0.0007) *
                           Eigen::AngleAxisd(0.61, Vector3d(1, 2, 3).normalized());
    const TriangleMesh box = test::transformed(test::makeBox(lo, hi), pose);
    const Band b{0.0004, 0.0012, 0.0012};
    auto grid = buildGrid(box, b, false);
    const Eigen::Affine3d inverse = pose.inverse();
    const auto c = compareEverywhere(
        *grid, [&](const Vector3d& p) { return test::boxSdf(inverse * p, lo, hi); }, b,
        regionAround(boundingBox(box), 0.003, b.voxel));
    expectExact(c);
}

// Exact distance to a regular tetrahedron in closed form: inside, the nearest face plane
// (the solid is convex); outside, the distance to the convex hull of the corners, found by
// the subset enumeration of Johnson's distance algorithm (project p on the affine hull of
// every subset of corners; the nearest projection with non-negative barycentric weights).
double tetrahedronSdf(const Vector3d& p, const std::array<Vector3d, 4>& v) {
    const Vector3d centroid = (v[0] + v[1] + v[2] + v[3]) / 4.0;
    double inside = -std::numeric_limits<double>::infinity();
    bool isInside = true;
    const int faces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    for (const auto& f : faces) {
        Vector3d n = (v[f[1]] - v[f[0]]).cross(v[f[2]] - v[f[0]]).normalized();
        if (n.dot(v[f[0]] - centroid) < 0) n = -n;
        const double s = n.dot(p - v[f[0]]);
        inside = std::max(inside, s);
        if (s > 0) isInside = false;
    }
    if (isInside) return inside;
    double best = std::numeric_limits<double>::infinity();
    for (int mask = 1; mask < 16; ++mask) {
        std::vector<Vector3d> s;
        for (int i = 0; i < 4; ++i)
            if (mask & (1 << i)) s.push_back(v[i]);
        if (s.size() == 4) continue;
        // p ≈ s0 + Σ λ_i (s_i − s0): least squares in the subset's affine hull.
        const int k = static_cast<int>(s.size()) - 1;
        Eigen::VectorXd lambda = Eigen::VectorXd::Zero(k);
        if (k > 0) {
            Eigen::MatrixXd e(3, k);
            for (int i = 0; i < k; ++i) e.col(i) = s[i + 1] - s[0];
            lambda = (e.transpose() * e).ldlt().solve(e.transpose() * (p - s[0]));
        }
        const double w0 = 1.0 - lambda.sum();
        if (w0 < 0 || (lambda.array() < 0).any()) continue;
        Vector3d q = s[0];
        for (int i = 0; i < k; ++i) q += lambda[i] * (s[i + 1] - s[0]);
        best = std::min(best, (p - q).norm());
    }
    return best;
}

TEST(NarrowBand, RegularTetrahedronMatchesItsClosedFormDistance) {
    const TriangleMesh tet = test::makeRegularTetrahedron(Vector3d(0.0011, -0.0007, 0.0003), 0.02);
    const std::array<Vector3d, 4> v = {tet.vertices[0], tet.vertices[1], tet.vertices[2],
                                       tet.vertices[3]};
    const Band b{0.0004, 0.0012, 0.0012};
    auto grid = buildGrid(tet, b, false);
    const auto c = compareEverywhere(
        *grid, [&](const Vector3d& p) { return tetrahedronSdf(p, v); }, b,
        regionAround(boundingBox(tet), 0.003, b.voxel));
    expectExact(c);
}

TEST(NarrowBand, IcosphereMatchesIndependentBruteForce) {
    const TriangleMesh sphere = test::makeIcosphere(Vector3d(0.0003, 0.0001, -0.0002), 0.01, 3);
    const Band b{0.0005, 0.0015, 0.0015};
    for (bool winding : {false, true}) {
        auto grid = buildGrid(sphere, b, winding);
        const auto c = compareEverywhere(
            *grid,
            [&](const Vector3d& p) {
                const double d = test::bruteForceDistance(sphere, p);
                return test::rayParityInside(sphere, p) ? -d : d;
            },
            b, regionAround(boundingBox(sphere), 0.0025, b.voxel));
        expectExact(c);
    }
}

// The Stanford bunny (closed, 69,630 triangles) at voxel = extent / 200, band 3 voxels: a
// seeded sample of 20,000 active voxels against brute force over every triangle.
TEST(NarrowBand, BunnySampleEqualsBruteForceReference) {
    MeshImportOptions io;
    io.unit = "cm";
    const ImportedMesh bunny = importMesh(std::string(SDFDEM_TEST_DATA) + "/bunny.obj", io);
    ASSERT_EQ(bunny.mesh.triangles.size(), 69630u);
    const MeshDiagnosis d = diagnoseMesh(bunny.mesh);
    ASSERT_TRUE(d.watertight());
    const double h = d.bbox.extent().maxCoeff() / 200.0;
    const Band b{h, 3 * h, 3 * h};
    auto grid = buildGrid(bunny.mesh, b, false);

    std::vector<openvdb::Coord> active;
    for (auto it = grid->cbeginValueOn(); it; ++it) active.push_back(it.getCoord());
    ASSERT_GT(active.size(), 100000u);
    std::mt19937_64 rng(20261212);
    std::shuffle(active.begin(), active.end(), rng);
    active.resize(20000);

    std::vector<double> error(active.size());
    std::vector<int> signError(active.size());
    auto acc = grid->getConstAccessor();
    std::vector<float> values(active.size());
    for (std::size_t i = 0; i < active.size(); ++i) values[i] = acc.getValue(active[i]);
    tbb::parallel_for(std::size_t(0), active.size(), [&](std::size_t i) {
        const Vector3d p = worldOf(active[i], h);
        const double dist = test::bruteForceDistance(bunny.mesh, p);
        const double exact = test::rayParityInside(bunny.mesh, p) ? -dist : dist;
        error[i] = std::abs(values[i] - exact) / h;
        signError[i] = std::abs(exact) > 1e-3 * h && (values[i] < 0) != (exact < 0);
    });
    EXPECT_LE(*std::max_element(error.begin(), error.end()), 1e-4);
    EXPECT_EQ(std::accumulate(signError.begin(), signError.end(), 0), 0);
}

}  // namespace
}  // namespace sdfdem
