// Wall geometry lookups on a grid made by mesh2sdf:
//  - a lookup through a contact's cached cell (WallCell) gives bit for bit what a lookup without
//    it gives, reads the cache while the point stays in its cell, and reloads beyond;
//  - at the concave edges and corners of a box cavity φ is the exact distance (the crease
//    planes), where trilinear interpolation of the same samples (computed independently here)
//    falls short by up to 3h/8;
//  - on flat faces it is that trilinear interpolation, and nowhere, convex edges included, does
//    it fall below the true distance: no overlap that is not there.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include <cmath>

#include "sdfgrid/grid_validation.h"
#include "solver/engine/wall_shape.h"
#include "tests/solver_test_support.h"

namespace sdfdem {
namespace {

constexpr double kSide = 0.010;  // the cavity [0, 10 mm]³; its shell reaches to 2 mm outside

class WallShapeOnBox : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        // A 10 mm box cavity (voxel 0.25 mm): faces, edges and corners, where φ has creases.
        grid_ = new WallGrid(loadWallGrid(test::boxCavityGrid(10), ""));
        shape_ = new WallShape(WallShape::fromGrid(*grid_));
    }
    static void TearDownTestSuite() {
        delete shape_;
        delete grid_;
    }
    /// Trilinear interpolation of the grid's samples in double precision, written out here on
    /// OpenVDB's accessor and transform (OpenVDB's own BoxSampler interpolates in float).
    static double trilinear(const Vec3& p) {
        const openvdb::Vec3d u = grid_->grid->worldToIndex(openvdb::Vec3d(p.x(), p.y(), p.z()));
        const openvdb::Coord base(static_cast<int>(std::floor(u.x())),
                                  static_cast<int>(std::floor(u.y())),
                                  static_cast<int>(std::floor(u.z())));
        const double fx = u.x() - base.x(), fy = u.y() - base.y(), fz = u.z() - base.z();
        auto acc = grid_->grid->getConstAccessor();
        double sum = 0.0;
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b)
                for (int c = 0; c < 2; ++c)
                    sum += static_cast<double>(acc.getValue(base.offsetBy(a, b, c))) *
                           (a ? fx : 1 - fx) * (b ? fy : 1 - fy) * (c ? fz : 1 - fz);
        return sum;
    }
    static WallGrid* grid_;
    static WallShape* shape_;
};
WallGrid* WallShapeOnBox::grid_ = nullptr;
WallShape* WallShapeOnBox::shape_ = nullptr;

/// The exact distance inside the cavity: to the nearest of its six faces.
double cavityDistance(const Vec3& p) {
    return std::min({p.x(), p.y(), p.z(), kSide - p.x(), kSide - p.y(), kSide - p.z()});
}

/// Random points in the cavity within `reach` of its walls, near faces, edges and corners.
std::vector<Vec3> pointsNearTheWalls(int count, unsigned seed, double reach = 0.001,
                                     double inside = 0.0002) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> near(-inside, reach), along(0.0, kSide);
    std::vector<Vec3> points;
    for (int k = 0; k < count; ++k) {
        Vec3 p(along(rng), along(rng), along(rng));
        for (int axis = 0; axis < 3; ++axis)
            if (rng() % 2) p[axis] = rng() % 2 ? near(rng) : kSide - near(rng);
        points.push_back(p);
    }
    return points;
}

TEST_F(WallShapeOnBox, ACachedCellGivesExactlyTheGridsValuesWhereverThePointMoves) {
    const WallShape& shape = *shape_;
    const double h = shape.voxelSize();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> step(-2.5 * h, 2.5 * h);
    int compared = 0, creased = 0;
    for (const Vec3& p0 : pointsNearTheWalls(400, 1)) {
        WallCell cell;
        WallSample s0;
        ASSERT_TRUE(shape.sample(p0, cell, s0));
        ASSERT_TRUE(cell.valid);
        for (int k = 0; k < 20; ++k) {
            const Vec3 p = p0 + Vec3(step(rng), step(rng), step(rng));
            WallSample direct, cached;
            const bool a = shape.sample(p, direct), b = shape.sample(p, cell, cached);
            ASSERT_EQ(a, b);
            if (!a) continue;
            EXPECT_EQ(direct.phi, cached.phi);
            EXPECT_EQ(direct.gradient, cached.gradient);
            ++compared;
            creased += cell.planes.count > 1;
        }
    }
    EXPECT_GT(compared, 7000);
    EXPECT_GT(creased, 300);  // the crease planes were exercised, not only trilinear cells
}

TEST_F(WallShapeOnBox, TheCachedCellIsReadWhileThePointStaysInIt) {
    const WallShape& shape = *shape_;
    const double h = shape.voxelSize();
    const Vec3 p0(0.0051, 0.0051, 0.0003);  // 0.3 mm above the floor, mid-face, mid-cell
    WallCell cell;
    WallSample s0;
    ASSERT_TRUE(shape.sample(p0, cell, s0));
    ASSERT_EQ(cell.planes.count, 0);  // a flat face: trilinear
    // A cell whose corner values are all shifted by 1 mm shifts φ by exactly 1 mm (trilinear
    // weights sum to 1) wherever in the cell it is read...
    for (auto& plane : cell.v)
        for (auto& row : plane)
            for (double& v : row) v += 1e-3;
    const std::int32_t ijk[3] = {cell.ijk[0], cell.ijk[1], cell.ijk[2]};
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> within(-0.1 * h, 0.1 * h);  // p0 is 0.2 h from a side
    for (int k = 0; k < 200; ++k) {
        const Vec3 p = p0 + Vec3(within(rng), within(rng), within(rng));
        WallSample direct, cached;
        ASSERT_TRUE(shape.sample(p, direct));
        ASSERT_TRUE(shape.sample(p, cell, cached));
        EXPECT_NEAR(cached.phi - direct.phi, 1e-3, 1e-9);
        ASSERT_TRUE(cell.ijk[0] == ijk[0] && cell.ijk[1] == ijk[1] && cell.ijk[2] == ijk[2]);
    }
    // ...and one voxel away the cell is loaded anew from the grid.
    for (const Vec3& d : {Vec3(1.2 * h, 0, 0), Vec3(0, -1.2 * h, 0), Vec3(0, 0, 1.2 * h)}) {
        WallSample direct, cached;
        ASSERT_TRUE(shape.sample(p0 + d, direct));
        ASSERT_TRUE(shape.sample(p0 + d, cell, cached));
        EXPECT_EQ(direct.phi, cached.phi);
    }
}

TEST_F(WallShapeOnBox, SurelyBeyondNeverRejectsAPointSampleWouldFindWithin) {
    // The wall-contact list skips the particles surelyBeyond() rejects: a rejected point whose
    // sampled φ were below the distance would be a contact missed. Points from 0.2 mm inside
    // the walls to 3 mm from them, at distances around their φ, faces, edges and corners.
    const WallShape& shape = *shape_;
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> offset(-0.3e-3, 0.3e-3);
    int rejected = 0, kept = 0;
    for (const Vec3& p : pointsNearTheWalls(4000, 5, 0.003)) {
        WallSample s;
        ASSERT_TRUE(shape.sample(p, s));
        const double distance = s.phi + offset(rng);
        if (shape.surelyBeyond(p, distance)) {
            EXPECT_GE(s.phi, distance) << "at " << p.transpose();
            ++rejected;
        } else {
            ++kept;
        }
    }
    EXPECT_GT(rejected, 1000);  // it does reject, or it would save nothing
    EXPECT_GT(kept, 1000);
    // Outside the grid's box nothing can touch; a plane is always left to sample().
    EXPECT_TRUE(shape.surelyBeyond(Vec3(0.1, 0.1, 0.1), 1.0));
    EXPECT_FALSE(WallShape::plane(Vec3::Zero(), Vec3::UnitZ()).surelyBeyond(Vec3(0, 0, 1), 0.1));
}

TEST_F(WallShapeOnBox, OutsideTheGridNothingIsFoundAndAPlaneNeedsNoCell) {
    WallCell cell;
    WallSample s;
    EXPECT_FALSE(shape_->sample(Vec3(0.1, 0.1, 0.1), cell, s));
    EXPECT_FALSE(cell.valid);
    const WallShape plane = WallShape::plane(Vec3::Zero(), Vec3::UnitZ());
    ASSERT_TRUE(plane.sample(Vec3(0, 0, 0.001), cell, s));
    EXPECT_FALSE(cell.valid);
    EXPECT_DOUBLE_EQ(s.phi, 0.001);
}

TEST_F(WallShapeOnBox, ConcaveEdgesAndCornersGiveTheExactDistance) {
    // Points within 0.7 mm of the cavity's walls (the particles' reach), many near its 12 edges
    // and 8 corners; the cell's samples reach 3 voxels (0.75 mm) further, inside the 1.5 mm band.
    int creases = 0, checked = 0;
    double worstTrilinear = 0.0;
    for (const Vec3& p : pointsNearTheWalls(3000, 11, 0.0007, 0.0)) {
        const double exact = cavityDistance(p);
        if (exact > 0.0007) continue;  // no axis drawn near a wall
        WallSample s;
        ASSERT_TRUE(shape_->sample(p, s));
        ASSERT_NEAR(s.phi, exact, 1e-9) << "at (" << p.transpose() * 1e3 << ") mm";
        ++checked;
        const double tri = trilinear(p);
        worstTrilinear = std::max(worstTrilinear, exact - tri);
        if (exact - tri > 1e-6) ++creases;
        // The gradient is the nearest face's inward normal where one face is clearly nearest.
        const double d[6] = {p.x(), p.y(), p.z(), kSide - p.x(), kSide - p.y(), kSide - p.z()};
        const int nearest = static_cast<int>(std::min_element(d, d + 6) - d);
        double second = 1.0;
        for (int f = 0; f < 6; ++f)
            if (f != nearest) second = std::min(second, d[f]);
        if (second - d[nearest] > 1e-6) {
            Vec3 n = Vec3::Zero();
            n[nearest % 3] = nearest < 3 ? 1.0 : -1.0;
            EXPECT_NEAR((s.gradient - n).norm(), 0.0, 1e-6)
                << "at (" << p.transpose() * 1e3 << ") mm";
        }
    }
    EXPECT_GT(checked, 2500);
    // Trilinear interpolation of the same samples misses by up to 3h/8 at the creases.
    EXPECT_GT(creases, 300);
    EXPECT_GT(worstTrilinear, 0.25 * shape_->voxelSize());
}

TEST_F(WallShapeOnBox, FlatFacesAreTrilinearAndNothingFallsBelowTheTrueDistance) {
    const double h = shape_->voxelSize();
    // Mid-face, away from every edge by more than the cell's reach: OpenVDB's trilinear value.
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> mid(0.002, 0.008), height(0.0, 0.0007);
    for (int k = 0; k < 300; ++k) {
        const Vec3 p(mid(rng), mid(rng), height(rng));
        WallSample s;
        ASSERT_TRUE(shape_->sample(p, s));
        EXPECT_NEAR(s.phi, trilinear(p), 1e-15);
        EXPECT_NEAR(s.phi, p.z(), 1e-9);
    }
    // Around the shell's outside, whose edges and corners are convex: the distance to the
    // outer box [−2, 12]³ mm. Nowhere below it (no phantom overlap), and never below trilinear.
    const Vec3 lo = Vec3::Constant(-0.002), hi = Vec3::Constant(kSide + 0.002);
    std::uniform_real_distribution<double> around(-0.003, kSide + 0.003);
    int outside = 0;
    for (int k = 0; k < 6000; ++k) {
        const Vec3 p(around(rng), around(rng), around(rng));
        const Vec3 gap = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
        if (gap.squaredNorm() == 0.0 || gap.norm() > 0.001 - 3 * h) continue;
        WallSample s;
        ASSERT_TRUE(shape_->sample(p, s));
        EXPECT_GE(s.phi, gap.norm() - 1e-9) << "at (" << p.transpose() * 1e3 << ") mm";
        EXPECT_GE(s.phi, trilinear(p) - 1e-15);
        ++outside;
    }
    EXPECT_GT(outside, 300);
}

}  // namespace
}  // namespace sdfdem
