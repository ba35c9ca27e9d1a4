// Wall geometry lookups: the per-contact voxel stencil (WallStencil) gives bit for bit what a
// lookup through the grid gives, is really what is read while the point stays within a voxel
// of where it was filled, and hands over to the grid beyond.
#include <gtest/gtest.h>

#include <random>

#include "sdfgrid/grid_validation.h"
#include "solver/wall_shape.h"
#include "tests/solver_test_support.h"

namespace sdfdem {
namespace {

class WallShapeStencil : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        // A 10 mm box cavity (voxel 0.25 mm): faces, edges and corners, where φ has creases.
        shape_ = new WallShape(WallShape::fromGrid(loadWallGrid(test::boxCavityGrid(10), "")));
    }
    static void TearDownTestSuite() { delete shape_; }
    static WallShape* shape_;
};
WallShape* WallShapeStencil::shape_ = nullptr;

/// Random points in the cavity within 1 mm of its walls, near faces, edges and corners.
std::vector<Vec3> pointsNearTheWalls(int count, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> near(-0.0002, 0.001), along(0.0, 0.01);
    std::vector<Vec3> points;
    for (int k = 0; k < count; ++k) {
        Vec3 p(along(rng), along(rng), along(rng));
        for (int axis = 0; axis < 3; ++axis)
            if (rng() % 2) p[axis] = rng() % 2 ? near(rng) : 0.01 - near(rng);
        points.push_back(p);
    }
    return points;
}

TEST_F(WallShapeStencil, GivesExactlyTheGridsValuesWhereverThePointMoves) {
    const WallShape& shape = *shape_;
    const double h = shape.voxelSize();
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> step(-2.5 * h, 2.5 * h);
    int compared = 0;
    for (const Vec3& p0 : pointsNearTheWalls(400, 1)) {
        WallStencil st;
        shape.fillStencil(p0, st);
        ASSERT_TRUE(st.valid);
        for (int k = 0; k < 20; ++k) {
            const Vec3 p = p0 + Vec3(step(rng), step(rng), step(rng));
            WallSample direct, stencil;
            const bool a = shape.sample(p, direct), b = shape.sample(p, st, stencil);
            ASSERT_EQ(a, b);
            if (!a) continue;
            EXPECT_EQ(direct.phi, stencil.phi);
            EXPECT_EQ(direct.gradient, stencil.gradient);
            ++compared;
        }
    }
    EXPECT_GT(compared, 7000);
}

TEST_F(WallShapeStencil, IsReadWithinAVoxelAndTheGridBeyond) {
    const WallShape& shape = *shape_;
    const double h = shape.voxelSize();
    const Vec3 p0(0.005, 0.005, 0.0003);  // 0.3 mm above the floor
    WallStencil st;
    shape.fillStencil(p0, st);
    ASSERT_TRUE(st.valid);
    // A stencil whose values are all shifted by 1 mm shifts φ by exactly 1 mm (trilinear
    // weights sum to 1) wherever it is read...
    for (auto& plane : st.v)
        for (auto& row : plane)
            for (float& v : row) v += 1e-3f;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> within(-0.99 * h, 0.99 * h);
    for (int k = 0; k < 200; ++k) {
        // Within one voxel of p0's cell on every axis the stencil holds all eight corners.
        const Vec3 p = p0 + Vec3(within(rng), within(rng), within(rng));
        WallSample direct, stencil;
        ASSERT_TRUE(shape.sample(p, direct));
        ASSERT_TRUE(shape.sample(p, st, stencil));
        EXPECT_NEAR(stencil.phi - direct.phi, 1e-3, 1e-9);
    }
    // ...and two voxels away it is not read at all: the grid answers.
    for (const Vec3& d : {Vec3(2.2 * h, 0, 0), Vec3(0, -2.2 * h, 0), Vec3(0, 0, 2.2 * h)}) {
        WallSample direct, stencil;
        ASSERT_TRUE(shape.sample(p0 + d, direct));
        ASSERT_TRUE(shape.sample(p0 + d, st, stencil));
        EXPECT_EQ(direct.phi, stencil.phi);
    }
}

TEST_F(WallShapeStencil, OutsideTheGridOrOnAPlaneThereIsNoStencil) {
    WallStencil st;
    shape_->fillStencil(Vec3(0.1, 0.1, 0.1), st);
    EXPECT_FALSE(st.valid);
    WallSample s;
    EXPECT_FALSE(shape_->sample(Vec3(0.1, 0.1, 0.1), st, s));
    const WallShape plane = WallShape::plane(Vec3::Zero(), Vec3::UnitZ());
    plane.fillStencil(Vec3(0, 0, 0.001), st);
    EXPECT_FALSE(st.valid);
    ASSERT_TRUE(plane.sample(Vec3(0, 0, 0.001), st, s));
    EXPECT_DOUBLE_EQ(s.phi, 0.001);
}

}  // namespace
}  // namespace sdfdem
