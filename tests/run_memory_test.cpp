// The particle counts a run's memory estimate is made of, against each insertion pattern's
// own count worked out by hand; and a wall grid's part, against OpenVDB's own measure of it.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include <openvdb/openvdb.h>
#include <openvdb/tools/LevelSetSphere.h>

#include "solver/run/run_memory.h"
#include "tests/test_meshes.h"

namespace sdfdem {
namespace {

InsertionSpec box(InsertionSpec::Pattern pattern) {
    InsertionSpec in;
    in.pattern = pattern;
    in.material = "glass";
    in.diameter.value = 1e-3;
    in.regionMin = {0.0, 0.0, 0.0};
    in.regionMax = {0.01, 0.02, 0.005};  // 1e-6 m³
    return in;
}

TEST(RunMemory, ParticleCountOfEachInsertionPattern) {
    InsertionSpec list = box(InsertionSpec::Pattern::List);
    list.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}};
    EXPECT_EQ(expectedParticleCount(list, 2500.0), 3.0);

    // Spacing 1.1 mm: floor(10/1.1) + 1 = 10, floor(20/1.1) + 1 = 19, floor(5/1.1) + 1 = 5.
    InsertionSpec lattice = box(InsertionSpec::Pattern::Lattice);
    lattice.latticeSpacing = 1.1e-3;
    EXPECT_EQ(expectedParticleCount(lattice, 2500.0), 10.0 * 19.0 * 5.0);

    InsertionSpec byCount = box(InsertionSpec::Pattern::Random);
    byCount.count = 1234;
    EXPECT_EQ(expectedParticleCount(byCount, 2500.0), 1234.0);

    // 1 g of glass in 1 mm spheres of 1.309 mg each: 763.9 spheres.
    InsertionSpec byMass = box(InsertionSpec::Pattern::Random);
    byMass.mass = 1e-3;
    EXPECT_NEAR(expectedParticleCount(byMass, 2500.0), 1e-3 / (2500.0 * M_PI / 6.0 * 1e-9), 1e-9);

    // A fifth of 1e-6 m³ in spheres of mean diameter 1 mm (uniform 0.5–1.5 mm): 381.97.
    InsertionSpec byFraction = box(InsertionSpec::Pattern::Random);
    byFraction.volumeFraction = 0.2;
    byFraction.diameter.distribution = DiameterSpec::Distribution::Uniform;
    byFraction.diameter.min = 0.5e-3;
    byFraction.diameter.max = 1.5e-3;
    EXPECT_NEAR(expectedParticleCount(byFraction, 2500.0), 0.2e-6 / (M_PI / 6.0 * 1e-9), 1e-9);
}

TEST(RunMemory, ScenarioSumsItsInsertionsAtTheBytesOfAParticle) {
    Scenario s;
    MaterialSpec glass;
    glass.name = "glass";
    glass.density = 2500.0;
    s.materials.push_back(glass);
    InsertionSpec a = box(InsertionSpec::Pattern::Random);
    a.count = 1000;
    InsertionSpec b = box(InsertionSpec::Pattern::Random);
    b.mass = 1e-3;
    s.insertions = {a, b};
    const RunMemory m = estimateRunMemory(s);
    const double expected = 1000.0 + 1e-3 / (2500.0 * M_PI / 6.0 * 1e-9);
    EXPECT_NEAR(m.particles, expected, 1e-9);
    EXPECT_NEAR(m.particleBytes, expected * kBytesPerParticle, 1e-6);
    EXPECT_EQ(m.gridBytes, 0.0);  // planes only
    EXPECT_NEAR(m.onMachine(3), 3.0 * m.bytes(), 1e-6);
}

// A grid takes in memory what OpenVDB measured of it when it wrote the file, several times the
// compressed file; the estimate counts that, once, in gridBytes.
TEST(RunMemory, AGridCountsItsSizeInMemoryNotItsCompressedFile) {
    openvdb::initialize();
    const openvdb::FloatGrid::Ptr sphere = openvdb::tools::createLevelSetSphere<openvdb::FloatGrid>(
        0.01f, openvdb::Vec3f(0.0f), 1e-4f, 3.0f);
    sphere->setName("ball");
    const std::filesystem::path file = test::freshDirectory("run_memory_grid") / "ball.vdb";
    openvdb::io::File out(file.string());
    out.write({sphere});
    out.close();
    Scenario s;
    WallSpec wall;
    wall.kind = WallSpec::Kind::Grid;
    wall.gridFile = file;
    s.walls.push_back(wall);
    const RunMemory m = estimateRunMemory(s);
    EXPECT_EQ(m.gridBytes, static_cast<double>(sphere->memUsage()));
    EXPECT_GT(m.gridBytes, 2.0 * static_cast<double>(std::filesystem::file_size(file)));
    EXPECT_EQ(m.onMachine(4), m.gridBytes);  // no particles: four ranks, one copy of the grid
}

}  // namespace
}  // namespace sdfdem
