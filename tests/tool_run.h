// Running one of the project's programs as a user would, for the CLI tests.
#pragma once

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "core/build_info.h"

namespace sdfdem::test {

struct ToolRun {
    int code;         ///< exit status; for a process that a signal ended, minus the signal
    std::string out;  ///< stdout
    std::string err;  ///< stderr
};

inline std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The shell command that runs build/bin/<tool> with `args`, its output into files in `dir`.
inline std::string toolCommand(const std::string& tool, const std::string& args,
                               const std::filesystem::path& dir) {
    return std::string(SDFDEM_BIN_DIR) + "/" + tool + " " + args + " >" +
           (dir / "stdout.txt").string() + " 2>" + (dir / "stderr.txt").string();
}

/// Runs build/bin/<tool> with `args` (a shell command line), capturing into files in `dir`.
inline ToolRun runTool(const std::string& tool, const std::string& args,
                       const std::filesystem::path& dir) {
    const int status = std::system(toolCommand(tool, args, dir).c_str());
    return {WEXITSTATUS(status), slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
}

/// Runs build/bin/<tool> as runTool does, but unable to make any file longer than `bytes`: a
/// file size limit (RLIMIT_FSIZE) with SIGXFSZ ignored, so that every write past it fails
/// (EFBIG) as writes to a full disk do (ENOSPC), without root or a small file system. The limit
/// holds for the program's stdout and stderr files too: leave room for its messages.
inline ToolRun runToolWithFileSizeLimit(const std::string& tool, const std::string& args,
                                        const std::filesystem::path& dir, std::uint64_t bytes) {
    const std::string command = "exec " + toolCommand(tool, args, dir);
    const pid_t pid = ::fork();
    if (pid == 0) {
        // Both survive exec: the limit is inherited, and so is an ignored signal.
        const rlimit limit{static_cast<rlim_t>(bytes), static_cast<rlim_t>(bytes)};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        ::signal(SIGXFSZ, SIG_IGN);
        ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    return {code, slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
}

struct SignalledRun {
    ToolRun run;
    bool signalSent = false;  ///< false: the program ended (or timed out) before `ready`
};

/// Starts build/bin/<tool> with `args` and, once `ready()` holds (polled every 2 ms while the
/// program runs), sends it `signal`; then waits for it to end. A program still running after
/// `timeoutSeconds` is killed (SIGKILL, code −9).
inline SignalledRun runToolAndSignal(const std::string& tool, const std::string& args,
                                     const std::filesystem::path& dir,
                                     const std::function<bool()>& ready, int signal,
                                     double timeoutSeconds = 120.0) {
    // `exec` makes the shell become the program, so the signal goes to the program itself.
    const std::string command = "exec " + toolCommand(tool, args, dir);
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    SignalledRun result;
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutSeconds);
    int status = 0;
    bool killed = false;
    while (::waitpid(pid, &status, WNOHANG) == 0) {
        if (!result.signalSent && ready()) {
            ::kill(pid, signal);
            result.signalSent = true;
        } else if (!killed && std::chrono::steady_clock::now() > deadline) {
            ::kill(pid, SIGKILL);
            killed = true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    result.run = {code, slurp(dir / "stdout.txt"), slurp(dir / "stderr.txt")};
    return result;
}

/// What `PROGRAM --version` must print: the version and the commit this build was made from,
/// the commit as 12 hex digits, "-dirty" when the sources differed from it, or "unknown".
inline bool isVersionOutput(const std::string& program, const std::string& out) {
    const std::regex form(program + " " + SDFDEM_VERSION +
                          R"( \(commit ([0-9a-f]{12}(-dirty)?|unknown)\)\n)");
    return std::regex_match(out, form) && out == versionLine(program) + "\n";
}

}  // namespace sdfdem::test
