#include "solver/diefill/die_fill_observer.h"

#include <cmath>

#include <fmt/format.h>

#include "core/output_paths.h"
#include "solver/diefill/die_fill_fields.h"
#include "solver/diefill/die_fill_pictures.h"
#include "solver/scenario/coarse_grain.h"

namespace sdfdem {

DieFillObserver::DieFillObserver(const Scenario& scenario, Simulation& sim,
                                 std::filesystem::path outputDir, const DieFillState* restored,
                                 double restoredTime, bool writes)
    : job_(scenario, sim),
      name_(scenario.simulation.name),
      dir_(std::move(outputDir)),
      images_(dir_ / "images"),
      strokeViews_(scenario.dieFill.frontViews),
      strokeDuration_(scenario.dieFill.stroke / scenario.dieFill.shoeSpeed),
      measureInterval_(scenario.dieFill.measureInterval),
      writes_(writes) {
    if (restored) {
        job_.restore(*restored, sim);
        record_ = DieFillRecord::read(dir_ / "diefill.h5", restoredTime);
    }
    record_.setCoarseGrain(runCoarseGrain(scenario));
    if (!restored) return;
    // The stroke's front views already drawn before the checkpoint.
    const double strokeStart = job_.state().strokeStart;
    if (strokeStart >= 0.0)
        while (strokeViewsShown_ < strokeViews_.size() &&
               restoredTime > strokeStart + strokeViews_[strokeViewsShown_] * strokeDuration_)
            ++strokeViewsShown_;
}

void DieFillObserver::afterStep(Simulation& sim) {
    const DieFillPhase before = job_.phase();
    job_.afterStep(sim);
    const DieFillPhase now = job_.phase();
    const DieFillState& ds = job_.state();
    if (before == DieFillPhase::Settle && now == DieFillPhase::Stroke)
        frontView(sim, "settled, the stroke starts");
    while (now == DieFillPhase::Stroke && strokeViewsShown_ < strokeViews_.size() &&
           sim.time() >= ds.strokeStart + strokeViews_[strokeViewsShown_] * strokeDuration_) {
        const double f = strokeViews_[strokeViewsShown_++];
        frontView(sim, f == 0.5 ? std::string("mid-stroke")
                                : fmt::format("{:.0f} % of the stroke", 100.0 * f));
    }
    if (before == DieFillPhase::Stroke && now == DieFillPhase::Rest)
        frontView(sim, "the stroke ends");
}

std::string DieFillObserver::measure(const Simulation& sim) {
    DieFillSample sample;
    sample.time = sim.time();
    sample.fillRatio = job_.fillRatio(sim);
    sample.dieMass = job_.massBalance(sim).dieMass;
    sample.shoeX = sim.wallKinematics(job_.shoeWall()).pose.translation.x();
    sample.velocity = frontVelocityField(job_, sim, meanDiameter(sim.particles()));
    sample.projectedArea = frontProjectedArea(job_, sim, &sample.profile);
    record_.add(std::move(sample));
    return job_.seriesValues(sim);
}

void DieFillObserver::saveRecord() const {
    if (!writes_) return;
    record_.write(dir_ / "diefill.h5");
}

void DieFillObserver::finish(Simulation& sim) {
    sim.shareState();
    if (!writes_) return;
    FillMaps maps = computeFillMaps(job_, sim, 0.5 * meanDiameter(sim.particles()));
    createOutputDirectory(images_, "-o");
    writeFillMapPictures(maps, name_, images_);
    record_.setFillMaps(std::move(maps));
    writeDieFillPlots(record_, job_, name_, images_);
    if (const DieFillSample* mid = midStrokeSample())
        writeVelocityFieldPicture(
            mid->velocity,
            fmt::format("{}: velocity at the shoe's front wall, mid-stroke (t = {:.3f} s)", name_,
                        mid->time),
            images_ / "piv_midstroke.png");
    frontView(sim, job_.done() ? "the die's powder at rest" : "the end");
}

const DieFillSample* DieFillObserver::midStrokeSample() const {
    const DieFillState& ds = job_.state();
    if (ds.strokeStart < 0.0) return nullptr;
    const double mid = ds.strokeStart + 0.5 * strokeDuration_;
    const DieFillSample* best = nullptr;
    for (const DieFillSample& s : record_.samples())
        if (!best || std::abs(s.time - mid) < std::abs(best->time - mid)) best = &s;
    return best && std::abs(best->time - mid) <= measureInterval_ ? best : nullptr;
}

bool DieFillObserver::leaked(const Simulation& sim) const {
    return !job_.massBalance(sim).exact() || sim.statistics().insideWalls > 0;
}

void DieFillObserver::frontView(Simulation& sim, const std::string& label) const {
    sim.shareState();
    if (!writes_) return;
    createOutputDirectory(images_, "-o");
    writeFrontView(job_, sim, fmt::format("{}: {} (t = {:.3f} s)", name_, label, sim.time()),
                   images_ / fmt::format("front_{:.3f}s.png", sim.time()));
}

}  // namespace sdfdem
