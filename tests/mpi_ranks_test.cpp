// sdfdem on MPI ranks (solver/engine/rank_group.h): a run shared between P ranks of T threads
// each ends in the state of the plain single process, bit for bit, writes the same files, and
// continues from a checkpoint of P ranks on Q. Run as users run it, with the mpirun of the MPI
// library sdfdem was built with (oversubscribed: the test machine may have fewer cores).
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "solver/output/hdf5_file.h"
#include "solver/run/checkpoint.h"
#include "tests/solver_test_support.h"
#include "tests/test_meshes.h"
#include "tests/tool_run.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using test::slurp;
using test::ToolRun;

#ifdef SDFDEM_MPIEXEC
constexpr const char* kMpiexec = SDFDEM_MPIEXEC;
#else
constexpr const char* kMpiexec = "";
#endif

/// A die fill with a moving shoe, small enough to run many times: 3,564 spheres of 0.6 mm (seven
/// blocks, so that every rank count up to four has blocks of its own) in a lattice in the shoe,
/// falling for 2 ms, then carried 3 mm towards the die at 0.5 m/s.
std::string ranksFillScenario() {
    std::string text = test::smallFillScenario();
    const auto replace = [&](const std::string& from, const std::string& to) {
        const std::size_t at = text.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
    };
    replace("name = \"small_fill\"", "name = \"ranks_fill\"");
    replace("end_time = 1.0", "end_time = 0.008");
    replace(
        "diameter = { distribution = \"normal\", mean = 1e-3, std = 5e-5, min = 0.9e-3, "
        "max = 1.1e-3 }",
        "pattern = \"lattice\"\ndiameter = 0.6e-3\nspacing = 0.62e-3\n"
        "velocity = [0.0, 0.0, -0.1]");
    replace("volume_fraction = 0.25\n", "");
    replace("shoe_speed = 0.2", "shoe_speed = 0.5");
    replace("min_settle_time = 0.02", "min_settle_time = 0.002\nsettled_kinetic_energy = 1.0");
    replace("measure_interval = 0.005", "measure_interval = 0.002");
    return text;
}

/// The shell command that runs the built `program ARGS` under `mpirun -np P`, as root where the
/// tests run so, its output into dir's stdout.txt and stderr.txt.
std::string onRanksCommand(int ranks, const std::string& program, const std::string& args,
                           const fs::path& dir) {
    return fmt::format(
        "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 exec {} --oversubscribe "
        "-np {} {}/{} {} >{} 2>{}",
        kMpiexec, ranks, SDFDEM_BIN_DIR, program, args, (dir / "stdout.txt").string(),
        (dir / "stderr.txt").string());
}

/// `program ARGS` on P ranks, to its end.
ToolRun runProgramOnRanks(int ranks, const std::string& program, const std::string& args,
                          const fs::path& dir) {
    const int status = std::system(onRanksCommand(ranks, program, args, dir).c_str());
    return {WEXITSTATUS(status), slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
}

/// `sdfdem ARGS` on P ranks with T threads a rank (T = 0: no --threads), to its end.
ToolRun runOnRanks(int ranks, int threads, const std::string& args, const fs::path& dir) {
    return runProgramOnRanks(
        ranks, "sdfdem",
        args + (threads > 0 ? fmt::format(" --threads {}", threads) : std::string()), dir);
}

/// `sdfdem ARGS` on P ranks, started in the background: the pid of its mpirun, for the test to
/// signal and wait for.
pid_t startOnRanks(int ranks, const std::string& args, const fs::path& dir) {
    const std::string command = onRanksCommand(ranks, "sdfdem", args, dir);
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    return pid;
}

nlohmann::json summaryOf(const fs::path& out) {
    return nlohmann::json::parse(slurp(out / "summary.json"));
}

/// Every value of the run's files that does not depend on how it was run: the series, the last
/// snapshot's particles, the die fill's record.
void expectSameOutputs(const fs::path& a, const fs::path& b) {
    EXPECT_EQ(slurp(a / "series.csv"), slurp(b / "series.csv"));
    const Hdf5File sa = Hdf5File::openReadOnly(a / "snapshots" / "000001.h5");
    const Hdf5File sb = Hdf5File::openReadOnly(b / "snapshots" / "000001.h5");
    for (const char* d : {"position", "velocity", "angular_velocity", "contact_force"})
        EXPECT_EQ(sa.readDoubles(d), sb.readDoubles(d)) << d;
    EXPECT_EQ(sa.readUInt64s("id"), sb.readUInt64s("id"));
    const Hdf5File fa = Hdf5File::openReadOnly(a / "diefill.h5");
    const Hdf5File fb = Hdf5File::openReadOnly(b / "diefill.h5");
    for (const char* d : {"series/fill_ratio", "series/die_mass", "series/shoe_x"})
        EXPECT_EQ(fa.readDoubles(d), fb.readDoubles(d)) << d;
}

class MpiRanks : public ::testing::Test {
  protected:
    void SetUp() override {
        if (std::string(kMpiexec).empty()) GTEST_SKIP() << "sdfdem was built without MPI";
        dir_ =
            test::freshDirectory(std::string("mpi_ranks_") +
                                 ::testing::UnitTest::GetInstance()->current_test_info()->name());
        scenario_ = dir_ / "fill.toml";
        std::ofstream(scenario_) << ranksFillScenario();
    }
    /// The plain process (no mpirun), one thread: the state every P × T must end in.
    fs::path plainRun() {
        const fs::path out = dir_ / "plain";
        const ToolRun r = test::runTool(
            "sdfdem", fmt::format("run {} -q -o {} --threads 1", scenario_.string(), out.string()),
            dir_);
        EXPECT_EQ(r.code, 0) << r.err;
        return out;
    }
    fs::path dir_, scenario_;
};

// The state hash of the die fill is the plain process's for every P × T of the table, and so
// is every value the run writes; summary.json says how many ranks ran it. The shoe moved
// (the stroke started), and powder went into the die: the walls' contacts crossed the ranks.
TEST_F(MpiRanks, ADieFillEndsInThePlainProcesssStateForEveryRankAndThreadCount) {
    const fs::path plain = plainRun();
    const nlohmann::json base = summaryOf(plain);
    const std::string hash = base["final"]["state_sha256"];
    ASSERT_EQ(base["final"]["particles"].get<int>(), 3564);
    EXPECT_GT(base["die_fill"]["stroke_start"].get<double>(), 0.0);
    struct Split {
        int ranks, threads;
    };
    for (const Split s :
         {Split{1, 1}, Split{1, 2}, Split{2, 1}, Split{3, 1}, Split{4, 1}, Split{2, 2}}) {
        SCOPED_TRACE(fmt::format("{} ranks × {} threads", s.ranks, s.threads));
        const fs::path out = dir_ / fmt::format("p{}t{}", s.ranks, s.threads);
        const ToolRun r =
            runOnRanks(s.ranks, s.threads,
                       fmt::format("run {} -q -o {}", scenario_.string(), out.string()), dir_);
        ASSERT_EQ(r.code, 0) << r.err;
        const nlohmann::json j = summaryOf(out);
        EXPECT_EQ(j["final"]["state_sha256"], hash);
        EXPECT_EQ(j["inputs"]["ranks"].get<int>(), s.ranks);
        // What the ranks exchanged: nothing in one rank; on more, each step's collectives and
        // the other ranks' particles next to a rank's own (its ghosts, in every cut).
        const nlohmann::json& load = j["rank_load"];
        if (s.ranks == 1) {
            EXPECT_EQ(load["bytes_received_per_step"].get<double>(), 0.0);
            EXPECT_EQ(load["max_ghosts_per_rank"].get<double>(), 0.0);
            EXPECT_EQ(load["state_gathers"].get<int>(), 0);
        } else {
            // The agreement on the drift (and the stop signal), the halo, the statistics: three
            // a step, and the gathers and the comparisons of the ranks' busy times.
            EXPECT_GE(load["collectives_per_step"].get<double>(), 3.0);
            EXPECT_LT(load["collectives_per_step"].get<double>(), 3.5);
            EXPECT_GT(load["balance_comparisons"].get<int>(), 0);
            EXPECT_LE(load["balance_comparisons"].get<int>(), j["steps"].get<int>() / 100);
            EXPECT_GE(load["max_busy_imbalance"].get<double>(),
                      load["mean_busy_imbalance"].get<double>());
            EXPECT_GE(load["mean_busy_imbalance"].get<double>(), 1.0);
            EXPECT_GT(load["halo_bytes_received_per_step"].get<double>(), 0.0);
            EXPECT_GT(load["mean_halo_bytes_per_rank_per_step"].get<double>(), 0.0);
            EXPECT_GT(load["least_seconds_in_collectives"].get<double>(), 0.0);
            EXPECT_LE(load["least_seconds_in_collectives"].get<double>(),
                      load["seconds_in_collectives"].get<double>());
            EXPECT_GT(load["bytes_received_per_step"].get<double>(),
                      load["halo_bytes_received_per_step"].get<double>());
            // Gathered for the rebuilds and outputs only, not at every step.
            EXPECT_GT(load["state_gathers"].get<int>(), 0);
            EXPECT_LT(load["state_gathers"].get<int>(), j["steps"].get<int>() / 4);
            EXPECT_GT(load["mean_ghosts_per_rank"].get<double>(), 0.0);
            EXPECT_LE(load["mean_ghosts_per_rank"].get<double>(),
                      load["max_ghosts_per_rank"].get<double>());
            EXPECT_LT(load["max_ghosts_per_rank"].get<double>(), 3564.0);
        }
        expectSameOutputs(plain, out);
    }
}

/// The determinism scenario's box of planes and pusher with another filling: `insertion` (a
/// [[insertion]] table's keys) replaces its 300 randomly placed spheres.
std::string boxScenario(const std::string& insertion) {
    std::string text = slurp(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
    const std::size_t from = text.find("[[insertion]]"), to = text.find("[output]");
    text.replace(from, to - from, "[[insertion]]\n" + insertion + "\n");
    const auto replace = [&](const std::string& a, const std::string& b) {
        const std::size_t at = text.find(a);
        EXPECT_NE(at, std::string::npos) << a;
        if (at != std::string::npos) text.replace(at, a.size(), b);
    };
    replace("time_step = 3e-6", "time_step = 1.5e-6");
    replace("end_time = 0.06", "end_time = 0.03");
    replace("start = 0.04, stop = 0.06", "start = 0.02, stop = 0.03");
    return text;
}

// A drop that pours as it runs: a stream of 0.5 mm spheres (2,000, four blocks when it ends)
// poured into the box while the pusher moves. At first there are fewer blocks than
// ranks, so some ranks have none; every batch is inserted by every rank, and particles move
// between the ranks' shares at every rebuild. And a lattice settling in the same box. At 2 and
// 3 ranks both end in the plain process's state.
TEST_F(MpiRanks, APourAndALatticeEndInThePlainProcesssStateOnTwoAndThreeRanks) {
    const std::string material = "name = \"fill\"\nmaterial = \"glass\"\n";
    const std::vector<std::pair<std::string, std::string>> cases = {
        {"pour", material + "diameter = { distribution = \"normal\", mean = 0.5e-3, std = 0.05e-3, "
                            "min = 0.4e-3, max = 0.6e-3 }\npattern = \"stream\"\n"
                            "region = { min = [-0.0035, -0.0035, 0.006], max = [0.0035, 0.0035, "
                            "0.018] }\nrate = 100000.0\nstop = 0.02\nvelocity = [0.0, 0.0, -0.3]"},
        {"lattice", material + "diameter = 0.6e-3\npattern = \"lattice\"\nspacing = 0.62e-3\n"
                               "region = { min = [-0.0035, -0.0035, 0.0005], max = [0.0035, "
                               "0.0035, 0.01] }"}};
    for (const auto& [name, insertion] : cases) {
        SCOPED_TRACE(name);
        const fs::path scenario = dir_ / (name + ".toml");
        std::ofstream(scenario) << boxScenario(insertion);
        const fs::path plain = dir_ / (name + "_plain");
        const ToolRun r = test::runTool(
            "sdfdem", fmt::format("run {} -q -o {}", scenario.string(), plain.string()), dir_);
        ASSERT_EQ(r.code, 0) << r.err;
        const nlohmann::json base = summaryOf(plain);
        EXPECT_GT(base["final"]["particles"].get<int>(), 1536) << "more than three blocks";
        for (int ranks : {2, 3}) {
            const fs::path out = dir_ / fmt::format("{}_p{}", name, ranks);
            const ToolRun m = runOnRanks(
                ranks, 1, fmt::format("run {} -q -o {}", scenario.string(), out.string()), dir_);
            ASSERT_EQ(m.code, 0) << m.err;
            EXPECT_EQ(summaryOf(out)["final"]["state_sha256"], base["final"]["state_sha256"])
                << ranks << " ranks";
            EXPECT_EQ(slurp(out / "series.csv"), slurp(plain / "series.csv")) << ranks << " ranks";
        }
    }
}

// A checkpoint written by two ranks continues on three, and on the plain process, to the state
// of the run that never stopped.
TEST_F(MpiRanks, ACheckpointOfTwoRanksContinuesOnThreeAsIfItHadNotStopped) {
    const std::string hash = summaryOf(plainRun())["final"]["state_sha256"];
    const fs::path out = dir_ / "restart";
    ToolRun r = runOnRanks(
        2, 1, fmt::format("run {} -q -o {} --end-time 0.004", scenario_.string(), out.string()),
        dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    fs::copy_file(out / "checkpoint.h5", dir_ / "half.h5");
    r = runOnRanks(
        3, 1, fmt::format("run --restart {} -q --end-time 0.008", (out / "checkpoint.h5").string()),
        dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(summaryOf(out)["final"]["state_sha256"], hash);
    const fs::path alone = dir_ / "alone";
    r = test::runTool("sdfdem",
                      fmt::format("run --restart {} -q -o {} --end-time 0.008",
                                  (dir_ / "half.h5").string(), alone.string()),
                      dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(summaryOf(alone)["final"]["state_sha256"], hash);
    // Into a folder of its own that has no diefill.h5, and with nothing left to run (its end
    // is the checkpoint's): no samples to plot, the state unchanged.
    const fs::path none = dir_ / "nothing_left";
    r = test::runTool(
        "sdfdem",
        fmt::format("run --restart {} -q -o {}", (dir_ / "half.h5").string(), none.string()), dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(summaryOf(none)["final"]["step"].get<int>(), 4000);
}

// Ctrl-C on mpirun reaches every rank as SIGTERM, each at its own moment: they all stop at the
// end of the same step, rank 0 writes the checkpoint, and it continues to the plain process's
// state of the same end.
TEST_F(MpiRanks, AStopSignalStopsEveryRankAtTheSameStepWithACheckpoint) {
    const fs::path out = dir_ / "stopped";
    const pid_t pid = startOnRanks(
        2,
        fmt::format("run {} -q -o {} --threads 1 --end-time 1", scenario_.string(), out.string()),
        dir_);
    // Stop it once it is well into the step loop: its series has rows past t = 0.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline &&
           std::count(std::istreambuf_iterator<char>(std::ifstream(out / "series.csv").rdbuf()),
                      std::istreambuf_iterator<char>(), '\n') < 3)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    const nlohmann::json j = summaryOf(out);
    ASSERT_TRUE(j["interrupted"].get<bool>()) << slurp(dir_ / "stderr.txt");
    const std::uint64_t step = j["final"]["step"];
    EXPECT_NE(slurp(dir_ / "stderr.txt").find("stopped by SIGTERM"), std::string::npos);
    // Both ranks stopped there, or the exchange of the step after would have hung or failed.
    const double end = static_cast<double>(step + 500) * 1e-6;
    ToolRun r = test::runTool("sdfdem",
                              fmt::format("run --restart {} -q --end-time {:.17g}",
                                          (out / "checkpoint.h5").string(), end),
                              dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const fs::path plain = dir_ / "plain_to_end";
    r = test::runTool("sdfdem",
                      fmt::format("run {} -q -o {} --threads 1 --end-time {:.17g}",
                                  scenario_.string(), plain.string(), end),
                      dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(summaryOf(out)["final"]["state_sha256"], summaryOf(plain)["final"]["state_sha256"]);
}

/// The pid of the sdfdem process of MPI rank `rank` among the descendants of `launcher`, from
/// the rank Open MPI puts in each process's environment; 0 while there is none.
pid_t rankProcess(pid_t launcher, int rank) {
    const std::string want = fmt::format("OMPI_COMM_WORLD_RANK={}", rank);
    std::vector<pid_t> todo{launcher};
    while (!todo.empty()) {
        const pid_t p = todo.back();
        todo.pop_back();
        std::ifstream children(fmt::format("/proc/{}/task/{}/children", p, p));
        for (pid_t c; children >> c;) {
            todo.push_back(c);
            if (slurp(fmt::format("/proc/{}/comm", c)) != "sdfdem\n") continue;
            const std::string environment = slurp(fmt::format("/proc/{}/environ", c));
            std::size_t at = 0;
            for (std::size_t end; (end = environment.find('\0', at)) != std::string::npos;
                 at = end + 1)
                if (environment.compare(at, end - at, want) == 0) return c;
        }
    }
    return 0;
}

// A rank killed outright (SIGKILL: no handler runs) ends the run: mpirun stops the other
// ranks and fails, nobody waits in a collective for ever, and the last checkpoint is whole:
// the run continues from it.
TEST_F(MpiRanks, ARankThatDiesEndsTheRunWithoutAHangAndKeepsTheLastCheckpoint) {
    std::ofstream(scenario_, std::ios::app) << "\n[output]\ncheckpoint_interval = 0.001\n";
    const fs::path out = dir_ / "killed";
    const pid_t launcher = startOnRanks(
        2,
        fmt::format("run {} -q -o {} --threads 1 --end-time 1", scenario_.string(), out.string()),
        dir_);
    // Once a checkpoint is there, rank 1 dies.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    pid_t victim = 0;
    while (std::chrono::steady_clock::now() < deadline &&
           !(fs::exists(out / "checkpoint.h5") && (victim = rankProcess(launcher, 1)) != 0))
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    ASSERT_NE(victim, 0) << "no checkpoint, or no rank 1: " << slurp(dir_ / "stderr.txt");
    ::kill(victim, SIGKILL);
    // mpirun ends the job: within a minute, not never.
    int status = 0;
    pid_t done = 0;
    const auto limit = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while ((done = ::waitpid(launcher, &status, WNOHANG)) == 0 &&
           std::chrono::steady_clock::now() < limit)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (done == 0) {
        ::kill(launcher, SIGKILL);
        ::waitpid(launcher, &status, 0);
        FAIL() << "mpirun still ran a minute after a rank died";
    }
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) != 0) << status;
    EXPECT_FALSE(fs::exists(out / "summary.json"));  // the run did not end
    // The checkpoint is whole: the plain process continues from it.
    const std::uint64_t step = readCheckpoint(out / "checkpoint.h5").state.step;
    const ToolRun r = test::runTool(
        "sdfdem",
        fmt::format("run --restart {} -q -o {} --end-time {}", (out / "checkpoint.h5").string(),
                    (dir_ / "continued").string(), static_cast<double>(step + 300) * 1e-6),
        dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(summaryOf(dir_ / "continued")["final"]["step"].get<std::uint64_t>(), step + 300);
}

// --max-memory is the machine's limit: each rank holds the particles, and the machine one copy
// of the wall grids, so a limit one process fits under is refused for two ranks on the
// machine, before anything is written.
TEST_F(MpiRanks, TheMemoryLimitIsTheMachinesForAllItsRanks) {
    // The estimates, from the refusals of a limit nothing fits under: one process's, and the
    // machine's for 2 ranks, which each hold the particles and share the wall grids.
    const std::string number = "([0-9.]+) (KiB|MiB|GiB)";
    const auto bytes = [](const std::ssub_match& value, const std::ssub_match& unit) {
        const double scale = unit == "GiB" ? 1073741824.0 : unit == "MiB" ? 1048576.0 : 1024.0;
        return std::stod(value) * scale;
    };
    ToolRun r = test::runTool(
        "sdfdem",
        fmt::format("run {} -q -o {} --max-memory 1KiB", scenario_.string(), (dir_ / "x").string()),
        dir_);
    ASSERT_EQ(r.code, 2) << r.err;
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.err, m, std::regex("would need about " + number))) << r.err;
    const double single = bytes(m[1], m[2]);
    r = runOnRanks(
        2, 1,
        fmt::format("run {} -q -o {} --max-memory 1KiB", scenario_.string(), (dir_ / "x").string()),
        dir_);
    ASSERT_EQ(r.code, 2) << r.err;
    ASSERT_TRUE(std::regex_search(
        r.err, m,
        std::regex("would need about " + number + " on this machine: " + number +
                   " for the [0-9.e+]+ particles on each of its 2 MPI ranks, and " + number +
                   " for the wall grids they share")))
        << r.err;
    const double machine = bytes(m[1], m[2]), particles = bytes(m[3], m[4]),
                 grids = bytes(m[5], m[6]);
    EXPECT_GT(grids, 0.0);  // the die and the shoe
    const double rounding = 0.06 * 1048576.0;
    EXPECT_NEAR(machine, 2.0 * particles + grids, 3 * rounding);  // the grids once, not twice
    EXPECT_NEAR(single, particles + grids, 2 * rounding);

    // A limit between the two: one process runs, two ranks on this machine are refused.
    const std::string limit = fmt::format("{:.0f}KiB", 0.5 * (single + machine) / 1024.0);
    const fs::path one = dir_ / "one", two = dir_ / "two";
    r = test::runTool("sdfdem",
                      fmt::format("run {} -q -o {} --end-time 0.0001 --max-memory {}",
                                  scenario_.string(), one.string(), limit),
                      dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    r = runOnRanks(2, 1,
                   fmt::format("run {} -q -o {} --end-time 0.0001 --max-memory {}",
                               scenario_.string(), two.string(), limit),
                   dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("on each of its 2 MPI ranks"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("start fewer ranks on each machine"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(two));
}

// The ranks of a machine share one copy of what oneCopyPerMachine gives them: only its first
// rank makes it, every rank reads the same bytes and facts, from memory shared between the
// processes (not a copy of their own). When making it fails, every rank throws the same error.
TEST_F(MpiRanks, TheRanksOfAMachineShareOneCopyOfWhatItsFirstRankMade) {
    const auto probe = [&](const std::string& mode) {
        return runProgramOnRanks(3, "machine_copy_probe", mode, dir_);
    };
    ToolRun r = probe("share");
    ASSERT_EQ(r.code, 0) << r.err;
    // The sum the pattern's bytes give, computed here independently.
    std::uint64_t sum = 0;
    for (std::size_t i = 0; i < (1u << 20); ++i)
        sum = sum * 31 + static_cast<unsigned char>(static_cast<char>(i * 7 + 13));
    for (int rank = 0; rank < 3; ++rank)
        EXPECT_NE(
            r.out.find(fmt::format("rank {} made {} bytes 1048576 sum {} facts facts shared 1",
                                   rank, rank == 0 ? 1 : 0, sum)),
            std::string::npos)
            << r.out << r.err;

    r = probe("fail");
    EXPECT_EQ(r.code, 2) << r.err;
    for (int rank = 0; rank < 3; ++rank)
        EXPECT_NE(r.out.find(fmt::format("rank {} made {} usage error: the probe's grid is broken "
                                         "(mend the probe)",
                                         rank, rank == 0 ? 1 : 0)),
                  std::string::npos)
            << r.out;
}

// A wall grid that cannot be read stops every rank with the first rank's error, exit 2, and
// writes nothing: the others do not wait for a grid that will not come.
TEST_F(MpiRanks, ABrokenGridStopsEveryRankWithItsErrorAndNoHang) {
    std::string text = slurp(scenario_);
    const std::size_t at = text.find(".vdb\"");
    ASSERT_NE(at, std::string::npos);
    const std::size_t quote = text.rfind('"', at);
    const fs::path broken = dir_ / "broken.vdb";
    std::ofstream(broken) << "not a grid";
    text.replace(quote + 1, at + 4 - quote - 1, broken.string());
    std::ofstream(dir_ / "broken.toml") << text;
    const fs::path out = dir_ / "out";
    const ToolRun r = runOnRanks(
        3, 1, fmt::format("run {} -q -o {}", (dir_ / "broken.toml").string(), out.string()), dir_);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("sdfdem: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(broken.filename().string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

// A sweep runs its speeds as processes of its own: under mpirun it is refused, on rank 0 and
// the others, with the way to run each speed on the ranks instead; nothing is written.
TEST_F(MpiRanks, ASweepOnSeveralRanksIsRefused) {
    const fs::path out = dir_ / "sweep";
    const ToolRun r = runOnRanks(
        2, 0,
        fmt::format("sweep {} --shoe-speed 0.1,0.2 -q -o {}", scenario_.string(), out.string()),
        dir_);
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.err.find("sdfdem sweep was started as 2 MPI ranks"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("mpirun -np P sdfdem run SCENARIO --shoe-speed V"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace sdfdem
