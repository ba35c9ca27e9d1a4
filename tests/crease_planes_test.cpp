// findCreasePlanes on blocks of samples of known functions: the faces of concave creases and
// corners are found, exactly, also from float-rounded samples; curved surfaces, convex edges and
// creases that do not explain the cell find nothing (the cell stays trilinear).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

#include "solver/engine/crease_planes.h"

namespace sdfdem {
namespace {

constexpr double kH = 2e-4;  // voxel, m

/// The block around the cell whose first corner is at `corner` (m): f at corner + h (a, b, c) − 2h,
/// rounded to float as a grid stores it when `asFloat`.
void fill(CellBlock& block, const std::function<double(double, double, double)>& f,
          const double (&corner)[3], bool asFloat = true) {
    for (int a = 0; a < 6; ++a)
        for (int b = 0; b < 6; ++b)
            for (int c = 0; c < 6; ++c) {
                const double v =
                    f(corner[0] + kH * (a - 2), corner[1] + kH * (b - 2), corner[2] + kH * (c - 2));
                block[a][b][c] = asFloat ? static_cast<double>(static_cast<float>(v)) : v;
            }
}

/// What float storage of the samples allows: each is off by up to 2⁻²⁴ |φ|, a plane read
/// off them and carried across the cell by a few times that (crease_planes.cpp).
double floatBound(const CellBlock& block) {
    double m = 0.0;
    for (const auto& plane : block)
        for (const auto& row : plane)
            for (double v : row) m = std::max(m, std::abs(v));
    return 0x1p-21 * m;
}

/// Largest |min of planes − f| over random points in the cell.
double worstError(const CellPlanes& planes, const std::function<double(double, double, double)>& f,
                  const double (&corner)[3]) {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0.0;
    for (int k = 0; k < 500; ++k) {
        const double x = u(rng), y = u(rng), z = u(rng);
        int which;
        const double m = planes.minimum(x, y, z, which);
        worst = std::max(
            worst, std::abs(m - f(corner[0] + kH * x, corner[1] + kH * y, corner[2] + kH * z)));
    }
    return worst;
}

TEST(CreasePlanes, AFloorMeetingAWallIsTwoExactPlanes) {
    // Free space x > 0, z > 0 near a 90° crease along y: φ = min(x, z). The cell straddles the
    // bisector at 0.5 mm from both faces, where trilinear misses most.
    auto f = [](double x, double, double z) { return std::min(x, z); };
    const double corner[3] = {4.4e-4, 1e-3, 4.6e-4};
    CellBlock block;
    fill(block, f, corner, false);
    ASSERT_EQ(findCreasePlanes(block, kH).count, 2);
    EXPECT_LT(worstError(findCreasePlanes(block, kH), f, corner), 1e-15);
    fill(block, f, corner);  // as stored in a grid
    const CellPlanes planes = findCreasePlanes(block, kH);
    ASSERT_EQ(planes.count, 2);
    EXPECT_LT(worstError(planes, f, corner), floatBound(block));
}

TEST(CreasePlanes, ACornerOfThreeFacesIsThreePlanes) {
    auto f = [](double x, double y, double z) { return std::min({x, y, z}); };
    const double corner[3] = {5e-4, 5.1e-4, 4.9e-4};
    CellBlock block;
    fill(block, f, corner, false);
    ASSERT_EQ(findCreasePlanes(block, kH).count, 3);
    EXPECT_LT(worstError(findCreasePlanes(block, kH), f, corner), 1e-15);
    fill(block, f, corner);
    const CellPlanes planes = findCreasePlanes(block, kH);
    ASSERT_EQ(planes.count, 3);
    EXPECT_LT(worstError(planes, f, corner), floatBound(block));
}

TEST(CreasePlanes, AnObliqueCreaseIsFoundAsWell) {
    // A floor z = 0 meeting a wall tilted 30° from vertical: not aligned with the voxels.
    const double s = std::sin(M_PI / 6), c = std::cos(M_PI / 6);
    auto f = [=](double x, double, double z) { return std::min(z, c * x + s * z); };
    const double corner[3] = {2.1e-4, 0.0, 5.3e-4};
    CellBlock block;
    fill(block, f, corner);
    const CellPlanes planes = findCreasePlanes(block, kH);
    ASSERT_EQ(planes.count, 2);
    EXPECT_LT(worstError(planes, f, corner), floatBound(block));
}

TEST(CreasePlanes, CurvedSurfacesAndConvexEdgesFindNothing) {
    CellBlock block;
    // Outside a sphere of radius 3 mm: no node is linear.
    auto sphere = [](double x, double y, double z) {
        return std::sqrt(x * x + y * y + z * z) - 3e-3;
    };
    const double nearSphere[3] = {3.4e-3, 1e-4, 2e-4};
    fill(block, sphere, nearSphere);
    EXPECT_EQ(findCreasePlanes(block, kH).count, 0);
    // Inside a cylindrical die of radius 5 mm (concave, but curved).
    auto cylinder = [](double x, double y, double) { return 5e-3 - std::sqrt(x * x + y * y); };
    const double nearCylinder[3] = {4.4e-3, 1e-4, 0.0};
    fill(block, cylinder, nearCylinder);
    EXPECT_EQ(findCreasePlanes(block, kH).count, 0);
    // Outside a convex edge of a solid occupying x < 0, z < 0: the distance to the edge in the
    // quadrant x, z > 0, to a face elsewhere. The faces' planes extended undercut the corners.
    auto edge = [](double x, double, double z) {
        if (x > 0 && z > 0) return std::sqrt(x * x + z * z);
        return std::max(x, z);
    };
    const double nearEdge[3] = {-1e-4, 0.0, -1e-4};  // the cell holds the edge
    fill(block, edge, nearEdge);
    EXPECT_EQ(findCreasePlanes(block, kH).count, 0);
}

TEST(CreasePlanes, AFlatFaceIsOnePlaneAndNoiseAboveRoundingIsNotLinear) {
    auto flat = [](double, double, double z) { return z; };
    const double corner[3] = {0.0, 0.0, 4e-4};
    CellBlock block;
    fill(block, flat, corner);
    const CellPlanes one = findCreasePlanes(block, kH);
    ASSERT_EQ(one.count, 1);
    EXPECT_LT(worstError(one, flat, corner), floatBound(block));
    EXPECT_TRUE(nodeIsLinear(block, 2, 2, 2, kH));
    // A 1e-9 m bump on one node (far above float rounding of 0.4 mm, 3e-11 m) breaks linearity
    // there and at its neighbours.
    block[2][2][2] += 1e-9;
    EXPECT_FALSE(nodeIsLinear(block, 2, 2, 2, kH));
    EXPECT_FALSE(nodeIsLinear(block, 2, 2, 3, kH));
    EXPECT_TRUE(nodeIsLinear(block, 3, 3, 3, kH));
}

/// Inside a funnel of `faces` planar faces sloping 45° about the z axis (the free space, a
/// convex region, is the intersection of their half-spaces): φ = min over the faces.
double funnel(int faces, double x, double y, double z) {
    double phi = 1.0;
    for (int k = 0; k < faces; ++k) {
        const double t = 2.0 * M_PI * k / faces;
        const double n[3] = {std::cos(t) * M_SQRT1_2, std::sin(t) * M_SQRT1_2, M_SQRT1_2};
        phi = std::min(phi, n[0] * x + n[1] * y + n[2] * z);
    }
    return phi;
}

TEST(CreasePlanes, AtMostFourFacesAreTakenAndTheFifthRefusesTheCell) {
    const double corner[3] = {-1e-4, -1e-4, 2e-4};  // on the funnel's axis, 0.14 mm up
    CellBlock block;
    auto four = [](double x, double y, double z) { return funnel(4, x, y, z); };
    fill(block, four, corner);
    const CellPlanes planes = findCreasePlanes(block, kH);
    ASSERT_EQ(planes.count, 4);
    EXPECT_LT(worstError(planes, four, corner), floatBound(block));
    auto five = [](double x, double y, double z) { return funnel(5, x, y, z); };
    fill(block, five, corner);
    EXPECT_EQ(findCreasePlanes(block, kH).count, 0);
}

}  // namespace
}  // namespace sdfdem
