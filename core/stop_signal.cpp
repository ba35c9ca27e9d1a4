#include "core/stop_signal.h"

#include <atomic>
#include <csignal>

namespace sdfdem {

namespace {

// Read by worker threads and written by the handler: a lock-free atomic is both thread-safe
// and async-signal-safe, which a volatile sig_atomic_t is only for the latter.
std::atomic<int> gStopSignal{0};
static_assert(std::atomic<int>::is_always_lock_free);

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

void onStopSignal(int signal) {
    int none = 0;
    if (gStopSignal.compare_exchange_strong(none, signal)) return;
    // A second stop signal: the user will not wait for the safe point. Die of it, so that the
    // parent sees the signal, as it would have without our handler.
    std::signal(signal, SIG_DFL);
    std::raise(signal);
}

}  // namespace

void installStopSignalHandlers() {
    struct sigaction action {};
    action.sa_handler = onStopSignal;
    sigemptyset(&action.sa_mask);
    for (int s : kStopSignals) sigaddset(&action.sa_mask, s);
    action.sa_flags = SA_RESTART;  // reads and writes in progress go on; the poll stops the work
    for (int s : kStopSignals) sigaction(s, &action, nullptr);
}

int stopSignal() {
    return gStopSignal.load(std::memory_order_relaxed);
}

int stopExitCode() {
    const int signal = stopSignal();
    return 128 + (signal != 0 ? signal : SIGINT);
}

const char* stopSignalName(int signal) {
    switch (signal) {
        case SIGINT:
            return "SIGINT";
        case SIGTERM:
            return "SIGTERM";
        case SIGHUP:
            return "SIGHUP";
        default:
            return "a stop signal";
    }
}

}  // namespace sdfdem
