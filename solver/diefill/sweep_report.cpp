#include "solver/diefill/sweep_report.h"

#include <fmt/format.h>

#include "core/error.h"

namespace sdfdem {

void printSweepReport(const SweepResult& r, std::FILE* out) {
    std::fprintf(out, "shoe speed (m/s)  fill ratio\n");
    for (const SweepPoint& p : r.points)
        std::fprintf(out, "%16.4g  %s\n", p.speed,
                     p.ok ? fmt::format("{:.4f}", p.fillRatio).c_str() : "failed");
    if (r.fit) {
        std::fprintf(out, "%s\n", r.fit->message.c_str());
        if (r.fit->ok())
            std::fprintf(out, "critical velocity v_c = %.4g ± %.2g m/s, exponent n = %.3g ± %.2g\n",
                         r.fit->vc, r.fit->vcStdError, r.fit->n, r.fit->nStdError);
    } else {
        std::fprintf(out, "fewer than 3 successful runs: no fit\n");
    }
    std::fprintf(out, "results in %s (sweep.csv)\n", r.outputDir.string().c_str());
}

int sweepExitCode(const SweepResult& r) {
    for (const SweepPoint& p : r.points)
        if (!p.ok) return exit_code::kBadData;
    return exit_code::kOk;
}

}  // namespace sdfdem
