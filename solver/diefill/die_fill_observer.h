// What a run does for its die fill around the steps: advances the job's phases after each step
// (die_fill.h), films the front views an experimenter's high-speed camera would keep, measures
// a sample for diefill.h5 with every series row, and at the end draws the fill maps and plots.
//
// The front views: the settled powder as the stroke starts, the stroke's `front_views`
// fractions (0.5 is "mid-stroke"), the stroke's end, and the end of the run, each
// images/front_<t>.png named by its time. A restart skips the fractions its stroke has passed.
//
// Example:
//   DieFillObserver fill(scenario, sim, "out/diefill_cylinder", nullptr, 0.0);  // a fresh run
//   series.append(sim, fill.measure(sim));
//   while (!fill.done()) {
//       sim.step();
//       fill.afterStep(sim);
//       if (seriesDue) series.append(sim, fill.measure(sim));
//   }
//   fill.finish(sim);
//   fill.saveRecord();    // diefill.h5, with the fill maps
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "solver/diefill/die_fill.h"
#include "solver/diefill/die_fill_record.h"

namespace sdfdem {

class DieFillObserver {
  public:
    /// Integrates the cavity volume (DieFill's constructor); a restart also restores the job's
    /// phase (restarting the shoe's motion) and reads back what diefill.h5 recorded up to now.
    /// Made before the simulation is initialised or restored: the shoe's motion is part of the
    /// state a restore rebuilds the neighbour lists with.
    /// @param scenario      a scenario with a [die_fill] section
    /// @param sim           constructed, not yet initialised or restored
    /// @param outputDir     the run's directory: diefill.h5 and images/ go there
    /// @param restored      the checkpoint's die-fill state; null for a fresh run
    /// @param restoredTime  s, the checkpoint's time (used when `restored` is given)
    /// @param writes        false on the ranks of an MPI run but rank 0: the phases advance,
    ///                      but no picture or record is written
    DieFillObserver(const Scenario& scenario, Simulation& sim, std::filesystem::path outputDir,
                    const DieFillState* restored, double restoredTime, bool writes = true);

    /// After each step: the job's phases, and the front views that became due.
    void afterStep(Simulation& sim);
    bool done() const { return job_.done(); }
    /// "settle", "stroke", "rest" or "done": the phase the next step belongs to.
    std::string phaseLabel() const { return phaseName(job_.phase()); }

    /// The columns this job adds to series.csv (DieFill::seriesHeader()).
    static const char* seriesHeader() { return DieFill::seriesHeader(); }
    /// Measures a sample for diefill.h5 (fill ratio, die mass, the shoe's position, the velocity
    /// field at its front wall, the projected area and profile) and returns the series columns.
    std::string measure(const Simulation& sim);
    /// Writes diefill.h5 (atomically), with everything recorded so far.
    void saveRecord() const;

    /// The end of a run that was not interrupted: the fill maps (into the record, which
    /// saveRecord() then writes), their pictures, fill_ratio.png, projected_area.png, the velocity
    /// field nearest mid-stroke (piv_midstroke.png) and the last front view. On every rank: it
    /// shares the state (a collective) and only the rank that writes goes on.
    void finish(Simulation& sim);

    const DieFill& job() const { return job_; }
    /// How long the shoe moves: stroke / shoe speed, s.
    double strokeDuration() const { return strokeDuration_; }
    /// The sample nearest mid-stroke, when the stroke got there and a sample is within one
    /// measure interval of it; null otherwise.
    const DieFillSample* midStrokeSample() const;
    /// The run failed: the mass balance does not add up, or particles are inside walls.
    bool leaked(const Simulation& sim) const;

  private:
    /// Draws a front view; on every rank, which share the state for it (a collective).
    void frontView(Simulation& sim, const std::string& label) const;

    DieFill job_;
    DieFillRecord record_;
    std::string name_;  ///< the scenario's name, in the pictures' titles
    std::filesystem::path dir_, images_;
    std::vector<double> strokeViews_;  ///< fractions of the stroke with a front view
    std::size_t strokeViewsShown_ = 0;
    double strokeDuration_ = 0.0;
    double measureInterval_ = 0.0;
    bool writes_ = true;
};

}  // namespace sdfdem
