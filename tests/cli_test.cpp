// The front door every sdfdem program shares (cli/): each error tier gives its exit code and
// its message, the thread count is checked, and the stop signals are remembered, exit with
// 128 + their number, and a second one ends the process at once.
#include <csignal>
#include <cstdlib>
#include <functional>
#include <new>
#include <stdexcept>
#include <string>
#include <tuple>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "cli/exit_code.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/stop_signal.h"
#include "core/thread_count.h"

namespace sdfdem {
namespace {

struct Ending {
    int code;
    std::string err;
};

Ending endOf(const std::function<int()>& body, const std::string& stopNote = {}) {
    ::testing::internal::CaptureStderr();
    const int code = cli::runWithExitCodes("prog", body, stopNote);
    return {code, ::testing::internal::GetCapturedStderr()};
}

TEST(ExitCodes, EachTierHasItsCodeAndMessage) {
    Ending e = endOf([] { return 0; });
    EXPECT_EQ(e.code, 0);
    EXPECT_EQ(e.err, "");
    e = endOf([] { return exit_code::kBadData; });  // a check that failed
    EXPECT_EQ(e.code, 1);

    e = endOf([]() -> int { throw InputError("'m.stl' has no faces", "export it again"); });
    EXPECT_EQ(e.code, 1);
    EXPECT_EQ(e.err, "prog: error: 'm.stl' has no faces\n  hint: export it again\n");
    e = endOf([]() -> int { throw FileError("'m.stl': no such file"); });
    EXPECT_EQ(e.code, 2);
    EXPECT_EQ(e.err, "prog: error: 'm.stl': no such file\n") << "no hint line without a hint";
    e = endOf([]() -> int { throw UsageError("--voxel 0mm: must be positive", "e.g. 0.1mm"); });
    EXPECT_EQ(e.code, 2);
    EXPECT_EQ(e.err, "prog: error: --voxel 0mm: must be positive\n  hint: e.g. 0.1mm\n");
}

// A value echoed from the input can be megabytes long: the message is cut to a screenful, on a
// character boundary, and says how much was left out.
TEST(ExitCodes, AHugeMessageIsCutAndSaysByHowMuch) {
    const std::string value = std::string(1999, 'x') + "µ" + std::string(10'000'000, 'y');
    const Ending e = endOf([&]() -> int { throw UsageError(value); });
    EXPECT_EQ(e.code, 2);
    const std::string start = "prog: error: " + std::string(1999, 'x');
    ASSERT_EQ(e.err.substr(0, start.size()), start);
    // "µ" is two bytes, the second past the cut: it goes whole.
    EXPECT_EQ(e.err.substr(start.size()),
              fmt::format("… ({} more bytes not shown)\n", value.size() - 1999));
}

TEST(ExitCodes, AnyOtherExceptionIsAnInternalError) {
    Ending e = endOf([]() -> int { throw std::out_of_range("vector::_M_range_check"); });
    EXPECT_EQ(e.code, 3);
    EXPECT_EQ(e.err,
              "prog: internal error: vector::_M_range_check\n"
              "  hint: please report this with the command line that caused it\n");
    e = endOf([]() -> int { throw std::bad_alloc(); });
    EXPECT_EQ(e.code, 3);
    EXPECT_NE(e.err.find("prog: internal error: out of memory"), std::string::npos) << e.err;
    e = endOf([]() -> int { throw 42; });
    EXPECT_EQ(e.code, 3);
    EXPECT_NE(e.err.find("prog: internal error: an exception of unknown type"), std::string::npos)
        << e.err;
}

TEST(ExitCodes, InterruptedWithoutASignalIsCtrlC) {
    // Work may stop for Interrupted without a signal; it then reads as Ctrl-C.
    // In a child process (a death test), which checks the messages on stderr itself.
    EXPECT_EXIT(std::exit(cli::runWithExitCodes(
                    "prog", []() -> int { throw Interrupted(); }, "nothing was written")),
                ::testing::ExitedWithCode(130), "prog: stopped by SIGINT; nothing was written");
}

// Each in a child process (a death test): a signal that arrived cannot be taken back.
TEST(StopSignals, TheFirstIsRememberedAndGivesItsExitCode) {
    for (const auto& [signal, name, code] :
         {std::tuple{SIGINT, "SIGINT", 130}, std::tuple{SIGTERM, "SIGTERM", 143},
          std::tuple{SIGHUP, "SIGHUP", 129}}) {
        EXPECT_EXIT(
            {
                installStopSignalHandlers();
                if (Progress().wasInterrupted()) std::exit(90);
                std::raise(signal);
                if (!Progress().wasInterrupted() || stopSignal() != signal) std::exit(91);
                std::exit(cli::runWithExitCodes("prog", []() -> int { throw Interrupted(); }));
            },
            ::testing::ExitedWithCode(code), std::string("prog: stopped by ") + name);
    }
}

TEST(StopSignals, ASecondEndsTheProcessAtOnce) {
    EXPECT_EXIT(
        {
            installStopSignalHandlers();
            std::raise(SIGTERM);
            std::raise(SIGINT);
            std::exit(0);
        },
        ::testing::KilledBySignal(SIGINT), "");
}

// An error thrown inside a stage unwinds past its endStage(): the line must not say "done".
TEST(ProgressLines, AStageLeftOpenByAnErrorSaysItStopped) {
    testing::internal::CaptureStderr();
    try {
        Progress progress(Progress::Mode::Lines, "tool");
        progress.beginStage("import", 1);
        throw InputError("bad", "fix");
    } catch (const InputError&) {
    }
    const std::string stopped = testing::internal::GetCapturedStderr();
    EXPECT_NE(stopped.find("tool: import stopped after"), std::string::npos) << stopped;
    EXPECT_EQ(stopped.find("done"), std::string::npos) << stopped;

    testing::internal::CaptureStderr();
    {
        Progress progress(Progress::Mode::Lines, "tool");
        progress.beginStage("import", 1);
        progress.endStage();
    }
    EXPECT_NE(testing::internal::GetCapturedStderr().find("tool: import done in"),
              std::string::npos);
}

TEST(ThreadCount, NegativeIsRefusedAndTooManyAreLowered) {
    EXPECT_EQ(checkedThreadCount(0, "prog"), 0);
    EXPECT_EQ(checkedThreadCount(1, "prog"), 1);
    const int cores = hardwareThreads();
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(checkedThreadCount(cores, "prog"), cores);
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
    ::testing::internal::CaptureStderr();
    EXPECT_EQ(checkedThreadCount(cores + 5, "prog"), cores);
    const std::string warning = ::testing::internal::GetCapturedStderr();
    EXPECT_NE(warning.find("prog: warning: --threads " + std::to_string(cores + 5)),
              std::string::npos)
        << warning;
    try {
        checkedThreadCount(-1, "prog");
        ADD_FAILURE() << "no error for --threads -1";
    } catch (const UsageError& e) {
        EXPECT_EQ(e.exitCode(), 2);
        EXPECT_STREQ(e.what(), "--threads -1: a thread count cannot be negative");
    }
}

}  // namespace
}  // namespace sdfdem
