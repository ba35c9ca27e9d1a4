#include "mesh/mesh_diagnosis.h"

#include <gtest/gtest.h>

#include "mesh/orientation_repair.h"
#include "mesh/self_intersections.h"
#include "test_meshes.h"

namespace sdfdem {
namespace {

using Eigen::Vector3d;

TEST(MeshDiagnosis, ClosedBoxIsWatertightWithItsVolume) {
    const MeshDiagnosis d = diagnoseMesh(test::makeBox(Vector3d(0, 0, 0), Vector3d(2, 3, 4)));
    EXPECT_EQ(d.triangles, 12u);
    EXPECT_EQ(d.vertices, 8u);
    EXPECT_EQ(d.edges, 18u);
    EXPECT_TRUE(d.watertight());
    EXPECT_NEAR(d.signedVolume, 24.0, 1e-12);
    EXPECT_NEAR(d.surfaceArea, 2 * (6 + 8 + 12), 1e-12);
}

TEST(MeshDiagnosis, FindsHolesNonManifoldEdgesDegenerateAndDuplicateFaces) {
    TriangleMesh box = test::makeBox(Vector3d(0, 0, 0), Vector3d(1, 1, 1));
    TriangleMesh open = box;
    open.triangles.resize(10);  // drop the last face (two triangles)
    MeshDiagnosis d = diagnoseMesh(open);
    EXPECT_EQ(d.boundaryEdges, 4u);
    EXPECT_FALSE(d.closed());
    EXPECT_EQ(d.boundarySamples.size(), 4u);

    TriangleMesh messy = box;
    messy.triangles.push_back(box.triangles[0]);  // duplicate face
    messy.vertices.emplace_back(0.5, 0.0, 0.0);   // on edge 0–1
    messy.triangles.push_back({0, 1, static_cast<std::uint32_t>(messy.vertices.size() - 1)});
    d = diagnoseMesh(messy);
    EXPECT_EQ(d.duplicateFaces, 1u);
    EXPECT_EQ(d.degenerateFaces, 1u);
    EXPECT_GE(d.nonManifoldEdges, 1u);  // edge 0–1 now has four faces
    EXPECT_FALSE(d.watertight());
}

TEST(MeshDiagnosis, InvertedMeshHasNegativeVolumeAndFlipFixesIt) {
    TriangleMesh box = test::makeBox(Vector3d(0, 0, 0), Vector3d(1, 2, 3));
    flipOrientation(box);
    EXPECT_NEAR(diagnoseMesh(box).signedVolume, -6.0, 1e-12);
    EXPECT_TRUE(diagnoseMesh(box).consistentlyOriented());
    flipOrientation(box);
    EXPECT_NEAR(diagnoseMesh(box).signedVolume, 6.0, 1e-12);
}

TEST(OrientationRepair, MakesFacesAgreeAndKeepsCavitiesInward) {
    // A hollow box: outer shell outward, inner shell (the cavity) inward; two faces flipped.
    TriangleMesh inner = test::makeBox(Vector3d(1, 1, 1), Vector3d(2, 2, 2));
    flipOrientation(inner);
    TriangleMesh hollow = test::merged(test::makeBox(Vector3d(0, 0, 0), Vector3d(3, 3, 3)), inner);
    const double volume = diagnoseMesh(hollow).signedVolume;
    EXPECT_NEAR(volume, 27.0 - 1.0, 1e-12);
    std::swap(hollow.triangles[3][1], hollow.triangles[3][2]);
    std::swap(hollow.triangles[17][1], hollow.triangles[17][2]);
    ASSERT_GT(diagnoseMesh(hollow).inconsistentEdges, 0u);
    EXPECT_EQ(repairOrientation(hollow, true), 2u);
    const MeshDiagnosis d = diagnoseMesh(hollow);
    EXPECT_TRUE(d.watertight());
    EXPECT_NEAR(d.signedVolume, volume, 1e-12);
}

// Points that no triangle uses (unreferenced vertices, or the corners of triangles left out)
// are not part of the surface CGAL orients: CGAL read past its halfedges on one before they
// were left out (found by fuzzing STEP files; fuzz_replay_mesh_step replays them). The whole
// box, one face flipped and turned inside out, still comes out bounding a volume.
TEST(OrientationRepair, PointsNoTriangleUsesAreLeftOutOfTheVolume) {
    TriangleMesh box = test::makeBox(Vector3d(0, 0, 0), Vector3d(1, 2, 3));
    flipOrientation(box);
    std::swap(box.triangles[5][1], box.triangles[5][2]);
    box.vertices.insert(box.vertices.begin(), Vector3d(9, 9, 9));  // used by no triangle
    for (auto& t : box.triangles)
        for (auto& v : t) ++v;
    EXPECT_EQ(repairOrientation(box, true), 11u);
    const MeshDiagnosis d = diagnoseMesh(box);
    EXPECT_EQ(d.inconsistentEdges, 0u);
    EXPECT_NEAR(d.signedVolume, 6.0, 1e-12);
}

// A triangle that names a vertex twice has no orientation: it is left as it is and the rest
// is oriented (CGAL's soup orienter looped forever on a soup holding one; fuzz_replay_mesh_stl
// replays the inputs that found it).
TEST(OrientationRepair, ATriangleThatNamesAVertexTwiceIsLeftAsItIs) {
    TriangleMesh box = test::makeBox(Vector3d(0, 0, 0), Vector3d(1, 2, 3));
    std::swap(box.triangles[5][1], box.triangles[5][2]);
    box.triangles.push_back({0, 4, 4});
    EXPECT_EQ(repairOrientation(box, false), 1u);
    EXPECT_EQ(box.triangles.back(), (std::array<std::uint32_t, 3>{0, 4, 4}));
    box.triangles.pop_back();
    EXPECT_EQ(diagnoseMesh(box).inconsistentEdges, 0u);
}

TEST(SelfIntersections, FindsCrossingBoxesAndNoneInOne) {
    const TriangleMesh a = test::makeBox(Vector3d(0, 0, 0), Vector3d(2, 2, 2));
    EXPECT_EQ(findSelfIntersections(a).pairs, 0u);
    const TriangleMesh both = test::merged(a, test::makeBox(Vector3d(1, 1, 1), Vector3d(3, 3, 3)));
    const SelfIntersectionReport r = findSelfIntersections(both);
    EXPECT_GT(r.pairs, 0u);
    ASSERT_FALSE(r.sampleLocations.empty());
    // Every intersecting pair lies where the boxes overlap, [1, 2]³ grown by a triangle.
    for (const auto& p : r.sampleLocations) {
        EXPECT_GE(p.minCoeff(), 0.0);
        EXPECT_LE(p.maxCoeff(), 3.0);
    }
}

}  // namespace
}  // namespace sdfdem
