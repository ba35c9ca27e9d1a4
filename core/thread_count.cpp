#include "core/thread_count.h"

#include <algorithm>
#include <cstdio>
#include <thread>

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

int hardwareThreads() {
    return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

int checkedThreadCount(int requested, const std::string& program, const std::string& setting) {
    if (requested < 0) {
        throw UsageError(
            fmt::format("{} {}: a thread count cannot be negative", setting, requested),
            "give a count from 1 up, or 0 for every core");
    }
    const int hardware = hardwareThreads();
    if (requested <= hardware) return requested;
    std::fprintf(stderr,
                 "%s: warning: %s %d is more than the %d hardware threads of this machine; "
                 "using %d\n",
                 program.c_str(), setting.c_str(), requested, hardware, hardware);
    return hardware;
}

}  // namespace sdfdem
