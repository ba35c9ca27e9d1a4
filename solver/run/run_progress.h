// The progress text of a run: the lines that open it, the live detail of its step loop, and the
// lines that close it.
//
// The detail (the progress bar's text, and in Lines mode — output not a terminal — a line every
// 10 s) gives the simulated time, the rate in steps/s, and the time left: the ETA to end_time,
// or for a die fill, which ends on criteria and not at end_time (a ceiling), what it waits for
// and during the stroke how long until the shoe stops.
//
// Example:
//   reportRunStart(progress, scenario, sim);
//   StepLoopProgress loop(progress, scenario.simulation.name, sim, endStep);
//   while (sim.stepCount() < endStep) {
//       sim.step();
//       loop.afterStep(sim, nullptr);   // "t = 0.1234 s  5321 steps/s  ETA 3m05s"
//   }
//   const double seconds = loop.finish();
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "core/progress.h"
#include "solver/engine/simulation.h"

namespace sdfdem {

class DieFillObserver;
class OverlapRecord;

class StepLoopProgress {
  public:
    /// Begins the "simulate" stage of `progress`, for the steps from sim's up to `endStep`.
    StepLoopProgress(Progress& progress, std::string name, const Simulation& sim,
                     std::uint64_t endStep);

    /// After each step: advances the stage by one; at most every 500 ms, the detail.
    /// @param dieFill  the die fill's observer, or null for a run to end_time
    void afterStep(const Simulation& sim, const DieFillObserver* dieFill);

    /// Ends the stage. @return the wall-clock seconds since the loop began
    double finish();

  private:
    using Clock = std::chrono::steady_clock;
    std::string detail(const Simulation& sim, const DieFillObserver* dieFill, double rate) const;

    Progress& progress_;
    std::string name_;
    std::uint64_t firstStep_, endStep_;
    Clock::time_point start_, lastLog_;
};

/// "name: 1200 particles, 3 walls, dt = 1e-06 s = t_c/22.0, skin 0.1 mm, until t = 2 s".
void reportRunStart(Progress& progress, const Scenario& scenario, const Simulation& sim);

/// The cavity's free volume and the shoe's speed and stroke.
void reportDieFillStart(Progress& progress, const Scenario& scenario,
                        const DieFillObserver& dieFill);

/// For a die fill: δ, the mass balance (and whether it leaked) and the largest overlap of the
/// run; for any run, how many particles left the domain.
void reportRunEnd(Progress& progress, const Simulation& sim, const DieFillObserver* dieFill,
                  const OverlapRecord& overlaps);

/// "42s", "3m05s", "2h07m"; "?" when not finite.
std::string formatDuration(double seconds);

}  // namespace sdfdem
