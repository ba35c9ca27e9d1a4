#include "solver/run/run_progress.h"

#include <cmath>

#include <fmt/format.h>

#include "solver/diefill/die_fill_observer.h"
#include "solver/run/overlap_record.h"
#include "solver/scenario/coarse_grain.h"

namespace sdfdem {

std::string formatDuration(double s) {
    if (!std::isfinite(s)) return "?";
    if (s < 60) return fmt::format("{:.0f}s", s);
    if (s < 3600) return fmt::format("{:.0f}m{:02.0f}s", std::floor(s / 60), std::fmod(s, 60));
    return fmt::format("{:.0f}h{:02.0f}m", std::floor(s / 3600), std::fmod(s / 60, 60));
}

StepLoopProgress::StepLoopProgress(Progress& progress, std::string name, const Simulation& sim,
                                   std::uint64_t endStep)
    : progress_(progress), name_(std::move(name)), firstStep_(sim.stepCount()), endStep_(endStep) {
    progress_.beginStage("simulate", endStep_ > firstStep_ ? endStep_ - firstStep_ : 0);
    start_ = Clock::now();
    lastLog_ = start_;
}

void StepLoopProgress::afterStep(const Simulation& sim, const DieFillObserver* dieFill) {
    progress_.advance(1);
    const auto now = Clock::now();
    if (now - lastLog_ <= std::chrono::milliseconds(500)) return;
    const double elapsed = std::chrono::duration<double>(now - start_).count();
    const double rate = static_cast<double>(sim.stepCount() - firstStep_) / elapsed;
    const std::string text = detail(sim, dieFill, rate);
    progress_.setDetail(text);
    if (progress_.mode() == Progress::Mode::Lines && now - lastLog_ > std::chrono::seconds(10)) {
        progress_.message(fmt::format("{}: {}", name_, text));
        lastLog_ = now;
    } else if (progress_.mode() != Progress::Mode::Lines) {
        lastLog_ = now;
    }
}

double StepLoopProgress::finish() {
    progress_.endStage();
    return std::chrono::duration<double>(Clock::now() - start_).count();
}

std::string StepLoopProgress::detail(const Simulation& sim, const DieFillObserver* dieFill,
                                     double rate) const {
    std::string text = fmt::format("t = {:.4g} s  {:.0f} steps/s  ", sim.time(), rate);
    if (!dieFill) {
        const double eta = static_cast<double>(endStep_ - sim.stepCount()) / rate;
        return text + "ETA " + formatDuration(eta);
    }
    switch (dieFill->job().phase()) {
        case DieFillPhase::Settle:
            return text + "pour and settle";
        case DieFillPhase::Stroke: {
            const double duration = dieFill->strokeDuration();
            const double left = dieFill->job().state().strokeStart + duration - sim.time();
            return text + fmt::format("stroke {:.0f} %, its end in {}",
                                      100.0 * (1.0 - left / duration),
                                      formatDuration(left / sim.timeStep() / rate));
        }
        default:
            return text + "the die's powder coming to rest";
    }
}

void reportRunStart(Progress& progress, const Scenario& scenario, const Simulation& sim) {
    // Coarse-grained: say so, and what the parcels stand for.
    const double lambda = runCoarseGrain(scenario);
    const std::string what = lambda == 1.0
                                 ? "particles"
                                 : fmt::format(
                                       "parcels (coarse grain {:.4g}: each stands for {:.4g} "
                                       "particles of the powder)",
                                       lambda, lambda * lambda * lambda);
    progress.message(fmt::format(
        "{}: {} {}, {} walls, dt = {:.3g} s = t_c/{:.1f}, skin {:.3g} mm, until t = {:.4g} s",
        scenario.simulation.name, sim.particleCount(), what, sim.walls().size(), sim.timeStep(),
        sim.contactTime() / sim.timeStep(), sim.skin() * 1e3, scenario.simulation.endTime));
}

void reportDieFillStart(Progress& progress, const Scenario& scenario,
                        const DieFillObserver& dieFill) {
    progress.message(fmt::format(
        "die fill: cavity of wall '{}' holds {:.1f} mm³ of free "
        "space (from its grid); shoe '{}' at {:.3g} m/s over {:.1f} mm",
        scenario.dieFill.dieWall, dieFill.job().cavityVolume() * 1e9, scenario.dieFill.shoeWall,
        scenario.dieFill.shoeSpeed, scenario.dieFill.stroke * 1e3));
}

void reportRunEnd(Progress& progress, const Simulation& sim, const DieFillObserver* dieFill,
                  const OverlapRecord& overlaps) {
    if (dieFill) {
        const DieFill& job = dieFill->job();
        const MassBalance b = job.massBalance(sim);
        const std::uint64_t inside = sim.statistics().insideWalls;
        progress.message(fmt::format(
            "die fill: δ = {:.3f} (die {:.4g} g, cavity {:.1f} mm³, bulk density {:.0f} kg/m³); "
            "phase {}",
            job.fillRatio(sim), b.dieMass * 1e3, job.cavityVolume() * 1e9, job.state().bulkDensity,
            phaseName(job.phase())));
        progress.message(fmt::format(
            "mass balance: inserted {} = shoe {} + table {} + die {} + off the table {} + lost "
            "{}{}; inside walls {}{}",
            b.inserted, b.inShoe, b.onTable, b.inDie, b.offTable, b.lost,
            b.elsewhere ? fmt::format(" + elsewhere {}", b.elsewhere) : "", inside,
            dieFill->leaked(sim) ? "  — LEAK: the run failed" : "  (exact)"));
        progress.message(fmt::format(
            "largest overlap during the run: {:.2f} % of the diameter{}; {} steps above 1 %",
            50.0 * overlaps.maxOverR(), overlaps.describeWorst(), overlaps.stepsOverLimit()));
    }
    if (!sim.lost().empty())
        progress.message(
            fmt::format("{} particles left the domain (ids in summary.json)", sim.lost().size()));
}

}  // namespace sdfdem
