#include "solver/run/run_report.h"

#include <cstdio>
#include <string>

#include "core/error.h"
#include "core/stop_signal.h"

namespace sdfdem {

int runExitCode(const RunResult& r) {
    if (r.leak) return exit_code::kBadData;
    return r.interrupted ? stopExitCode() : exit_code::kOk;
}

int reportRunEnd(const RunResult& r, bool quiet) {
    const std::string stopped = std::string("stopped by ") + stopSignalName(stopSignal());
    if (!quiet)
        std::printf("%s %llu steps in %.1f s; results in %s\n",
                    r.interrupted ? (stopped + " after").c_str() : "done:",
                    static_cast<unsigned long long>(r.steps), r.wallClockSeconds,
                    r.outputDir.string().c_str());
    if (r.leak) {
        std::fprintf(stderr,
                     "sdfdem: the mass balance failed or particles entered a wall; the "
                     "results are not trustworthy (exit 1)\n");
        return exit_code::kBadData;
    }
    if (r.interrupted) {
        std::fprintf(stderr, "sdfdem: %s; continue with: sdfdem run --restart %s\n",
                     stopped.c_str(), (r.outputDir / "checkpoint.h5").string().c_str());
        return stopExitCode();
    }
    return exit_code::kOk;
}

}  // namespace sdfdem
