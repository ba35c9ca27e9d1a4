// sdfcheck as a user runs it: grids of mesh2sdf pass, injected defects are counted exactly,
// OpenVDB's own grid is read and its error pattern shown, thin features are found where they
// are, slices are drawn, bad input is refused.
#include <sys/wait.h>

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

#include <stb_image.h>
#include <nlohmann/json.hpp>

#include "sdfgrid/grid_io.h"
#include "sdfgrid/grid_validation.h"
#include "test_meshes.h"
#include "tool_run.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;
using nlohmann::json;

using test::runTool;
using test::slurp;
using Result = test::ToolRun;

void mesh2sdf(const fs::path& mesh, const fs::path& grid, const std::string& flags,
              const fs::path& dir) {
    const Result r =
        runTool("mesh2sdf", mesh.string() + " -o " + grid.string() + " " + flags + " --quiet", dir);
    ASSERT_EQ(r.code, 0) << r.err;
}

json report(const fs::path& p) {
    return json::parse(slurp(p));
}

const Vector3d kLo(0.13, 0.21, 0.17), kHi(10.13, 6.21, 4.17);

TEST(SdfCheck, EveryGridMesh2sdfMakesOfTheTestMeshesPasses) {
    const auto dir = test::freshDirectory("check_pass");
    TriangleMesh inner = test::makeBox(Vector3d(3.13, 2.21, 1.17), Vector3d(7.13, 4.21, 3.17));
    flipOrientation(inner);
    Eigen::Affine3d pose = Eigen::Translation3d(0.3, -0.2, 0.1) *
                           Eigen::AngleAxisd(0.61, Vector3d(1, 2, 3).normalized());
    const std::vector<std::pair<std::string, TriangleMesh>> meshes = {
        {"box", test::makeBox(kLo, kHi)},
        {"rotated_box", test::transformed(test::makeBox(kLo, kHi), pose)},
        {"tetrahedron", test::makeRegularTetrahedron(Vector3d(0.11, -0.07, 0.03), 12.0)},
        {"icosphere", test::makeIcosphere(Vector3d(0.03, 0.01, -0.02), 6.0, 3)},
        {"hollow_box", test::merged(test::makeBox(kLo, kHi), inner)},
        {"box_die", test::makeBoxDie(30, 20, 10, 6, 3, 6)}};
    for (const auto& [name, mesh] : meshes) {
        const fs::path obj = dir / (name + ".obj"), vdb = dir / (name + ".vdb");
        test::writeObj(obj, mesh);
        mesh2sdf(obj, vdb, "--voxel 0.2mm --band 4vox --interior-band 3vox", dir);
        const Result r =
            runTool("sdfcheck",
                    vdb.string() + " --mesh " + obj.string() +
                        " --particle-diameter 1mm --report " + (dir / (name + ".json")).string(),
                    dir);
        EXPECT_EQ(r.code, 0) << name << "\n" << r.out << r.err;
        EXPECT_TRUE(report(dir / (name + ".json"))["passed"].get<bool>()) << name;
    }
    const fs::path bunny = std::string(SDFDEM_TEST_DATA) + "/bunny.obj";
    mesh2sdf(bunny, dir / "bunny.vdb", "--unit cm --voxel auto", dir);
    const Result r =
        runTool("sdfcheck", (dir / "bunny.vdb").string() + " --mesh " + bunny.string(), dir);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("PASS"), std::string::npos);
}

// Another tool's lattice may be shifted (world = t + ijk h): compared with the mesh moved by
// the same t, the grid is as exact as before.
TEST(SdfCheck, ComparesAGridWhoseLatticeIsShifted) {
    const auto dir = test::freshDirectory("check_shifted");
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    mesh2sdf(dir / "box.obj", dir / "box.vdb", "--voxel 0.2mm --name box", dir);
    WallGrid wall = loadWallGrid(dir / "box.vdb", "box");
    const Vector3d t(0.37e-3, -0.11e-3, 0.05e-3);
    wall.grid->transform().postTranslate(openvdb::Vec3d(t.x(), t.y(), t.z()));
    writeGridFile(dir / "shifted.vdb", {wall.grid});
    test::writeObj(dir / "moved.obj", test::makeBox(kLo + t * 1e3, kHi + t * 1e3));
    const Result r =
        runTool("sdfcheck",
                (dir / "shifted.vdb").string() + " --mesh " + (dir / "moved.obj").string(), dir);
    EXPECT_EQ(r.code, 0) << r.out;
}

// A good grid, then four injected defects (flipped signs, shifted values, a NaN, a wrong tile);
// each must be counted exactly and located.
TEST(SdfCheck, InjectedDefectsAreFoundCountedAndLocated) {
    const auto dir = test::freshDirectory("check_defects");
    const fs::path obj = dir / "box.obj";
    test::writeObj(obj, test::makeBox(kLo, kHi));
    mesh2sdf(obj, dir / "good.vdb", "--voxel 0.2mm --band 4vox --interior-band 4vox --name box",
             dir);
    WallGrid wall = loadWallGrid(dir / "good.vdb", "box");
    openvdb::FloatGrid::Ptr grid = wall.grid;
    const double h = wall.voxelM;
    auto acc = grid->getAccessor();

    // 1. Flip the sign of a 4×4×4 block of active voxels, all well away from the surface's
    //    zero (|φ| > 0.5 voxel) so every flip is a sign error: just inside the top face.
    const openvdb::Coord corner(20, 12, 18);  // z index 18..21: 0.5–1.3 voxels below z = 4.17
    std::set<openvdb::Coord> block;
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j)
            for (int k = 0; k < 4; ++k) {
                const openvdb::Coord c = corner.offsetBy(i, j, k);
                ASSERT_TRUE(acc.isValueOn(c));
                ASSERT_GT(std::abs(acc.getValue(c)), 1e-3 * h);
                acc.setValue(c, -acc.getValue(c));
                block.insert(c);
            }
    // 2. +0.3 voxel on 50 scattered voxels of the outside band, with 0.2 < φ < 3 voxels so the
    //    value keeps its sign and stays inside the band.
    std::set<openvdb::Coord> shifted;
    for (auto it = grid->cbeginValueOn(); it && shifted.size() < 50; ++it) {
        const openvdb::Coord c = it.getCoord();
        if ((c.x() * 7 + c.y() * 13 + c.z() * 29) % 97 != 0) continue;
        if (*it < 0.2 * h || *it > 3 * h || block.count(c)) continue;
        shifted.insert(c);
    }
    ASSERT_EQ(shifted.size(), 50u);
    for (const auto& c : shifted) acc.setValue(c, acc.getValue(c) + static_cast<float>(0.3 * h));
    // 3. One voxel NaN.
    openvdb::Coord nanAt;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        if (!block.count(c) && !shifted.count(c) && *it < -h) {
            nanAt = c;
            break;
        }
    }
    acc.setValue(nanAt, std::numeric_limits<float>::quiet_NaN());
    // 4. One inactive exterior tile with a wrong value.
    openvdb::Coord tileAt;
    bool tile = false;
    for (auto it = grid->tree().beginValueOff(); it; ++it) {
        if (it.isVoxelValue() || *it < 0) continue;
        tileAt = it.getCoord();
        it.setValue(0.5f * grid->background());
        tile = true;
        break;
    }
    ASSERT_TRUE(tile);
    writeGridFile(dir / "bad.vdb", {grid});

    const Result r = runTool("sdfcheck",
                             (dir / "bad.vdb").string() + " --mesh " + obj.string() + " --report " +
                                 (dir / "bad.json").string(),
                             dir);
    EXPECT_EQ(r.code, 1) << r.out << r.err;
    const json rep = report(dir / "bad.json");
    EXPECT_EQ(rep["counts"]["sign_errors"], 64);
    EXPECT_EQ(rep["counts"]["distance_errors"], 50);
    EXPECT_EQ(rep["counts"]["non_finite"], 1);
    EXPECT_EQ(rep["counts"]["bad_inactive"], 1);
    EXPECT_FALSE(rep["passed"].get<bool>());
    // Locations: every listed sign error in the block, every distance error a shifted voxel.
    auto coordOf = [](const json& j) {
        return openvdb::Coord(j["ijk"][0], j["ijk"][1], j["ijk"][2]);
    };
    std::set<openvdb::Coord> signAt, distanceAt;
    for (const auto& c : rep["checks"]) {
        if (c["name"] == "sign errors (|d| > 1e-3 voxel)")
            for (const auto& f : c["details"]["at"]) signAt.insert(coordOf(f));
        if (c["name"] == "distance error")
            for (const auto& f : c["details"]["at"]) distanceAt.insert(coordOf(f));
        if (c["name"] == "finite values") {
            ASSERT_EQ(c["details"]["at"].size(), 1u);
            EXPECT_EQ(coordOf(c["details"]["at"][0]), nanAt);
        }
        if (c["name"] == "inactive values = band clamps") {
            ASSERT_EQ(c["details"]["at"].size(), 1u);
            EXPECT_EQ(coordOf(c["details"]["at"][0]), tileAt);
        }
    }
    EXPECT_EQ(signAt, block);
    EXPECT_EQ(distanceAt, shifted);
}

TEST(SdfCheck, ReadsOpenVdbsOwnGridAndShowsItsErrorGrowingAwayFromTheSurface) {
    const auto dir = test::freshDirectory("check_openvdb");
    const fs::path bunny = std::string(SDFDEM_TEST_DATA) + "/bunny.obj";
    const std::string cmd = "vdb_tool -read " + bunny.string() +
                            " -mesh2ls voxel=0.0155699 width=3 -write " +
                            (dir / "openvdb.vdb").string() + " >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const Result r = runTool("sdfcheck",
                             (dir / "openvdb.vdb").string() + " --mesh " + bunny.string() +
                                 " --unit m --report " + (dir / "r.json").string(),
                             dir);
    EXPECT_EQ(r.code, 1) << "OpenVDB's values are not exact: the distance check fails\n" << r.out;
    EXPECT_NE(r.out.find("lacks contract metadata"), std::string::npos) << r.out;
    const json rep = report(dir / "r.json");
    EXPECT_FALSE(rep["grid"]["has_contract"].get<bool>());
    const auto& bands = rep["mesh"]["error_by_band_voxels"];
    ASSERT_GE(bands.size(), 3u);
    // OpenVDB computes exact distances at the voxels that straddle the surface and sweeps
    // outwards from them: the mean error grows with the distance from the surface.
    const double near = bands[0]["mean"], middle = bands[1]["mean"], far = bands[2]["mean"];
    EXPECT_LT(near, middle);
    EXPECT_LT(middle, far);
    EXPECT_GT(rep["mesh"]["error_voxels"]["max"].get<double>(), 0.1) << "not exact";
}

// The thin-feature finder, with the centroid of the largest region of each kind.
json thinRegion(const json& rep, const std::string& kind) {
    for (const auto& t : rep["thin_features"])
        if (t["kind"] == kind) return t;
    return nullptr;
}

TEST(SdfCheck, FindsAThinWallAndANarrowGapWhereTheyAre) {
    const auto dir = test::freshDirectory("check_thin");
    // A plate 0.1 mm (half a voxel) thick at z ∈ [2.03, 2.13] mm.
    test::writeObj(dir / "plate.obj",
                   test::makeBox(Vector3d(0.05, 0.05, 2.03), Vector3d(8.05, 6.05, 2.13)));
    mesh2sdf(dir / "plate.obj", dir / "plate.vdb", "--voxel 0.2mm --band 4vox", dir);
    Result r =
        runTool("sdfcheck",
                (dir / "plate.vdb").string() + " --report " + (dir / "plate.json").string(), dir);
    EXPECT_EQ(r.code, 1) << r.out;
    // The report names the build that checked the grid, and the grid the one that made it.
    const json plate = report(dir / "plate.json");
    EXPECT_EQ(plate["build"]["program"], "sdfcheck");
    EXPECT_EQ(plate["build"]["version"], SDFDEM_VERSION);
    EXPECT_EQ(plate["build"]["commit"], buildCommit());
    EXPECT_EQ(plate["grid"]["generator"], versionLine("mesh2sdf"));
    json wall = thinRegion(plate, "thin wall");
    ASSERT_FALSE(wall.is_null()) << r.out;
    EXPECT_NEAR(wall["centroid_m"][2].get<double>(), 2.08e-3, 0.2e-3);
    EXPECT_GT(wall["voxels"].get<int>(), 500);
    EXPECT_TRUE(thinRegion(report(dir / "plate.json"), "narrow gap").is_null());

    // Two blocks 0.6 mm apart (0.6 particle diameters of 1 mm) across x = 5.3 mm.
    test::writeObj(
        dir / "blocks.obj",
        test::merged(test::makeBox(Vector3d(0.13, 0.21, 0.17), Vector3d(5.0, 6.21, 4.17)),
                     test::makeBox(Vector3d(5.6, 0.21, 0.17), Vector3d(10.13, 6.21, 4.17))));
    mesh2sdf(dir / "blocks.obj", dir / "blocks.vdb", "--voxel 0.1mm --band 6vox --sign winding",
             dir);
    r = runTool("sdfcheck",
                (dir / "blocks.vdb").string() + " --particle-diameter 1mm --report " +
                    (dir / "blocks.json").string(),
                dir);
    EXPECT_EQ(r.code, 0) << "a narrow gap is a warning, not a failure\n" << r.out;
    const json gap = thinRegion(report(dir / "blocks.json"), "narrow gap");
    ASSERT_FALSE(gap.is_null()) << r.out;
    EXPECT_NEAR(gap["centroid_m"][0].get<double>(), 5.3e-3, 0.1e-3);
    EXPECT_NEAR(gap["min_width_m"].get<double>(), 0.6e-3, 0.1e-3);
    EXPECT_LT(gap["bbox_m"]["max"][0].get<double>() - gap["bbox_m"]["min"][0].get<double>(),
              0.3e-3);
    EXPECT_TRUE(thinRegion(report(dir / "blocks.json"), "thin wall").is_null());
    // Found whatever the band: with a band of 0.2 mm the gap's middle is outside it.
    mesh2sdf(dir / "blocks.obj", dir / "narrowband.vdb", "--voxel 0.1mm --band 2vox --sign winding",
             dir);
    r = runTool("sdfcheck",
                (dir / "narrowband.vdb").string() +
                    " --particle-diameter 1mm --band-margin 0mm --report " +
                    (dir / "narrowband.json").string(),
                dir);
    const json gap2 = thinRegion(report(dir / "narrowband.json"), "narrow gap");
    ASSERT_FALSE(gap2.is_null()) << r.out;
    EXPECT_NEAR(gap2["centroid_m"][0].get<double>(), 5.3e-3, 0.1e-3);
    EXPECT_NEAR(gap2["min_width_m"].get<double>(), 0.6e-3, 0.1e-3);
    // With 0.5 mm particles the same gap is no longer narrow.
    r = runTool("sdfcheck",
                (dir / "blocks.vdb").string() + " --particle-diameter 0.5mm --report " +
                    (dir / "blocks2.json").string(),
                dir);
    EXPECT_TRUE(thinRegion(report(dir / "blocks2.json"), "narrow gap").is_null()) << r.out;
}

TEST(SdfCheck, DrawsSlicesOfTheBunnyAndADie) {
    const auto dir = test::freshDirectory("check_slices");
    const fs::path bunny = std::string(SDFDEM_TEST_DATA) + "/bunny.obj";
    mesh2sdf(bunny, dir / "bunny.vdb", "--unit cm --voxel 0.2mm", dir);
    test::writeObj(dir / "die.obj", test::makeBoxDie(30, 20, 10, 6, 3, 6));
    mesh2sdf(dir / "die.obj", dir / "die.vdb", "--voxel 0.25mm --band 1mm --interior-band 1mm",
             dir);
    for (const auto& [grid, mesh, slice, file] :
         {std::tuple{dir / "bunny.vdb", bunny.string() + " --unit cm", "z=5mm",
                     "bunny_z5.000mm.png"},
          std::tuple{dir / "die.vdb", (dir / "die.obj").string(), "y=0", "die_y0.000mm.png"}}) {
        const Result r = runTool("sdfcheck",
                                 grid.string() + " --mesh " + mesh + " --slice " + slice +
                                     " --png-dir " + (dir / "png").string(),
                                 dir);
        ASSERT_EQ(r.code, 0) << r.out << r.err;
        int w = 0, hgt = 0, n = 0;
        unsigned char* px = stbi_load((dir / "png" / file).c_str(), &w, &hgt, &n, 3);
        ASSERT_NE(px, nullptr) << file;
        std::size_t black = 0, blue = 0, red = 0;
        for (int i = 0; i < w * hgt; ++i) {
            const unsigned char* p = px + 3 * i;
            black += p[0] < 30 && p[1] < 30 && p[2] < 30;
            blue += p[2] > 80 && p[0] < 60;  // solid
            red += p[0] > 90 && p[2] < 60;   // free space
        }
        stbi_image_free(px);
        EXPECT_GT(w, 300);
        EXPECT_GT(black, 500u) << "zero contour and text";
        EXPECT_GT(blue, 2000u) << file;
        EXPECT_GT(red, 2000u) << file;
    }
}

TEST(SdfCheck, BadInputIsRefusedWithExitTwo) {
    const auto dir = test::freshDirectory("check_bad");
    initializeOpenVdb();
    auto fog = openvdb::FloatGrid::create(0.0f);
    fog->setName("fog");
    fog->setGridClass(openvdb::GRID_FOG_VOLUME);
    fog->tree().setValue(openvdb::Coord(0), 1.0f);
    writeGridFile(dir / "fog.vdb", {fog});
    auto vectors = openvdb::Vec3SGrid::create();
    vectors->setName("velocity");
    writeGridFile(dir / "vectors.vdb", {vectors});
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    mesh2sdf(dir / "box.obj", dir / "box.vdb", "--voxel 0.2mm", dir);
    fs::copy_file(dir / "box.vdb", dir / "truncated.vdb");
    fs::resize_file(dir / "truncated.vdb", fs::file_size(dir / "box.vdb") / 2);
    const std::vector<std::pair<std::string, std::string>> cases = {
        {(dir / "missing.vdb").string(), "no such file"},
        {(dir / "fog.vdb").string(), "not a level set"},
        {(dir / "vectors.vdb").string(), "vec3s"},
        {(dir / "truncated.vdb").string(), "truncated"},
        {(dir / "box.vdb").string() + " --mesh " + (dir / "box.obj").string() + " --unit cm",
         "other units"},
        {(dir / "box.vdb").string() + " --slice w=3", "AXIS=POSITION"},
        {(dir / "box.vdb").string() + " --bogus", "bogus"},
        // Numbers that cannot be meant: refused, not taken as 2^64 − 5 or failing a check.
        {(dir / "box.vdb").string() + " --sample -5", "--sample: '-5' is not a whole number"},
        {(dir / "box.vdb").string() + " --seed -1", "--seed: '-1' is not a whole number"},
        {(dir / "box.vdb").string() + " --worst 2.5", "--worst: '2.5' is not a whole number"},
        {(dir / "box.vdb").string() + " --tolerance-eikonal -0.1",
         "--tolerance-eikonal: '-0.1' is not a finite number >= 0"},
        {(dir / "box.vdb").string() + " --tolerance-eikonal nan",
         "--tolerance-eikonal: 'nan' is not a finite number >= 0"},
        {(dir / "box.vdb").string() + " --tolerance-distance -1e-3vox",
         "--tolerance-distance -1e-3vox: must be 0 or more"},
        {(dir / "box.vdb").string() + " --band-margin -1vox",
         "--band-margin -1vox: must be 0 or more"},
    };
    for (const auto& [args, message] : cases) {
        const Result r = runTool("sdfcheck", args, dir);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.out << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    }
}

// A stop signal that comes while the checks run stops them between leaves: nothing is written
// and the exit code is 128 + the signal's. The signal is sent once the thin-feature stage has
// ended, which the comparison with the mesh still follows, whatever the machine's speed.
TEST(SdfCheck, AStopSignalDuringTheChecksStopsThemAndWritesNothing) {
    const auto dir = test::freshDirectory("check_stop");
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    mesh2sdf(dir / "box.obj", dir / "box.vdb", "--voxel 0.04mm", dir);
    for (const auto& [signal, code, name] :
         {std::tuple{SIGINT, 130, "SIGINT"}, std::tuple{SIGTERM, 143, "SIGTERM"}}) {
        const fs::path report = dir / (std::string(name) + ".json");
        const fs::path pictures = dir / name;
        fs::create_directories(pictures);
        const std::string args = (dir / "box.vdb").string() + " --mesh " +
                                 (dir / "box.obj").string() + " --report " + report.string() +
                                 " --slice z=2mm --png-dir " + pictures.string();
        const fs::path runDir = dir / (std::string(name) + "_run");  // its own stderr.txt
        fs::create_directories(runDir);
        const test::SignalledRun r = test::runToolAndSignal(
            "sdfcheck", args, runDir,
            [&] { return slurp(runDir / "stderr.txt").find("thin features") != std::string::npos; },
            signal);
        ASSERT_TRUE(r.signalSent) << name << ": sdfcheck ended first\n" << r.run.err;
        EXPECT_EQ(r.run.code, code) << name << "\n" << r.run.err;
        EXPECT_NE(r.run.err.find(std::string("sdfcheck: stopped by ") + name), std::string::npos)
            << r.run.err;
        EXPECT_FALSE(fs::exists(report)) << name;
        EXPECT_TRUE(fs::is_empty(pictures)) << name;
    }
}

// No output may destroy a file: the grid, the mesh, another output (two slices drawn into one
// file), a device or a directory. Each is refused with exit 2, the flag named, before any check
// runs, and the inputs stay as they were.
TEST(SdfCheck, OutputsThatWouldDestroyAFileAreRefused) {
    const auto dir = test::freshDirectory("check_destroy");
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    mesh2sdf(dir / "box.obj", dir / "box.vdb", "--voxel 0.5mm", dir);
    fs::create_directories(dir / "sub");
    const std::string grid = slurp(dir / "box.vdb"), mesh = slurp(dir / "box.obj");
    const std::string box = (dir / "box.vdb").string();
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"--report " + box, "--report " + box + ": is the grid"},
        {"--report " + (dir / "." / "box.vdb").string(), ": is the grid"},
        {"--mesh " + (dir / "box.obj").string() + " --report " + (dir / "box.obj").string(),
         ": is --mesh"},
        {"--report /dev/null", "exists and is a character device"},
        {"--report " + (dir / "sub").string(), "is a directory"},
        {"--report /proc/r.json", "--report /proc/r.json: cannot create a file"},
        {"--slice z=2mm --slice z=0.002 --png-dir " + (dir / "png").string(),
         "--slice z=0.002 " + (dir / "png" / "box_z2.000mm.png").string() +
             ": is the same file as --slice z=2mm"},
        {"--slice z=2mm --png-dir " + box, "--png-dir " + box + ": exists and is a file"},
        {"--slice z=2mm --png-dir " + dir.string() + " --report " +
             (dir / "box_z2.000mm.png").string(),
         "is the same file as --report"},
    };
    for (const auto& [args, message] : cases) {
        const Result r = runTool("sdfcheck", box + " " + args, dir);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
        EXPECT_EQ(r.out, "") << "a check ran: " << args;
        EXPECT_EQ(slurp(dir / "box.vdb"), grid);
        EXPECT_EQ(slurp(dir / "box.obj"), mesh);
        EXPECT_FALSE(fs::exists(dir / "png" / "box_z2.000mm.png")) << args;
        EXPECT_FALSE(fs::exists(dir / "box_z2.000mm.png")) << args;
    }
}

// A disk that fills while the outputs are written (a file size limit: every write past it
// fails as on a full disk, without root): exit 2, and neither the picture nor the report
// appears, nor a temporary file — not the picture without the report.
TEST(SdfCheck, AFullDiskExitsTwoAndWritesNoOutput) {
    const auto dir = test::freshDirectory("check_full_disk");
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    mesh2sdf(dir / "box.obj", dir / "box.vdb", "--voxel 0.5mm", dir);
    const std::string args = (dir / "box.vdb").string() + " -q --slice z=2mm --png-dir " +
                             dir.string() + " --report " + (dir / "box.json").string();
    // Exit 0 or 1 (a coarse grid may fail a tolerance): the outputs are written either way.
    const Result unlimited = runTool("sdfcheck", args, dir);
    ASSERT_LE(unlimited.code, 1) << unlimited.err;
    ASSERT_GT(fs::file_size(dir / "box_z2.000mm.png"), 4096u);
    fs::remove(dir / "box_z2.000mm.png");
    fs::remove(dir / "box.json");
    // 2 KiB: room for the error message, not for the picture.
    const Result r = test::runToolWithFileSizeLimit("sdfcheck", args, dir, 2048);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("cannot write '" + (dir / "box_z2.000mm.png").string()), std::string::npos)
        << r.err;
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    EXPECT_EQ(names, (std::set<std::string>{"box.obj", "box.vdb", "stderr.txt", "stdout.txt"}));
}

// Input that sdfcheck reads but cannot use is bad data (exit 1), as in every sdfdem program;
// input it cannot read at all is exit 2 (above).
TEST(SdfCheck, ReadableButBadInputIsExitOne) {
    const auto dir = test::freshDirectory("check_bad_data");
    initializeOpenVdb();
    auto stretched = openvdb::FloatGrid::create(0.3f);
    stretched->setName("stretched");
    stretched->setGridClass(openvdb::GRID_LEVEL_SET);
    openvdb::math::Transform::Ptr transform = openvdb::math::Transform::createLinearTransform(1e-4);
    transform->preScale(openvdb::Vec3d(1.0, 2.0, 1.0));  // voxels 0.1 × 0.2 × 0.1 mm
    stretched->setTransform(transform);
    stretched->tree().setValue(openvdb::Coord(0), 0.1f);
    writeGridFile(dir / "stretched.vdb", {stretched});
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    mesh2sdf(dir / "box.obj", dir / "box.vdb", "--voxel 0.5mm", dir);
    std::ofstream(dir / "nofaces.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    // A voxel meant in other units: 6 mm voxels for a part 10 mm across. mesh2sdf warns; the
    // grid is no picture of the part, which sdfcheck says rather than "other units".
    const Result coarse = runTool("mesh2sdf",
                                  (dir / "box.obj").string() + " -o " +
                                      (dir / "coarse.vdb").string() + " --voxel 6mm --quiet",
                                  dir);
    ASSERT_EQ(coarse.code, 0) << coarse.err;
    EXPECT_NE(coarse.err.find("warning: the voxel, 0.006 m, is larger than a quarter of the part "
                              "(0.01 m across)"),
              std::string::npos)
        << coarse.err;
    const std::vector<std::pair<std::string, std::string>> cases = {
        {(dir / "stretched.vdb").string(), "non-uniform voxels"},
        {(dir / "box.vdb").string() + " --mesh " + (dir / "nofaces.obj").string(), "no faces"},
        {(dir / "coarse.vdb").string() + " --mesh " + (dir / "box.obj").string(),
         "the grid's voxel, 0.006 m, is larger than half the part"},
    };
    for (const auto& [args, message] : cases) {
        const Result r = runTool("sdfcheck", args, dir);
        EXPECT_EQ(r.code, 1) << args << "\n" << r.out << r.err;
        EXPECT_NE(r.err.find("sdfcheck: error: "), std::string::npos) << args << "\n" << r.err;
        EXPECT_NE(r.err.find(message), std::string::npos) << args << "\n" << r.err;
    }
}

TEST(SdfCheck, VersionAndThreads) {
    const auto dir = test::freshDirectory("check_flags");
    Result r = runTool("sdfcheck", "--version", dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(test::isVersionOutput("sdfcheck", r.out)) << r.out;

    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    mesh2sdf(dir / "box.obj", dir / "box.vdb", "--voxel 0.2mm --band 4vox --interior-band 3vox",
             dir);
    const std::string grid = (dir / "box.vdb").string();
    r = runTool("sdfcheck", grid + " --threads -1", dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("sdfcheck: error: --threads -1: a thread count cannot be negative"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "") << "the check ran with a refused thread count";

    // More threads than cores: lowered to the cores with a warning, and the check passes.
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    r = runTool("sdfcheck", grid + " --threads 100000", dir);
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(
        r.err.find("sdfcheck: warning: --threads 100000 is more than the " + std::to_string(cores) +
                   " hardware threads of this machine; using " + std::to_string(cores)),
        std::string::npos)
        << r.err;
}

}  // namespace
}  // namespace sdfdem
