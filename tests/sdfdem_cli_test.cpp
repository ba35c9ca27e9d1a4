// `sdfdem` as users run it: determinism across thread counts and across a checkpoint and
// restart; a run stopped by SIGINT, SIGTERM or SIGHUP exits 130, 143 or 129 with a checkpoint
// that continues it; the common flags (--version, --threads); and bad input: each a clear
// message naming the file, line and key, exit code 2, and no output directory left behind.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <thread>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <openvdb/openvdb.h>
#include <nlohmann/json.hpp>

#include "core/build_info.h"
#include "core/thread_count.h"
#include "solver/output/hdf5_file.h"
#include "solver/output/snapshot_file.h"
#include "solver/run/checkpoint.h"
#include "tests/solver_test_support.h"
#include "tests/test_meshes.h"
#include "tests/tool_run.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using test::runTool;
using test::slurp;
using test::ToolRun;

/// A granular scenario with every kind of contact: ~3000 frictional, rolling-resistant spheres
/// of a normal size distribution poured into the SDF box, with a plane wall moving on keyframes.
/// `threads` > 0 sets [simulation] threads (lowered to the machine's cores, as --threads is).
std::string granularScenario(const std::filesystem::path& grid, int threads = 0) {
    return R"([simulation]
name = "determinism"
time_step = 2e-6
end_time = 0.006
seed = 7
)" + (threads > 0 ? "threads = " + std::to_string(threads) + "\n" : std::string()) +
           R"(

[domain]
min = [-0.005, -0.005, -0.005]
max = [0.025, 0.025, 0.025]

[contact]
normal_stiffness = 1000.0

[[material]]
name = "glass"
density = 2500.0
restitution = 0.6
friction = 0.4
rolling_friction = 0.05

[[material]]
name = "steel"
density = 7800.0
restitution = 0.7
friction = 0.3

[[wall]]
name = "box"
grid = ")" +
           grid.string() + R"("
material = "steel"

[[wall]]
name = "lid"
plane = { point = [0.0, 0.0, 0.018], normal = [0.0, 0.0, -1.0] }
material = "steel"
[wall.motion]
type = "keyframes"
times = [0.0, 0.006]
positions = [[0.0, 0.0, 0.0], [0.0, 0.0, -0.004]]

[[insertion]]
material = "glass"
diameter = { distribution = "normal", mean = 1e-3, std = 5e-5, min = 0.9e-3, max = 1.1e-3 }
region = { min = [0.0005, 0.0005, 0.0005], max = [0.0195, 0.0195, 0.0175] }
count = 3000
velocity = [0.05, -0.02, -0.1]

[output]
snapshot_interval = 0.002
checkpoint_interval = 0.002
)";
}

std::filesystem::path writeFile(const std::filesystem::path& path, const std::string& text) {
    std::ofstream(path) << text;
    return path;
}

std::string finalHash(const std::filesystem::path& dir) {
    const auto j = nlohmann::json::parse(slurp(dir / "summary.json"));
    return j["final"]["state_sha256"].get<std::string>();
}

/// The step of the last complete row of a series.csv; 0 while there is none.
std::uint64_t lastSeriesStep(const fs::path& series) {
    const std::string text = slurp(series);
    const std::size_t end = text.rfind('\n');
    if (end == std::string::npos || end == 0) return 0;
    const std::size_t previous = text.rfind('\n', end - 1);
    const std::size_t begin = previous == std::string::npos ? 0 : previous + 1;
    const std::string row = text.substr(begin, end - begin);
    const std::size_t comma = row.find(',');
    if (comma == std::string::npos || !std::isdigit(static_cast<unsigned char>(row[comma + 1])))
        return 0;  // the header
    return std::stoull(row.substr(comma + 1));
}

std::uint64_t checkpointStep(const fs::path& checkpoint) {
    return static_cast<std::uint64_t>(
        Hdf5File::openReadOnly(checkpoint).readAttributeInt("/", "step"));
}

/// Runs `sdfdem run ARGS -o OUT` and sends it `signal` once its series.csv has a row past
/// `step`: the stop comes at a known point of the run, however fast the machine is.
test::SignalledRun stopRunAfterStep(const std::string& args, const fs::path& out,
                                    std::uint64_t step, int signal, const fs::path& dir) {
    return test::runToolAndSignal(
        "sdfdem", "run " + args + " -o " + out.string(), dir,
        [&] { return lastSeriesStep(out / "series.csv") >= step; }, signal);
}

// Three threads on two cores are tested on the engine (determinism_test.cpp): the program
// lowers a count above the cores, which the last of these runs checks.
TEST(SdfdemRun, SameStateForOneTwoAndTooManyThreadsAndAcrossARestart) {
    const auto dir = test::freshDirectory("sdfdem_determinism");
    const fs::path grid = test::boxCavityGrid(20);
    const auto scenario = writeFile(dir / "granular.toml", granularScenario(grid));
    std::vector<std::string> hashes;
    const int cores = hardwareThreads();
    for (int threads : {1, 2, 100000}) {
        const auto out = dir / ("t" + std::to_string(threads));
        const auto withThreads = writeFile(dir / ("granular_t" + std::to_string(threads) + ".toml"),
                                           granularScenario(grid, threads));
        const ToolRun r =
            runTool("sdfdem", "run " + withThreads.string() + " -q -o " + out.string(), dir);
        ASSERT_EQ(r.code, 0) << r.err;
        hashes.push_back(finalHash(out));
        const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
        EXPECT_EQ(j["inputs"]["threads"].get<int>(), std::min(threads, cores));
        if (threads > cores) {
            EXPECT_NE(r.err.find(fmt::format("sdfdem: warning: {}: [simulation] threads = {} is "
                                             "more than the {} hardware threads of this machine; "
                                             "using {}",
                                             withThreads.string(), threads, cores, cores)),
                      std::string::npos)
                << r.err;
        }
        EXPECT_EQ(j["final"]["particles"].get<int>(), 3000);
        EXPECT_EQ(j["final"]["inside_walls"].get<int>(), 0);
        EXPECT_GT(j["final"]["pair_contacts"].get<int>(), 100);
    }
    EXPECT_EQ(hashes[0], hashes[1]);
    EXPECT_EQ(hashes[0], hashes[2]);
    // Every row the same, the walls' loads included (summed in block order, not thread order).
    const std::string rows = slurp(dir / "t1" / "series.csv");
    EXPECT_NE(rows.find("box_fx_N,box_fy_N,box_fz_N,box_tx_Nm,box_ty_Nm,box_tz_Nm"),
              std::string::npos)
        << rows.substr(0, 300);
    EXPECT_EQ(rows, slurp(dir / "t2" / "series.csv"));
    const auto summary = nlohmann::json::parse(slurp(dir / "t1" / "summary.json"));
    EXPECT_EQ(summary["final"]["wall_loads"][0]["name"], "box");
    EXPECT_LT(summary["final"]["wall_loads"][0]["force_N"][2].get<double>(), 0.0);  // weight

    // 0 → T/2, stop; restart from its checkpoint → T: the same state as straight through.
    const auto half = dir / "half";
    ToolRun r = runTool(
        "sdfdem",
        "run " + scenario.string() + " -q --threads 2 --end-time 0.003 -o " + half.string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(finalHash(half), hashes[0]);
    r = runTool(
        "sdfdem",
        "run -q --threads 1 --restart " + (half / "checkpoint.h5").string() + " --end-time 0.006",
        dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(finalHash(half), hashes[0]);
    // The restarted run's series reads as one run: one row per 100 steps, no repeats.
    std::ifstream series(half / "series.csv");
    std::string line;
    std::getline(series, line);
    std::vector<long> steps;
    while (std::getline(series, line)) steps.push_back(std::stol(line.substr(line.find(',') + 1)));
    ASSERT_FALSE(steps.empty());
    for (std::size_t k = 1; k < steps.size(); ++k) EXPECT_EQ(steps[k] - steps[k - 1], 100);
    EXPECT_EQ(steps.back(), 3000);

    // Ctrl-C once the run has passed step 500 of a run heading far beyond the scenario's end:
    // a checkpoint at or after that step, exit 130, and a restart to the scenario's end time
    // ends in the same state as the uninterrupted run.
    const auto stopped = dir / "stopped";
    const test::SignalledRun c = stopRunAfterStep(
        scenario.string() + " -q --threads 1 --end-time 1", stopped, 500, SIGINT, dir);
    ASSERT_TRUE(c.signalSent) << c.run.code << "\n" << c.run.err;
    EXPECT_EQ(c.run.code, 130) << c.run.err;
    EXPECT_NE(c.run.err.find("stopped by SIGINT; continue with: sdfdem run --restart"),
              std::string::npos)
        << c.run.err;
    const auto interrupted = nlohmann::json::parse(slurp(stopped / "summary.json"));
    EXPECT_TRUE(interrupted["interrupted"].get<bool>());
    const std::uint64_t stoppedAt = checkpointStep(stopped / "checkpoint.h5");
    EXPECT_EQ(interrupted["final"]["step"].get<std::uint64_t>(), stoppedAt);
    EXPECT_GE(stoppedAt, 500u);
    ASSERT_LT(stoppedAt, 3000u) << "the run went past the scenario's end before it stopped";
    r = runTool(
        "sdfdem",
        "run -q --threads 2 --end-time 0.006 --restart " + (stopped / "checkpoint.h5").string(),
        dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(finalHash(stopped), hashes[0]);
}

/// A small valid scenario; `edit` replaces one line of it for the bad-input tests.
std::string dropScenario(const std::filesystem::path& grid) {
    return R"([simulation]
name = "drop"
time_step = 1e-6
end_time = 0.001

[domain]
min = [-0.01, -0.01, -0.005]
max = [0.01, 0.01, 0.02]

[contact]
normal_stiffness = 1000.0

[[material]]
name = "glass"
density = 2500.0

[[wall]]
name = "plate"
grid = ")" +
           grid.string() + R"("
material = "glass"

[[insertion]]
material = "glass"
diameter = 1e-3
region = { min = [-0.005, -0.005, 0.001], max = [0.005, 0.005, 0.005] }
count = 20
)";
}

struct BadCase {
    const char* name;
    const char* find;      ///< text of the valid scenario to replace
    const char* replace;   ///< with this
    const char* expected;  ///< regular expression the message must match
};

class SdfdemBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(SdfdemBadInput, ClearErrorExitTwoNoOutput) {
    const BadCase& c = GetParam();
    const auto dir = test::freshDirectory(std::string("sdfdem_bad_") + c.name);
    if (std::string(c.name) == "not_a_level_set") {
        // A fog volume: a valid .vdb, but not a signed distance.
        openvdb::initialize();
        auto fog = openvdb::FloatGrid::create(0.0f);
        fog->setGridClass(openvdb::GRID_FOG_VOLUME);
        fog->setName("fog");
        fog->tree().setValue(openvdb::Coord(0, 0, 0), 1.0f);
        openvdb::io::File((dir / "fog.vdb").string()).write({fog});
    }
    if (std::string(c.name) == "two_grids") {
        // The plate twice, as "top" and "bottom": which is the wall is not guessed.
        openvdb::initialize();
        openvdb::io::File plate(test::plateGrid().string());
        plate.open();
        openvdb::GridBase::Ptr top = plate.readGrid(plate.beginName().gridName());
        plate.close();
        openvdb::GridBase::Ptr bottom = top->deepCopyGrid();
        top->setName("top");
        bottom->setName("bottom");
        openvdb::io::File((dir / "two.vdb").string()).write({top, bottom});
    }
    if (std::string(c.name) == "band_too_thin") {
        // 0.3 mm of exterior band: particles of radius 0.5 mm plus the skin need 0.6 mm.
        test::writeObj(dir / "thin.obj", test::makeBox({-20, -20, -2}, {20, 20, 0}));
        const ToolRun m =
            runTool("mesh2sdf",
                    (dir / "thin.obj").string() + " -o " + (dir / "thin.vdb").string() +
                        " --unit mm --voxel 0.1mm --band 0.3mm --quiet",
                    dir);
        ASSERT_EQ(m.code, 0) << m.err;
    }
    std::string text = dropScenario(test::plateGrid());
    const std::string find = c.find;
    std::string replace = c.replace;
    if (replace.find("@DIR@") != std::string::npos)
        replace.replace(replace.find("@DIR@"), 5, dir.string());
    ASSERT_NE(text.find(find), std::string::npos) << find;
    text.replace(text.find(find), find.size(), replace);
    const auto scenario = writeFile(dir / "scenario.toml", text);
    const auto out = dir / "out";
    const ToolRun r = runTool("sdfdem", "run " + scenario.string() + " -q -o " + out.string(), dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(c.expected))) << r.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << "a failed run left " << out;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SdfdemBadInput,
    ::testing::Values(BadCase{"unknown_key", "time_step = 1e-6", "time_stp = 1e-6",
                              R"(scenario\.toml:3:.*time_stp.*did you mean 'time_step')"},
                      BadCase{"wrong_type", "end_time = 0.001", "end_time = \"soon\"",
                              R"(scenario\.toml:4:.*end_time.*expected a number)"},
                      BadCase{"missing_grid", "grid = \"", "grid = \"nowhere/",
                              R"(scenario\.toml:19:.*grid.*no such file)"},
                      BadCase{"not_a_level_set", "grid = \"", "grid = \"@DIR@/fog.vdb\" #",
                              R"(scenario\.toml:19.*fog\.vdb.*level set)"},
                      BadCase{"two_grids", "grid = \"", "grid = \"@DIR@/two.vdb\" #",
                              R"(scenario\.toml:19.*two\.vdb' holds 2 grids, 'bottom' \(float\), )"
                              R"('top' \(float\): which one is the wall)"},
                      BadCase{"band_too_thin", "grid = \"", "grid = \"@DIR@/thin.vdb\" #",
                              R"(scenario\.toml:19.*exterior band[\s\S]*mesh2sdf --band)"},
                      BadCase{"time_step_too_large", "time_step = 1e-6", "time_step = 1e-4",
                              R"(scenario\.toml:3.*time_step.*t_c/5)"},
                      BadCase{"insertion_impossible", "count = 20", "count = 20000",
                              R"(scenario\.toml:2[2-9].*insertion.*fills at least 26\.2 of)"},
                      // Refused at once, before a billion diameters are drawn.
                      BadCase{"a_billion_particles", "count = 20", "count = 1_000_000_000",
                              R"(scenario\.toml:2[2-9].*insertion.*fills at least 1\.31e\+06)"},
                      BadCase{"negative_density", "density = 2500.0", "density = -2500.0",
                              R"(scenario\.toml:15:.*density.*from 1 to 100000 kg/m³)"},
                      BadCase{"no_physical_diameter", "diameter = 1e-3", "diameter = 1e-300",
                              R"(scenario\.toml:\d+:.*diameter.*from 1e-7 m)"}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });

// The destination is checked before any work, with a plain message naming -o and the path
// (not "internal error: filesystem error", exit 3): a file where the folder should be, a folder
// that cannot be made, a name too long, and a wall's grid that a run's output would replace.
TEST(SdfdemRun, DestinationsAreCheckedBeforeAnyWork) {
    const auto dir = test::freshDirectory("sdfdem_destination");
    const auto scenario = writeFile(dir / "drop.toml", dropScenario(test::plateGrid()));
    writeFile(dir / "notes.txt", "mine");
    fs::create_directories(dir / "out");
    fs::copy_file(test::plateGrid(), dir / "out" / "series.csv");
    const auto gridInOut =
        writeFile(dir / "grid_in_out.toml", dropScenario(dir / "out" / "series.csv"));
    struct Case {
        std::string args;
        std::string message;
    };
    const std::vector<Case> cases = {
        {scenario.string() + " -o " + (dir / "notes.txt").string(),
         "-o " + (dir / "notes.txt").string() + ": exists and is a file, not a directory"},
        {scenario.string() + " -o " + (dir / "notes.txt" / "run").string(), "not a directory"},
        {scenario.string() + " -o /proc/x", "-o /proc/x: cannot create a file in '/proc'"},
        {scenario.string() + " -o " + (dir / std::string(300, 'r')).string(), "more than the 255"},
        {gridInOut.string() + " -o " + (dir / "out").string(), "is the grid of wall 'plate'"},
    };
    for (const Case& c : cases) {
        const ToolRun r = runTool("sdfdem", "run -q " + c.args, dir);
        EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << "\n" << r.err;
        EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    }
    EXPECT_EQ(slurp(dir / "notes.txt"), "mine");
    EXPECT_EQ(slurp(dir / "out" / "series.csv"), slurp(test::plateGrid()));
    std::size_t files = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir / "out")) ++files;
    EXPECT_EQ(files, 1u) << "the refused run wrote into out/";
}

// A disk that fills during a run (a file size limit: every write past it fails as a full disk's
// do, without root): an output that cannot be written is exit 2, not bad data (1) or a bug (3),
// and no half-written file stands under an output's name.
TEST(SdfdemRun, AFullDiskExitsTwoWithNoHalfWrittenFile) {
    const auto dir = test::freshDirectory("sdfdem_full_disk");
    const auto scenario = writeFile(dir / "drop.toml", dropScenario(test::plateGrid()));
    const auto out = dir / "out";
    const ToolRun r = test::runToolWithFileSizeLimit(
        "sdfdem", "run -q " + scenario.string() + " -o " + out.string(), dir, 1024);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("sdfdem: error: "), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "summary.json"));
    for (const auto& e : fs::recursive_directory_iterator(out)) {
        const std::string name = e.path().filename().string();
        EXPECT_EQ(name.find(".tmp-"), std::string::npos) << "temporary left: " << e.path();
        if (e.path().extension() == ".h5") {
            EXPECT_NO_THROW(Hdf5File::openReadOnly(e.path())) << "half-written: " << e.path();
        }
    }
}

// A cluster scheduler sends SIGTERM before it kills a job, and a closed terminal SIGHUP: both
// stop the run as Ctrl-C does, at the end of a step with a checkpoint, and exit 143 and 129.
// The restart goes on to an end it is given (SIGTERM) or, without one, to the end the stopped
// run was heading for (SIGHUP).
TEST(SdfdemRun, SigtermAndSighupStopWithACheckpointThatRestarts) {
    const auto dir = test::freshDirectory("sdfdem_stop_signals");
    const auto scenario = writeFile(dir / "drop.toml", dropScenario(test::plateGrid()));
    const double dt = 1e-6;  // the drop scenario's time_step
    struct Case {
        int signal;
        const char* name;
        int code;
        double endTime;     ///< of the run that is stopped
        bool restartToEnd;  ///< restart without --end-time
    };
    for (const Case& c :
         {Case{SIGTERM, "SIGTERM", 143, 100.0, false}, Case{SIGHUP, "SIGHUP", 129, 0.02, true}}) {
        const auto out = dir / c.name;
        const std::string args = fmt::format("{} --end-time {}", scenario.string(), c.endTime);
        const test::SignalledRun s = stopRunAfterStep(args, out, 2000, c.signal, dir);
        ASSERT_TRUE(s.signalSent) << c.name << ": " << s.run.code << "\n" << s.run.err;
        EXPECT_EQ(s.run.code, c.code) << c.name << "\n" << s.run.err;
        EXPECT_NE(s.run.err.find(std::string("stopped by ") + c.name + "; continue with"),
                  std::string::npos)
            << s.run.err;
        EXPECT_NE(s.run.out.find(std::string("stopped by ") + c.name + " after"), std::string::npos)
            << s.run.out;
        const std::uint64_t stoppedAt = checkpointStep(out / "checkpoint.h5");
        EXPECT_GE(stoppedAt, 2000u) << c.name;
        ASSERT_LT(stoppedAt, 19000u) << c.name << ": the run went on long after the signal";
        const std::uint64_t endStep = c.restartToEnd
                                          ? static_cast<std::uint64_t>(std::llround(c.endTime / dt))
                                          : stoppedAt + 500;
        const std::string endTime =
            c.restartToEnd ? "" : fmt::format(" --end-time {:.17g}", endStep * dt);
        const ToolRun r = runTool(
            "sdfdem", "run -q --restart " + (out / "checkpoint.h5").string() + endTime, dir);
        ASSERT_EQ(r.code, 0) << c.name << "\n" << r.err;
        const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
        EXPECT_FALSE(j["interrupted"].get<bool>());
        EXPECT_EQ(j["final"]["step"].get<std::uint64_t>(), endStep) << c.name;
        EXPECT_EQ(lastSeriesStep(out / "series.csv"), endStep / 100 * 100) << c.name;
    }
}

/// sha256sum's answer for a file: an implementation other than the solver's.
std::string sha256sumOf(const fs::path& file) {
    FILE* pipe = ::popen(("sha256sum '" + file.string() + "'").c_str(), "r");
    char digits[64] = {};
    const std::size_t n = pipe ? std::fread(digits, 1, sizeof digits, pipe) : 0;
    if (pipe) ::pclose(pipe);
    return std::string(digits, n);
}

// Every output names the build that made it, and summary.json the inputs' SHA-256; a
// checkpoint of another build is refused before anything is written.
TEST(SdfdemCommandLine, OutputsNameTheirBuildAndInputs) {
    const auto dir = test::freshDirectory("sdfdem_provenance");
    const fs::path grid = test::plateGrid();
    const auto scenario = writeFile(dir / "drop.toml", dropScenario(grid));
    const auto out = dir / "run";
    ToolRun r = runTool("sdfdem", "run " + scenario.string() + " -q -o " + out.string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;

    const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
    EXPECT_EQ(j["build"]["program"], "sdfdem");
    EXPECT_EQ(j["build"]["version"], SDFDEM_VERSION);
    EXPECT_EQ(j["build"]["commit"], buildCommit());
    EXPECT_EQ(j["build"]["simd"], SDFDEM_SIMD_LEVEL);
    EXPECT_EQ(j["inputs"]["scenario_sha256"], sha256sumOf(scenario));
    ASSERT_EQ(j["inputs"]["grid_files"].size(), 1u);
    EXPECT_EQ(j["inputs"]["grid_files"][0]["file"], fs::absolute(grid).string());
    EXPECT_EQ(j["inputs"]["grid_files"][0]["sha256"], sha256sumOf(grid));
    for (const fs::path& h5 :
         {out / "snapshots.h5", out / "snapshots" / "000000.h5", out / "checkpoint.h5"}) {
        const Hdf5File f = Hdf5File::openReadOnly(h5);
        EXPECT_EQ(f.readAttributeString("/", "sdfdem_commit"), buildCommit()) << h5;
        EXPECT_EQ(f.readAttributeString("/", "sdfdem_version"), SDFDEM_VERSION) << h5;
        EXPECT_EQ(f.readAttributeString("/", "sdfdem_simd"), SDFDEM_SIMD_LEVEL) << h5;
    }

    // The same checkpoint as another commit wrote it.
    Checkpoint c = readCheckpoint(out / "checkpoint.h5");
    c.build.commit = "000000000000";
    fs::create_directories(dir / "other");
    writeCheckpoint(dir / "other" / "checkpoint.h5", c);
    r = runTool("sdfdem", "run -q --restart " + (dir / "other" / "checkpoint.h5").string(), dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("was written by sdfdem " SDFDEM_VERSION " (commit 000000000000)"),
              std::string::npos)
        << r.err;
    EXPECT_NE(r.err.find("restart it with the build of commit 000000000000"), std::string::npos)
        << r.err;
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "other"), fs::directory_iterator()), 1);
}

TEST(SdfdemCommandLine, VersionAndThreads) {
    const auto dir = test::freshDirectory("sdfdem_flags");
    ToolRun r = runTool("sdfdem", "--version", dir);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(test::isVersionOutput("sdfdem", r.out)) << r.out;

    const auto scenario = writeFile(dir / "drop.toml", dropScenario(test::plateGrid()));
    r = runTool("sdfdem",
                "run " + scenario.string() + " -q --threads -1 -o " + (dir / "negative").string(),
                dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("sdfdem: error: --threads -1: a thread count cannot be negative"),
              std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(dir / "negative"));

    // More threads than cores: lowered to the cores with a warning, and the run goes on.
    const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    r = runTool("sdfdem",
                "run " + scenario.string() + " -q --threads 100000 -o " + (dir / "huge").string(),
                dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find(fmt::format("sdfdem: warning: --threads 100000 is more than the {} "
                                     "hardware threads of this machine; using {}",
                                     cores, cores)),
              std::string::npos)
        << r.err;
    const auto j = nlohmann::json::parse(slurp(dir / "huge" / "summary.json"));
    EXPECT_EQ(j["inputs"]["threads"].get<int>(), cores);
    EXPECT_EQ(j["final"]["step"].get<int>(), 1000);
}

// Started by an MPI launcher as one of several processes (mpirun -np 2, srun -n 2), each copy
// would run the whole job and write the same files: every program stops before any work,
// naming the count and the variable the launcher set. One process (-np 1) runs as usual.
TEST(SdfdemCommandLine, SeveralProcessesOfAnMpiLauncherAreRefusedBeforeAnyWork) {
    const auto dir = test::freshDirectory("sdfdem_launcher");
    const auto scenario = writeFile(dir / "drop.toml", dropScenario(test::plateGrid()));
    const auto box = test::makeBox(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1));
    test::writeObj(dir / "box.obj", box);
    struct Launch {
        const char* variable;
        const char* count;
    };
    for (const Launch& l : {Launch{"OMPI_COMM_WORLD_SIZE", "2"}, Launch{"PMI_SIZE", "3"}}) {
        SCOPED_TRACE(l.variable);
        ASSERT_EQ(::setenv(l.variable, l.count, 1), 0);
        const std::string started =
            fmt::format("started as one of {} processes by an MPI launcher ({}={})", l.count,
                        l.variable, l.count);
        const ToolRun run =
            runTool("sdfdem", "run " + scenario.string() + " -q -o " + (dir / "run").string(), dir);
        const ToolRun grid = runTool(
            "mesh2sdf", (dir / "box.obj").string() + " -o " + (dir / "box.vdb").string(), dir);
        const ToolRun check = runTool("sdfcheck", test::plateGrid().string(), dir);
        ::unsetenv(l.variable);
        for (const ToolRun* r : {&run, &grid, &check}) {
            EXPECT_EQ(r->code, 2) << r->err;
            EXPECT_NE(r->err.find(started), std::string::npos) << r->err;
            EXPECT_NE(r->err.find("start it without mpirun or srun"), std::string::npos) << r->err;
        }
        EXPECT_FALSE(fs::exists(dir / "run"));
        EXPECT_FALSE(fs::exists(dir / "box.vdb"));
    }
    ASSERT_EQ(::setenv("OMPI_COMM_WORLD_SIZE", "1", 1), 0);
    const ToolRun one =
        runTool("sdfdem", "run " + scenario.string() + " -q -o " + (dir / "one").string(), dir);
    ::unsetenv("OMPI_COMM_WORLD_SIZE");
    EXPECT_EQ(one.code, 0) << one.err;
    EXPECT_TRUE(fs::exists(dir / "one" / "summary.json"));
}

// [output] contacts = true: every snapshot holds the contact dataset, with as many pairs and
// wall contacts as the run's final statistics count, and snapshots.xdmf draws it.
TEST(SdfdemRun, ContactsTrueWritesTheContactDatasetOfEverySnapshot) {
    const auto dir = test::freshDirectory("sdfdem_contacts");
    std::string text = slurp(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
    const std::size_t output = text.find("[output]\n");
    ASSERT_NE(output, std::string::npos);
    text.insert(output + 9, "contacts = true\n");
    const auto scenario = writeFile(dir / "contacts.toml", text);
    const fs::path out = dir / "out";
    const ToolRun r = runTool("sdfdem", "run " + scenario.string() + " -q -o " + out.string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
    const Hdf5File last = Hdf5File::openReadOnly(out / "snapshots" / "000001.h5");
    EXPECT_EQ(last.datasetShape("/contacts/pairs/force"),
              (Hdf5Shape{j["final"]["pair_contacts"].get<std::uint64_t>(), 3}));
    EXPECT_EQ(last.datasetShape("/contacts/walls/force"),
              (Hdf5Shape{j["final"]["wall_contacts"].get<std::uint64_t>(), 3}));
    EXPECT_EQ(last.readStrings("/contacts/walls/wall_names"),
              (std::vector<std::string>{"floor", "left", "pusher", "front", "back"}));
    const std::string xdmf = slurp(out / "snapshots.xdmf");
    EXPECT_NE(xdmf.find("<Grid Name=\"contacts\""), std::string::npos);
    EXPECT_NE(xdmf.find("<Grid Name=\"wall_contacts\""), std::string::npos);
}

// A rerun into the same folder replaces what sdfdem wrote there, and only that: a file of the
// user's in DIR/snapshots/ stays.
TEST(SdfdemRun, ARerunKeepsTheUsersFilesInSnapshots) {
    const auto dir = test::freshDirectory("sdfdem_rerun");
    const auto drop = writeFile(dir / "drop.toml", dropScenario(test::plateGrid()));
    const fs::path out = dir / "out";
    ToolRun r = runTool("sdfdem", "run " + drop.string() + " -q -o " + out.string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    ASSERT_TRUE(fs::exists(out / "snapshots" / "000000.h5"));
    std::ofstream(out / "snapshots" / "notes.txt") << "mine\n";
    std::ofstream(out / "snapshots" / "999999.h5") << "a snapshot of an older, longer run\n";
    r = runTool("sdfdem", "run " + drop.string() + " -q -o " + out.string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(out / "snapshots" / "notes.txt"), "mine\n");
    EXPECT_FALSE(fs::exists(out / "snapshots" / "999999.h5")) << "a stale snapshot was kept";
    EXPECT_TRUE(fs::exists(out / "snapshots" / "000000.h5"));
}

// [output]'s drawing and storage keys change the files, not the physics: adaptive wall
// surfaces have fewer vertices, compressed snapshots read back the same, the state is the same,
// and summary.json says what the snapshots cost.
TEST(SdfdemRun, WallAdaptivityAndCompressionChangeTheFilesNotTheRun) {
    const auto dir = test::freshDirectory("sdfdem_storage");
    const std::string plain = dropScenario(test::plateGrid());
    const auto a =
        writeFile(dir / "plain.toml", plain + "\n[output]\nwall_surface_adaptivity = 0\n");
    const auto b = writeFile(dir / "lean.toml", plain +
                                                    "\n[output]\nwall_surface_adaptivity = 0.8\n"
                                                    "snapshot_compression = \"on\"\n");
    for (const char* name : {"plain", "lean"}) {
        const fs::path scenario = std::string(name) == "plain" ? a : b;
        const ToolRun r =
            runTool("sdfdem", "run " + scenario.string() + " -q -o " + (dir / name).string(), dir);
        ASSERT_EQ(r.code, 0) << r.err;
    }
    EXPECT_EQ(finalHash(dir / "plain"), finalHash(dir / "lean"));
    const auto vertices = [&](const char* name) {
        return Hdf5File::openReadOnly(dir / name / "walls.h5").datasetShape("/plate/vertices")[0];
    };
    EXPECT_LT(vertices("lean"), vertices("plain") / 4) << "a flat plate drawn adaptively";
    const Hdf5File p = Hdf5File::openReadOnly(dir / "plain" / "snapshots" / "000001.h5");
    const Hdf5File l = Hdf5File::openReadOnly(dir / "lean" / "snapshots" / "000001.h5");
    EXPECT_EQ(p.readDoubles("/position"), l.readDoubles("/position"));
    EXPECT_EQ(p.readUInt64s("/id"), l.readUInt64s("/id"));
    for (const char* name : {"plain", "lean"}) {
        const auto j = nlohmann::json::parse(slurp(dir / name / "summary.json"))["snapshots"];
        EXPECT_EQ(j["compression"], std::string(name) == "plain" ? "auto" : "on");
        EXPECT_EQ(j["wall_surface_adaptivity"], std::string(name) == "plain" ? 0.0 : 0.8);
        EXPECT_EQ(j["written"].get<int>(), 2);  // the first and the last state
        std::uint64_t bytes = 0;
        for (int k = 0; k < 2; ++k)
            bytes += fs::file_size(SnapshotWriter::snapshotPath(dir / name, k));
        EXPECT_EQ(j["bytes"].get<std::uint64_t>(), bytes);
        EXPECT_GT(j["write_s"].get<double>(), 0.0);
    }
}

// A flag's value that cannot be meant is refused, never ignored: exit 2, a message naming the
// flag and the value, and no output directory.
TEST(SdfdemCommandLine, BadNumbersInFlagsAreRefused) {
    const auto dir = test::freshDirectory("sdfdem_flag_values");
    const auto drop = writeFile(dir / "drop.toml", dropScenario(test::plateGrid()));
    const std::string run = "run " + drop.string() + " -q";
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {run + " --end-time -1", "--end-time: '-1' is not a finite number > 0"},
        {run + " --end-time 0", "--end-time: '0' is not a finite number > 0"},
        {run + " --end-time nan", "--end-time: 'nan' is not a finite number > 0"},
        {run + " --end-time inf", "--end-time: 'inf' is not a finite number > 0"},
        {run + " --end-time 1s", "--end-time: '1s' is not a finite number > 0"},
        {run + " --shoe-speed -1", "--shoe-speed: '-1' is not a finite number > 0"},
        {run + " --shoe-speed 0", "--shoe-speed: '0' is not a finite number > 0"},
        {run + " --shoe-speed nan", "--shoe-speed: 'nan' is not a finite number > 0"},
        // Given and valid, but the drop has no shoe: refused, not ignored.
        {run + " --shoe-speed 0.1", "--shoe-speed: " + drop.string() + " has no [die_fill]"},
        {"sweep " + drop.string() + " --shoe-speed 0.1 --end-time nan",
         "--end-time: 'nan' is not a finite number > 0"},
        {"sweep " + drop.string() + " --shoe-speed 0.1 --jobs -2",
         "--jobs: '-2' is not a whole number >= 0"},
    };
    for (std::size_t k = 0; k < cases.size(); ++k) {
        const fs::path out = dir / ("out" + std::to_string(k));
        const ToolRun r = runTool("sdfdem", cases[k].args + " -o " + out.string(), dir);
        EXPECT_EQ(r.code, 2) << cases[k].args << "\n" << r.err;
        EXPECT_NE(r.err.find(cases[k].message), std::string::npos) << cases[k].args << "\n"
                                                                   << r.err;
        EXPECT_FALSE(fs::exists(out)) << cases[k].args;
    }

    // A run estimated above --max-memory: refused before a particle is placed, with the need.
    ToolRun mem = runTool("sdfdem", run + " --max-memory 20KiB -o " + (dir / "mem").string(), dir);
    EXPECT_EQ(mem.code, 2) << mem.err;
    EXPECT_NE(mem.err.find("the run would need about "), std::string::npos) << mem.err;
    EXPECT_NE(mem.err.find("for its 20 particles and walls, more than the limit of 20.0 KiB"),
              std::string::npos)
        << mem.err;
    EXPECT_FALSE(fs::exists(dir / "mem"));

    // A restart cannot end before its checkpoint.
    const fs::path first = dir / "first";
    ToolRun r = runTool("sdfdem", run + " --end-time 0.0005 -o " + first.string(), dir);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runTool("sdfdem",
                "run -q --restart " + (first / "checkpoint.h5").string() + " --end-time 0.0002",
                dir);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("--end-time 0.0002: the checkpoint is already at t = 0.0005 s"),
              std::string::npos)
        << r.err;
}

}  // namespace
}  // namespace sdfdem
