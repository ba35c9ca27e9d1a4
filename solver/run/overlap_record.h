// The largest overlaps of a whole run, and where they happened: per phase of the job (a die
// fill's settle, stroke and rest; "run" otherwise) and per kind of contact, each with the
// particle, its partner, the time and the position, so that a user can find that contact in
// the snapshots. Also counts the steps whose largest overlap exceeds 1 % of a diameter, the
// limit a stiffness choice should keep (docs/diefill.md).
//
// Example:
//   OverlapRecord overlaps;
//   while (...) { sim.step(); overlaps.observe(sim, "stroke", wallNames); }
//   summary["overlap"] = overlaps.toJson();
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sdfdem {

class Simulation;

class OverlapRecord {
  public:
    /// δ / r above which a contact's overlap exceeds 1 % of the particle's diameter.
    static constexpr double kLimitOverR = 0.02;

    /// Takes the statistics of the simulation's last force evaluation.
    void observe(const Simulation& sim, const std::string& phase,
                 const std::vector<std::string>& wallNames);

    /// The largest δ / r seen, over all phases and kinds (0 before any contact).
    double maxOverR() const { return max_; }
    std::uint64_t stepsOverLimit() const { return stepsOverLimit_; }

    /// {"limit_over_r", "steps_over_limit", "max_over_r", "worst": {...},
    ///  "by_phase": {phase: {"particle_particle": {...}, "particle_wall": {...}}}}.
    nlohmann::json toJson() const;

    /// ", particle 17 against the wall shoe at t = 0.4121 s (stroke)" for the worst one.
    std::string describeWorst() const;

  private:
    struct Phase {
        nlohmann::json pair, wall;
        double pairMax = -1.0, wallMax = -1.0;
    };
    std::map<std::string, Phase> phases_;
    std::vector<std::string> order_;  ///< phases in the order they were first seen
    nlohmann::json worst_;
    double max_ = 0.0;
    std::uint64_t stepsOverLimit_ = 0;
};

}  // namespace sdfdem
