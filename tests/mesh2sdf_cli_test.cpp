// mesh2sdf as a user runs it: messy meshes, bad input and exit codes, determinism, vdb_print.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "sdfgrid/grid_io.h"
#include "sdfgrid/grid_validation.h"
#include "test_meshes.h"
#include "tool_run.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3d;

using test::ToolRun;

ToolRun run(const std::string& args, const fs::path& dir) {
    return test::runTool("mesh2sdf", args, dir);
}

openvdb::FloatGrid::Ptr load(const fs::path& path) {
    return loadWallGrid(path, "").grid;
}

// Box [0, 10] × [0, 6] × [0, 4] mm placed off the voxel lattice.
const Vector3d kLo(0.13, 0.21, 0.17), kHi(10.13, 6.21, 4.17);

TEST(Mesh2SdfCli, OpenBoxGetsTheWindingSignAwayFromTheHoleAndAWarning) {
    const auto dir = test::freshDirectory("cli_open");
    TriangleMesh box = test::makeBox(kLo, kHi);
    box.triangles.erase(box.triangles.begin() + 2, box.triangles.begin() + 4);  // no z = hi face
    test::writeObj(dir / "open.obj", box);
    const ToolRun r = run((dir / "open.obj").string() + " -o " + (dir / "open.vdb").string() +
                              " --voxel 0.25mm --band 3vox",
                          dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("4 boundary edges"), std::string::npos) << r.err;
    EXPECT_NE(r.out.find("winding"), std::string::npos) << r.out;
    const auto grid = load(dir / "open.vdb");
    const double h = 0.25e-3;
    const Vector3d lo = kLo * 1e-3, hi = kHi * 1e-3;
    const TriangleMesh boxM = test::transformed(box, Eigen::Affine3d(Eigen::Scaling(1e-3)));
    std::size_t checked = 0, signErrors = 0;
    double worst = 0;
    for (auto it = grid->cbeginValueOn(); it; ++it) {
        const openvdb::Coord c = it.getCoord();
        const Vector3d p(c.x() * h, c.y() * h, c.z() * h);
        // Distance to the missing face: the rectangle z = hi.z over [lo, hi] in x and y.
        const Vector3d q(std::clamp(p.x(), lo.x(), hi.x()), std::clamp(p.y(), lo.y(), hi.y()),
                         hi.z());
        const double exact = test::bruteForceDistance(boxM, p);
        worst = std::max(worst, std::abs(std::abs(*it) - exact) / h);
        if ((p - q).norm() <= 2 * h) continue;
        ++checked;
        const double closed = test::boxSdf(p, lo, hi);
        if (std::abs(closed) > 1e-3 * h && (*it < 0) != (closed < 0)) ++signErrors;
    }
    EXPECT_GT(checked, 10000u);
    EXPECT_EQ(signErrors, 0u);
    EXPECT_LE(worst, 1e-4);
}

TEST(Mesh2SdfCli, InvertedMeshIsFlippedWithAWarningAndGivesTheSameGrid) {
    const auto dir = test::freshDirectory("cli_inverted");
    TriangleMesh box = test::makeBox(kLo, kHi);
    test::writeObj(dir / "good.obj", box);
    flipOrientation(box);
    test::writeObj(dir / "inverted.obj", box);
    const std::string flags = " --voxel 0.25mm --band 2vox --interior-band 2vox --name box";
    ASSERT_EQ(
        run((dir / "good.obj").string() + " -o " + (dir / "good.vdb").string() + flags, dir).code,
        0);
    const ToolRun r = run(
        (dir / "inverted.obj").string() + " -o " + (dir / "inverted.vdb").string() + flags, dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("negative"), std::string::npos) << r.err;
    const auto good = load(dir / "good.vdb"), inverted = load(dir / "inverted.vdb");
    EXPECT_EQ(good->activeVoxelCount(), inverted->activeVoxelCount());
    EXPECT_TRUE(good->tree().hasSameTopology(inverted->tree()));
    auto acc = inverted->getConstAccessor();
    std::size_t differ = 0;
    for (auto it = good->cbeginValueOn(); it; ++it) differ += acc.getValue(it.getCoord()) != *it;
    EXPECT_EQ(differ, 0u);
}

TEST(Mesh2SdfCli, HollowBoxHasAPositiveCavityAndANegativeShell) {
    const auto dir = test::freshDirectory("cli_hollow");
    TriangleMesh inner = test::makeBox(Vector3d(3.13, 2.21, 1.17), Vector3d(7.13, 4.21, 3.17));
    flipOrientation(inner);  // the cavity's faces point into it, away from the solid
    test::writeObj(dir / "hollow.obj", test::merged(test::makeBox(kLo, kHi), inner));
    const ToolRun r = run((dir / "hollow.obj").string() + " -o " + (dir / "hollow.vdb").string() +
                              " --voxel 0.2mm --band 2vox --interior-band 2vox",
                          dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("pseudonormal"), std::string::npos);
    const auto grid = load(dir / "hollow.vdb");
    auto acc = grid->getConstAccessor();
    const double h = 0.2e-3;
    std::size_t wrong = 0, checked = 0;
    // Every voxel of the part's box: the sign of max(box(p), −cavity(p)).
    for (int i = -5; i <= 56; ++i)
        for (int j = -5; j <= 36; ++j)
            for (int k = -5; k <= 26; ++k) {
                const Vector3d p(i * h, j * h, k * h);
                const double exact = std::max(test::boxSdf(p, kLo * 1e-3, kHi * 1e-3),
                                              -test::boxSdf(p, Vector3d(3.13, 2.21, 1.17) * 1e-3,
                                                            Vector3d(7.13, 4.21, 3.17) * 1e-3));
                if (std::abs(exact) < 1e-3 * h) continue;
                ++checked;
                wrong += (acc.getValue(openvdb::Coord(i, j, k)) < 0) != (exact < 0);
            }
    EXPECT_GT(checked, 50000u);
    EXPECT_EQ(wrong, 0u);
    EXPECT_GT(acc.getValue(openvdb::Coord(25, 16, 11)), 0.0f);  // cavity centre, inactive
}

TEST(Mesh2SdfCli, PlateThinnerThanAVoxelKeepsBothSidesPositive) {
    const auto dir = test::freshDirectory("cli_plate");
    // 0.1 mm thick plate, voxel 0.2 mm.
    test::writeObj(dir / "plate.obj",
                   test::makeBox(Vector3d(0.05, 0.05, 1.03), Vector3d(6.05, 4.05, 1.13)));
    const ToolRun r = run((dir / "plate.obj").string() + " -o " + (dir / "plate.vdb").string() +
                              " --voxel 0.2mm --band 3vox",
                          dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto grid = load(dir / "plate.vdb");
    const double h = 0.2e-3;
    std::size_t flips = 0, checked = 0;
    for (auto it = grid->cbeginValueAll(); it; ++it) {
        if (!it.isVoxelValue()) continue;
        const openvdb::Coord c = it.getCoord();
        const double z = c.z() * h;
        const double gap = std::min(std::abs(z - 1.03e-3), std::abs(z - 1.13e-3));
        const bool between = z > 1.03e-3 && z < 1.13e-3;
        if (between || gap <= h) continue;
        ++checked;
        flips += *it < 0;
    }
    EXPECT_GT(checked, 10000u);
    EXPECT_EQ(flips, 0u);
}

// Each bad input: its exit code, a message that names the problem, and no output file.
TEST(Mesh2SdfCli, BadInputGivesItsExitCodeAMessageAndNoOutput) {
    const auto dir = test::freshDirectory("cli_bad");
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    std::ofstream(dir / "empty.stl").close();
    {
        std::ofstream noise(dir / "noise.stl", std::ios::binary);
        for (int i = 0; i < 5000; ++i) noise.put(static_cast<char>((i * 7919) % 251));
    }
    std::ofstream(dir / "nan.obj") << "v 0 0 0\nv 1 0 0\nv 0 nan 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\n";
    std::ofstream(dir / "nofaces.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    // Faces, but each with collinear or repeated corners: no surface to take a distance to.
    std::ofstream(dir / "degenerate.obj")
        << "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 3 2 1\nf 1 1 4\n";
    fs::create_directories(dir / "locked");
    fs::permissions(dir / "locked", fs::perms::owner_read | fs::perms::owner_exec);
    const bool root = ::geteuid() == 0;  // root writes anywhere; use a missing directory then

    const std::string box = (dir / "box.obj").string();
    const std::string out = (dir / "out.vdb").string();
    struct Case {
        std::string args;
        int code;
        std::string message;
    };
    const std::vector<Case> cases = {
        // A file that cannot be read as a mesh is exit 2; one read but unusable is exit 1.
        {(dir / "missing.stl").string() + " -o " + out, 2, "no such file"},
        {(dir / "empty.stl").string() + " -o " + out, 2, "empty"},
        {(dir / "noise.stl").string() + " -o " + out, 2, "could not be read"},
        {(dir / "nan.obj").string() + " -o " + out, 1, "non-finite"},
        {(dir / "nofaces.obj").string() + " -o " + out, 1, "no faces"},
        {(dir / "degenerate.obj").string() + " -o " + out, 1, "has no surface: each of its"},
        {box + " -o " + out + " --voxel 0mm", 2, "--voxel"},
        {box + " -o " + out + " --voxel -1mm", 2, "positive"},
        {box + " -o " + out + " --voxel 0.5mm --band 0.2mm", 2, "narrower than one voxel"},
        {box + " -o " + out + " --voxel 0.5mm --interior-band 0.5vox", 2, "--interior-band"},
        {box + " -o " + out + " --unit furlong", 2, "unknown unit"},
        {box + " -o " + out + " --no-such-flag", 2, "no-such-flag"},
        {box + " -o " + out + " --voxel 0.02mm --max-memory 1MiB", 2, "more than the limit"},
        // A band wide against the part grows as its offset volume, not as its area: refused
        // with the estimate, not after allocating (or, past size_t, with an estimate of 0).
        {box + " -o " + out + " --voxel 0.5mm --band 1000000vox", 2, "more than the limit"},
        {box + " -o " + out + " --voxel 0.5mm --band 1e19vox", 2, "more than the limit"},
        {box + " -o " + out + " --voxel 0.5mm --band 1e19vox --max-memory 1e30G", 2,
         "more than OpenVDB's 32-bit coordinates address"},
        {box + " -o " +
             (root ? (dir / "absent" / "out.vdb").string() : (dir / "locked" / "out.vdb").string()),
         2, root ? "does not exist" : "cannot create a file in"},
    };
    for (const Case& c : cases) {
        const ToolRun r = run(c.args, dir);
        EXPECT_EQ(r.code, c.code) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_FALSE(fs::exists(dir / "out.vdb")) << c.args;
        for (const auto& entry : fs::directory_iterator(dir))
            EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos)
                << "temporary file left behind: " << entry.path();
    }
}

TEST(Mesh2SdfCli, VersionAndThreads) {
    const auto dir = test::freshDirectory("cli_flags");
    ToolRun r = run("--version", dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(test::isVersionOutput("mesh2sdf", r.out)) << r.out;

    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    const std::string box = (dir / "box.obj").string() + " --voxel 0.5mm -o ";
    r = run(box + (dir / "negative.vdb").string() + " --threads -1", dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("mesh2sdf: error: --threads -1: a thread count cannot be negative"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "negative.vdb"));

    // More threads than cores: lowered to the cores with a warning (--quiet keeps warnings).
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    r = run(box + (dir / "huge.vdb").string() + " --threads 100000 --quiet", dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(
        r.err.find("mesh2sdf: warning: --threads 100000 is more than the " + std::to_string(cores) +
                   " hardware threads of this machine; using " + std::to_string(cores)),
        std::string::npos)
        << r.err;
    EXPECT_NO_THROW(load(dir / "huge.vdb"));
}

TEST(Mesh2SdfCli, FailedRunKeepsThePreviousGood) {
    const auto dir = test::freshDirectory("cli_keep");
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    ASSERT_EQ(
        run((dir / "box.obj").string() + " -o " + (dir / "box.vdb").string() + " --voxel 0.5mm",
            dir)
            .code,
        0);
    const auto before = fs::file_size(dir / "box.vdb");
    std::ofstream(dir / "bad.obj") << "v 0 0 0\n";  // too short for assimp's OBJ reader
    EXPECT_EQ(run((dir / "bad.obj").string() + " -o " + (dir / "box.vdb").string(), dir).code, 2);
    EXPECT_EQ(fs::file_size(dir / "box.vdb"), before);
    EXPECT_NO_THROW(load(dir / "box.vdb"));
}

std::string bytes(const fs::path& p) {
    return test::slurp(p);
}

// No output may destroy a file: the input mesh (however its path is spelt, or a hard link to
// it), the other output, a device or a directory; and a destination that cannot take a file is
// found before the work. Each is refused with exit 2 and the flag named, before the mesh is
// even read, and nothing is written.
TEST(Mesh2SdfCli, OutputsThatWouldDestroyAFileAreRefusedBeforeAnyWork) {
    const auto dir = test::freshDirectory("cli_destroy");
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    fs::create_hard_link(dir / "box.obj", dir / "link.obj");
    fs::create_directories(dir / "sub");
    const std::string mesh = bytes(dir / "box.obj");
    const std::string in = (dir / "box.obj").string() + " --voxel 0.5mm";
    const std::string out = (dir / "g.vdb").string();
    struct Case {
        std::string args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {"-o " + (dir / "box.obj").string(), ": is the input mesh"},
        {"-o " + (dir / "sub" / ".." / "." / "box.obj").string(), ": is the input mesh"},
        {"-o " + (dir / "link.obj").string(), ": is the input mesh"},
        {"-o " + out + " --report " + (dir / "box.obj").string(), "--report "},
        {"-o " + out + " --report " + out, "is the same file as -o"},
        {"-o /dev/null", "-o /dev/null: exists and is a character device"},
        {"-o /dev/full", "-o /dev/full: exists and is a character device"},
        {"-o " + (dir / "sub").string(), "is a directory"},
        {"-o " + out + " --report /proc/r.json", "--report /proc/r.json: cannot create a file"},
        {"-o " + (dir / (std::string(300, 'a') + ".vdb")).string(), "more than the 255"},
    };
    for (const Case& c : cases) {
        const ToolRun r = run(in + " " + c.args, dir);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find("hint:"), std::string::npos) << r.err;
        EXPECT_EQ(r.out, "") << "the mesh was read";
        EXPECT_EQ(bytes(dir / "box.obj"), mesh) << c.args;
        EXPECT_FALSE(fs::exists(dir / "g.vdb")) << c.args;
        EXPECT_TRUE(fs::is_directory(dir / "sub"));
    }
}

// A disk that fills while the grid is written. A file size limit makes every write past it fail
// (EFBIG) as a full disk's do (ENOSPC), without root: exit 2, the previous grid stays as it
// was, and neither the report nor a temporary file is left.
TEST(Mesh2SdfCli, AFullDiskExitsTwoAndKeepsThePreviousGrid) {
    const auto dir = test::freshDirectory("cli_full_disk");
    test::writeObj(dir / "box.obj", test::makeBox(kLo, kHi));
    const std::string args = (dir / "box.obj").string() + " -o " + (dir / "box.vdb").string() +
                             " --voxel 0.25mm --quiet";
    ASSERT_EQ(run(args, dir).code, 0);
    const std::string good = bytes(dir / "box.vdb");
    ASSERT_GT(good.size(), 16384u);
    // 4 KiB: room for the error message, not for the grid.
    const ToolRun r = test::runToolWithFileSizeLimit(
        "mesh2sdf", args + " --report " + (dir / "box.json").string(), dir, 4096);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("cannot write '" + (dir / "box.vdb").string()), std::string::npos)
        << r.err;
    EXPECT_EQ(r.out.find("wrote"), std::string::npos) << r.out;
    EXPECT_EQ(bytes(dir / "box.vdb"), good);
    EXPECT_FALSE(fs::exists(dir / "box.json"));
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    EXPECT_EQ(names, (std::vector<std::string>{"box.obj", "box.vdb", "stderr.txt", "stdout.txt"}));
}

TEST(Mesh2SdfCli, OneAndTwoThreadsWriteIdenticalBytesButTheUuid) {
    const auto dir = test::freshDirectory("cli_threads");
    const std::string bunny = std::string(SDFDEM_TEST_DATA) + "/bunny.obj";
    for (int t : {1, 2}) {
        const ToolRun r =
            run(bunny + " --unit cm -o " + (dir / ("t" + std::to_string(t) + ".vdb")).string() +
                    " --voxel 0.2mm --threads " + std::to_string(t) + " --quiet",
                dir);
        ASSERT_EQ(r.code, 0) << r.err;
    }
    std::string a = bytes(dir / "t1.vdb"), b = bytes(dir / "t2.vdb");
    ASSERT_EQ(a.size(), b.size());
    ASSERT_GT(a.size(), 100000u);
    // Header: magic (8), file version (4), library version (8), grid offsets flag (1), then
    // the 36-character UUID OpenVDB draws for every file.
    const std::size_t uuid = 21;
    EXPECT_NE(a.substr(uuid, 36), b.substr(uuid, 36)) << "UUIDs are random; the offset is wrong";
    a.replace(uuid, 36, 36, '-');
    b.replace(uuid, 36, 36, '-');
    // The checksum at the end (the last 80 bytes) covers the UUID, so it differs as well.
    a.replace(a.size() - 65, 64, 64, '-');
    b.replace(b.size() - 65, 64, 64, '-');
    EXPECT_TRUE(a == b) << "grids written with 1 and 2 threads differ";
}

TEST(Mesh2SdfCli, VdbPrintReadsTheLevelSetAndTheContract) {
    const auto dir = test::freshDirectory("cli_vdbprint");
    test::writeAsciiStl(dir / "die.stl", test::makeBox(kLo, kHi));
    ASSERT_EQ(run((dir / "die.stl").string() + " -o " + (dir / "die.vdb").string() +
                      " --voxel 0.25mm --report " + (dir / "r.json").string(),
                  dir)
                  .code,
              0);
    const std::string cmd = "vdb_print -l -m " + (dir / "die.vdb").string() + " > " +
                            (dir / "print.txt").string() + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string print = bytes(dir / "print.txt");
    EXPECT_NE(print.find("class: level set"), std::string::npos) << print;
    for (const char* key :
         {"sdf_contract: 1", "sdf_generator: mesh2sdf", "sdf_source: die.stl",
          "sdf_source_unit: mm", "sdf_sign_method: pseudonormal", "sdf_exterior_band_m",
          "sdf_interior_band_m", "sdf_triangles: 12", "sdf_mesh_closed: true",
          "sdf_inverted: false", "sdf_source_sha256", "sdf_scale_to_m: 0.001"})
        EXPECT_NE(print.find(key), std::string::npos) << key << "\n" << print;
    const std::string report = bytes(dir / "r.json");
    EXPECT_NE(report.find("\"boundary_edges\": 0"), std::string::npos) << report;
    EXPECT_NE(report.find("\"active_voxels\""), std::string::npos);
}

}  // namespace
}  // namespace sdfdem
