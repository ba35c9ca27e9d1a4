// A foreign grid read by OpenVDB in a child process first (foreign_grid_probe.h).
#include "sdfgrid/foreign_grid_probe.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <new>
#include <thread>

#include <openvdb/openvdb.h>

#include <fmt/format.h>

#include "core/error.h"
#include "core/stop_signal.h"

namespace sdfdem {
namespace fs = std::filesystem;

namespace {

// How the child ends: read, OpenVDB threw (the caller reads it and reports that error), an
// allocation failed under the limit, or a sanitizer found a memory error in the reader.
constexpr int kRead = 0, kThrew = 1, kOutOfMemory = 3, kMemoryError = 4;

}  // namespace
}  // namespace sdfdem

// Present only in a build with a sanitizer (the fuzz targets): the function a sanitizer calls
// after its report, instead of exiting.
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

namespace sdfdem {
namespace {

// The child is only a reader: a fault in it ends it with the default action (the parent
// reports the signal), not with the handlers the parent installed (a fuzzer's, which would
// record the parent's input as a crash of its own). Under a sanitizer, the report of a
// memory error in OpenVDB ends the child with its own status.
void becomePlainReader() {
    for (const int s : {SIGSEGV, SIGBUS, SIGABRT, SIGFPE, SIGILL}) signal(s, SIG_DFL);
    if (__sanitizer_set_death_callback) __sanitizer_set_death_callback([] { _exit(kMemoryError); });
}

// The child's address space now (bytes), from /proc/self/statm.
std::uint64_t addressSpace() {
    std::ifstream statm("/proc/self/statm");
    std::uint64_t pages = 0;
    statm >> pages;
    return pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

// `report` is the write end of a pipe: OpenVDB's message, when it throws.
[[noreturn]] void readInChild(const fs::path& path, std::uint64_t extraBytes, int report) {
    becomePlainReader();
    // The limit is on top of what the process already holds, which fork copied.
    const rlim_t limit = addressSpace() + extraBytes;
    const struct rlimit r = {limit, limit};
    setrlimit(RLIMIT_AS, &r);
    int code = kRead;
    try {
        openvdb::io::File file(path.string());
        file.open(/*delayLoad=*/false);
        file.readAllGridMetadata();
        file.getGrids();
        file.close();
    } catch (const std::bad_alloc&) {
        code = kOutOfMemory;
    } catch (const std::exception& e) {
        code = kThrew;
        const std::string what = std::string(e.what()).substr(0, 4000);
        // A message that cannot be sent leaves the parent an empty one: nothing else to do.
        [[maybe_unused]] const ssize_t sent = write(report, what.data(), what.size());
    } catch (...) {
        code = kThrew;
    }
    _exit(code);  // no destructors, no atexit: the parent's state is not the child's to end
}

[[noreturn]] void refuse(const fs::path& path, const std::string& what) {
    throw FileError(fmt::format("'{}': OpenVDB cannot read it safely: {}", path.string(), what),
                    "the file is damaged (it was not written by mesh2sdf, so it has no checksum "
                    "to tell): write it again with the tool that made it, or make the grid with "
                    "mesh2sdf");
}

std::atomic<std::size_t> gProbesStarted{0};

struct ClosedOnExit {
    int fd;
    ~ClosedOnExit() { close(fd); }
};

}  // namespace

std::size_t foreignGridProbesStarted() {
    return gProbesStarted.load();
}

void probeForeignGrid(const fs::path& path, const ForeignGridProbeOptions& options) {
    std::error_code ec;
    const std::uint64_t size = fs::file_size(path, ec);
    const double seconds = options.seconds > 0.0 ? options.seconds : 10.0 + size / 10e6;
    const std::uint64_t bytes = options.bytes > 0 ? options.bytes : (1ull << 28) + 32 * size;

    int report[2];
    if (pipe(report) != 0)
        refuse(path, fmt::format("no pipe to the reader ({})", std::strerror(errno)));
    ++gProbesStarted;
    const pid_t child = fork();
    if (child < 0) refuse(path, fmt::format("no process to try it in ({})", std::strerror(errno)));
    if (child == 0) {
        close(report[0]);
        readInChild(path, bytes, report[1]);
    }
    close(report[1]);
    const ClosedOnExit readEnd{report[0]};

    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    int status = 0;
    for (;;) {
        const pid_t done = waitpid(child, &status, WNOHANG);
        if (done == child) break;
        if (done < 0 && errno != EINTR) refuse(path, std::strerror(errno));
        const bool late = std::chrono::steady_clock::now() > deadline;
        if (late || stopRequested()) {
            kill(child, SIGKILL);
            waitpid(child, &status, 0);
            if (!late) throw Interrupted();
            refuse(path, fmt::format("reading it took more than {:.0f} s (a grid of {:.3g} MB "
                                     "reads in a few seconds)",
                                     seconds, size / 1e6));
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (WIFSIGNALED(status))
        refuse(path, fmt::format("the reader crashed (signal {}, {})", WTERMSIG(status),
                                 strsignal(WTERMSIG(status))));
    if (WIFEXITED(status) && WEXITSTATUS(status) == kOutOfMemory)
        refuse(path, fmt::format("the reader asked for more than {:.3g} GB of memory for a file "
                                 "of {:.3g} MB",
                                 bytes / 1e9, size / 1e6));
    if (WIFEXITED(status) && WEXITSTATUS(status) == kMemoryError)
        refuse(path, "the reader failed a memory check (an out-of-bounds access or the like)");
    if (WIFEXITED(status) && WEXITSTATUS(status) == kThrew) {
        // OpenVDB's own error, as the caller would have had it: no need to read it again.
        std::string what;
        char buffer[4096];
        for (ssize_t n; (n = read(readEnd.fd, buffer, sizeof buffer)) > 0;) what.append(buffer, n);
        throw FileError(fmt::format("'{}' is not a readable OpenVDB file: {}", path.string(), what),
                        "the file may be truncated or of another format; write it again");
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) != kRead)
        refuse(path, fmt::format("the reader ended with status {}", WEXITSTATUS(status)));
}

}  // namespace sdfdem
