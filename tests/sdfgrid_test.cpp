// The grid file contract: metadata round trip, validation on load, writing that fails loudly.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iterator>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "sdfgrid/foreign_grid_probe.h"
#include "sdfgrid/grid_contract.h"
#include "sdfgrid/grid_io.h"
#include "sdfgrid/grid_validation.h"
#include "test_meshes.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;

openvdb::FloatGrid::Ptr smallLevelSet(const std::string& name, double voxel = 1e-3) {
    initializeOpenVdb();
    auto grid = openvdb::FloatGrid::create(static_cast<float>(3 * voxel));
    grid->setName(name);
    grid->setGridClass(openvdb::GRID_LEVEL_SET);
    grid->setTransform(openvdb::math::Transform::createLinearTransform(voxel));
    grid->tree().setValue(openvdb::Coord(0, 0, 0), 0.5f * static_cast<float>(voxel));
    return grid;
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const InputError& e) {
        return std::string(e.what()) + " | " + e.hint();
    }
    ADD_FAILURE() << "no error";
    return {};
}

TEST(GridContract, RoundTripsThroughAFile) {
    const auto dir = test::freshDirectory("contract");
    auto grid = smallLevelSet("die");
    GridContract c;
    c.generator = "mesh2sdf test";
    c.source = "die.stl";
    c.sourceSha256 = std::string(64, 'a');
    c.sourceUnit = "mm";
    c.scaleToM = 1e-3;
    c.signMethod = "pseudonormal";
    c.exteriorBandM = 3e-3;
    c.interiorBandM = 2e-3;
    c.triangles = 1234;
    c.meshClosed = true;
    c.inverted = true;
    writeGridContract(*grid, c);
    writeGridFile(dir / "die.vdb", {grid});
    const WallGrid wall = loadWallGrid(dir / "die.vdb", "die");
    EXPECT_TRUE(wall.hasContract);
    EXPECT_TRUE(wall.missingKeys.empty());
    EXPECT_TRUE(wall.warnings.empty());
    EXPECT_EQ(wall.contract.source, "die.stl");
    EXPECT_EQ(wall.contract.triangles, 1234);
    EXPECT_TRUE(wall.contract.inverted);
    EXPECT_DOUBLE_EQ(wall.exteriorBandM, 3e-3);
    EXPECT_DOUBLE_EQ(wall.interiorBandM, 2e-3);
    EXPECT_DOUBLE_EQ(wall.voxelM, 1e-3);
}

TEST(GridValidation, GridWithoutContractIsUsableWithAWarning) {
    const auto dir = test::freshDirectory("nocontract");
    writeGridFile(dir / "other.vdb", {smallLevelSet("other")});
    const WallGrid wall = loadWallGrid(dir / "other.vdb", "");
    EXPECT_FALSE(wall.hasContract);
    EXPECT_EQ(wall.missingKeys.size(), gridContractKeys().size());
    ASSERT_EQ(wall.warnings.size(), 1u);
    EXPECT_NE(wall.warnings[0].find("lacks contract metadata"), std::string::npos);
    EXPECT_DOUBLE_EQ(wall.exteriorBandM, static_cast<float>(3e-3));  // the background
}

TEST(GridValidation, RefusesWhatIsNotAUsableWall) {
    const auto dir = test::freshDirectory("badgrids");
    auto fog = smallLevelSet("fog");
    fog->setGridClass(openvdb::GRID_FOG_VOLUME);
    auto stretched = smallLevelSet("stretched");
    openvdb::math::Transform::Ptr xform = openvdb::math::Transform::createLinearTransform(1e-3);
    xform->preScale(openvdb::Vec3d(1.0, 1.0, 2.0));
    stretched->setTransform(xform);
    auto vectors = openvdb::Vec3SGrid::create();
    vectors->setName("velocity");
    writeGridFile(dir / "bad.vdb", {fog, stretched, vectors, smallLevelSet("thin")});
    EXPECT_NE(errorOf([&] { loadWallGrid(dir / "bad.vdb", "fog"); }).find("not a level set"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { loadWallGrid(dir / "bad.vdb", "stretched"); }).find("non-uniform"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { loadWallGrid(dir / "bad.vdb", "velocity"); }).find("vec3s"),
              std::string::npos);
    const std::string names = errorOf([&] { loadWallGrid(dir / "bad.vdb", "nope"); });
    EXPECT_NE(names.find("'thin'"), std::string::npos) << names;
    WallGridRequirements need;
    need.minExteriorBandM = 5e-3;
    need.purpose = "particles of radius 4.5 mm + skin 0.5 mm";
    const std::string band = errorOf([&] { loadWallGrid(dir / "bad.vdb", "thin", need); });
    EXPECT_NE(band.find("narrower"), std::string::npos) << band;
    EXPECT_NE(band.find("--band 5mm"), std::string::npos) << band;
}

TEST(GridIo, UnreadableFilesNameTheProblem) {
    const auto dir = test::freshDirectory("gridio_bad");
    EXPECT_NE(errorOf([&] { readGridFile(dir / "missing.vdb", ""); }).find("no such file"),
              std::string::npos);
    writeGridFile(dir / "good.vdb", {smallLevelSet("g")});
    const auto size = fs::file_size(dir / "good.vdb");
    fs::copy_file(dir / "good.vdb", dir / "truncated.vdb");
    fs::resize_file(dir / "truncated.vdb", size / 2);
    EXPECT_FALSE(errorOf([&] { readGridFile(dir / "truncated.vdb", ""); }).empty());
    std::ofstream(dir / "text.vdb") << "not a vdb file at all";
    EXPECT_NE(errorOf([&] { readGridFile(dir / "text.vdb", ""); }).find("not a readable OpenVDB"),
              std::string::npos);
}

// A grid sdfdem writes ends with the SHA-256 of its bytes. OpenVDB ignores it; our readers check
// it before OpenVDB parses the file, because OpenVDB 10.0 can spend minutes and gigabytes on a
// damaged metadata length. A file without it (another tool's grid) is read as before.
TEST(GridIo, AGridDamagedAfterItWasWrittenIsRefusedByItsChecksum) {
    const auto dir = test::freshDirectory("gridio_checksum");
    writeGridFile(dir / "good.vdb", {smallLevelSet("g")});
    std::ifstream in(dir / "good.vdb", std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    const std::string trailer = bytes.substr(bytes.size() - 80);
    ASSERT_EQ(trailer.substr(0, 15), "\nsdfdem-sha256 ");
    EXPECT_EQ(trailer.substr(15, 64), sha256Hex(bytes.substr(0, bytes.size() - 80)));
    EXPECT_EQ(trailer.back(), '\n');
    EXPECT_TRUE(readGridFile(dir / "good.vdb", "g"));

    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 0x10;
    std::ofstream(dir / "flipped.vdb", std::ios::binary) << flipped;
    const std::string e = errorOf([&] { listGrids(dir / "flipped.vdb"); });
    EXPECT_NE(e.find("flipped.vdb' is damaged"), std::string::npos) << e;

    std::ofstream(dir / "foreign.vdb", std::ios::binary) << bytes.substr(0, bytes.size() - 80);
    EXPECT_TRUE(readGridFile(dir / "foreign.vdb", "g"));
}

// A grid without the checksum is read by OpenVDB in a child process first: a damaged one that
// would have OpenVDB allocate gigabytes for minutes (fuzz/upstream/openvdb/) is refused at once,
// and the limits that decide it are the child's, not the caller's.
TEST(GridIo, AForeignGridIsTriedInAChildProcessFirst) {
    const fs::path upstream = fs::path(SDFDEM_SOURCE_DIR) / "fuzz" / "upstream" / "openvdb";
    const std::string hang = errorOf([&] { listGrids(upstream / "metadata_length_hang.vdb"); });
    EXPECT_NE(hang.find("OpenVDB cannot read it safely: the reader asked for more than"),
              std::string::npos)
        << hang;

    const auto dir = test::freshDirectory("gridio_foreign");
    writeGridFile(dir / "good.vdb", {smallLevelSet("g")});
    std::ifstream in(dir / "good.vdb", std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    std::ofstream(dir / "foreign.vdb", std::ios::binary) << bytes.substr(0, bytes.size() - 80);
    EXPECT_NO_THROW(probeForeignGrid(dir / "foreign.vdb", {}));
    const std::string slow = errorOf([&] { probeForeignGrid(dir / "foreign.vdb", {1e-9, 0}); });
    EXPECT_NE(slow.find("reading it took more than"), std::string::npos) << slow;
    std::ofstream(dir / "text.vdb") << "not a vdb file at all";
    const std::string text = errorOf([&] { probeForeignGrid(dir / "text.vdb", {}); });
    EXPECT_NE(text.find("'" + (dir / "text.vdb").string() + "' is not a readable OpenVDB file: "),
              std::string::npos)
        << text;
}

// sdfdem opens a wall's file twice (to list its grids, then to load one): a foreign grid is
// tried in a child once while it is unchanged, and again once it has changed.
TEST(GridIo, AForeignGridIsTriedOnceWhileItIsUnchanged) {
    const auto dir = test::freshDirectory("gridio_foreign_once");
    writeGridFile(dir / "good.vdb", {smallLevelSet("g")});
    std::ifstream in(dir / "good.vdb", std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    std::ofstream(dir / "foreign.vdb", std::ios::binary) << bytes.substr(0, bytes.size() - 80);
    const std::size_t before = foreignGridProbesStarted();
    EXPECT_EQ(listGrids(dir / "foreign.vdb").size(), 1u);
    EXPECT_EQ(readGridFile(dir / "foreign.vdb", "g")->getName(), "g");
    EXPECT_EQ(foreignGridProbesStarted(), before + 1);
    // Written again (a later modification time): tried again.
    fs::last_write_time(dir / "foreign.vdb",
                        fs::last_write_time(dir / "foreign.vdb") + std::chrono::seconds(2));
    EXPECT_EQ(listGrids(dir / "foreign.vdb").size(), 1u);
    EXPECT_EQ(foreignGridProbesStarted(), before + 2);
    // sdfdem's own grids have a checksum and are never tried in a child.
    EXPECT_EQ(listGrids(dir / "good.vdb").size(), 1u);
    EXPECT_EQ(foreignGridProbesStarted(), before + 2);
}

// A disk that fills while the grid is written (/dev/full under the temporary's name): a
// FileError naming the file, and the grid that was there before stays as it was. OpenVDB's own
// io::File::write reports nothing and leaves a truncated file.
TEST(GridIo, AFullDiskIsAnErrorAndKeepsThePreviousFile) {
    const auto dir = test::freshDirectory("gridio_full");
    writeGridFile(dir / "g.vdb", {smallLevelSet("g")});
    const auto size = fs::file_size(dir / "g.vdb");
    {
        AtomicFile out(dir / "g.vdb");
        fs::remove(out.tempPath());
        fs::create_symlink("/dev/full", out.tempPath());
        const std::string message = errorOf([&] { writeGrids(out, {smallLevelSet("h")}); });
        EXPECT_NE(message.find("cannot write"), std::string::npos) << message;
        EXPECT_NE(message.find("g.vdb"), std::string::npos) << message;
        EXPECT_THROW(out.commit(), FileError);
    }
    EXPECT_EQ(fs::file_size(dir / "g.vdb"), size);
    EXPECT_EQ(readGridFile(dir / "g.vdb", "")->getName(), "g");
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++files;
    EXPECT_EQ(files, 1u) << "a temporary was left";
}

}  // namespace
}  // namespace sdfdem
