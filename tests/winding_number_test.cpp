#include "mesh/winding_number.h"

#include <gtest/gtest.h>

#include <random>

#include "mesh/mesh_import.h"
#include "test_meshes.h"

namespace sdfdem {
namespace {

using Eigen::Vector3d;

TEST(WindingNumber, IsOneInsideAndZeroOutsideAClosedMesh) {
    const TriangleMesh box = test::makeBox(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
    const WindingNumber w(box);
    EXPECT_NEAR(w(Vector3d(0.5, 0.5, 0.5)), 1.0, 1e-12);
    EXPECT_NEAR(w(Vector3d(0.1, 0.9, 0.2)), 1.0, 1e-12);
    EXPECT_NEAR(w(Vector3d(1.5, 0.5, 0.5)), 0.0, 1e-12);
    EXPECT_NEAR(w(Vector3d(-3, 7, 2)), 0.0, 1e-12);
}

TEST(WindingNumber, OpenBoxGivesHalfAtTheHoleAndTheRightSideAwayFromIt) {
    TriangleMesh open = test::makeBox(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
    open.triangles.resize(10);  // no face at x = 1
    const WindingNumber w(open);
    // At the centre of the missing face the closed box would give w = 1/2 (a point on a flat
    // face), and the missing face, seen edge-on from its own plane, subtends no solid angle.
    EXPECT_NEAR(w(Vector3d(1.0, 0.5, 0.5)), 0.5, 1e-9);
    EXPECT_GT(w(Vector3d(0.5, 0.5, 0.5)), 0.5);
    EXPECT_LT(w(Vector3d(1.5, 0.5, 0.5)), 0.5);
}

TEST(WindingNumber, HierarchyAgreesWithTheExactSumOnTheBunny) {
    MeshImportOptions o;
    o.unit = "cm";
    const ImportedMesh bunny = importMesh(std::string(SDFDEM_TEST_DATA) + "/bunny.obj", o);
    const WindingNumber w(bunny.mesh);
    const BoundingBox box = boundingBox(bunny.mesh);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0;
    int inside = 0;
    for (int i = 0; i < 300; ++i) {
        const Vector3d p = box.min + Vector3d(u(rng), u(rng), u(rng)).cwiseProduct(box.extent());
        const double exact = w.exactSum(p);
        worst = std::max(worst, std::abs(w(p) - exact));
        const bool expected = test::rayParityInside(bunny.mesh, p);
        EXPECT_EQ(exact > 0.5, expected);
        EXPECT_EQ(w(p) > 0.5, expected);
        inside += expected;
    }
    EXPECT_GT(inside, 20);
    // The second-order far field leaves a remainder of about (1/β)² of a node's solid angle:
    // at β = 3 a few 1e-3 per node, some 1e-2 in all — far below the 1/2 that decides the sign.
    EXPECT_LT(worst, 0.02);
}

}  // namespace
}  // namespace sdfdem
