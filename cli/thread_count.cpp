#include "cli/thread_count.h"

#include <algorithm>
#include <cstdio>
#include <thread>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem::cli {

int hardwareThreads() {
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int checkedThreadCount(int requested, const std::string& program) {
    if (requested < 0) {
        throw UsageError(fmt::format("--threads {}: a thread count cannot be negative", requested),
                         "give a count from 1 up, or 0 for every core");
    }
    const int hardware = hardwareThreads();
    if (requested <= hardware) return requested;
    std::fprintf(stderr,
                 "%s: warning: --threads %d is more than the %d hardware threads of this "
                 "machine; using %d\n",
                 program.c_str(), requested, hardware, hardware);
    return hardware;
}

}  // namespace sdfdem::cli
