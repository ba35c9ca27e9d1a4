// `sdfdem sweep`: one die-fill scenario run at several shoe speeds, the fill ratios collected
// in sweep.csv, and the critical-velocity law δ = (v_c/v)^n (Wu, Cocks et al. 2003) fitted.
//
// Each speed runs as its own `sdfdem run` process (HDF5 is not thread-safe, and a process per
// run keeps one failure from taking the others down), as many at once as there are cores,
// each with cores/jobs threads; outputs go to DIR/v_<speed>/.
//
// Example:
//   SweepOptions o;
//   o.scenario = "scenarios/diefill_cylinder.toml";
//   o.speeds = {0.05, 0.1, 0.2, 0.4};
//   o.outputDir = "out/sweep";
//   SweepResult r = runSweep(o, progress);
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/progress.h"
#include "solver/diefill/critical_velocity_fit.h"

namespace sdfdem {

struct SweepOptions {
    std::filesystem::path scenario;
    std::vector<double> speeds;       ///< m/s
    std::filesystem::path outputDir;  ///< empty: out/sweep_<scenario name>
    int jobs = 0;                     ///< runs at once; 0: one per core
    std::optional<double> endTime;    ///< passed to each run
};

struct SweepPoint {
    double speed = 0.0;
    double fillRatio = 0.0;
    double dieMass = 0.0;
    double wallClock = 0.0;
    bool ok = false;
    std::string message;  ///< why a run failed
};

struct SweepResult {
    std::filesystem::path outputDir;
    std::vector<SweepPoint> points;
    std::optional<CriticalVelocityFit> fit;
};

SweepResult runSweep(const SweepOptions& options, Progress& progress);

/// "0.05,0.1,0.2" → speeds; throws UsageError naming `flag`.
std::vector<double> parseSpeeds(const std::string& text, const std::string& flag);

}  // namespace sdfdem
