#include "solver/run/overlap_record.h"

#include <fmt/format.h>

#include "solver/engine/simulation.h"

namespace sdfdem {

namespace {

nlohmann::json describeContact(const Simulation& sim, const OverlapExtreme& e, bool wall,
                               const std::string& phase,
                               const std::vector<std::string>& wallNames) {
    // The overlap's particle as the statistics brought it, not particles() (a pass over all)
    // or particleAt() (on ranks a collective): a new largest overlap can come every step.
    const Simulation::ParticleAt a = sim.maxOverlapParticle(wall);
    nlohmann::json j = {{"over_r", e.ratio},
                        {"time", sim.time()},
                        {"phase", phase},
                        {"particle_id", a.id},
                        {"position", {a.position.x(), a.position.y(), a.position.z()}},
                        {"speed", a.velocity.norm()}};
    if (wall)
        j["with_wall"] =
            e.other < wallNames.size() ? wallNames[e.other] : fmt::format("#{}", e.other);
    else
        j["with_particle_id"] = sim.particleId(e.other);
    return j;
}

}  // namespace

void OverlapRecord::observe(const Simulation& sim, const std::string& phase,
                            const std::vector<std::string>& wallNames) {
    const StepStatistics& st = sim.statistics();
    auto it = phases_.find(phase);
    if (it == phases_.end()) {
        it = phases_.emplace(phase, Phase{}).first;
        order_.push_back(phase);
    }
    Phase& p = it->second;
    if (st.maxOverlapRatio > kLimitOverR) ++stepsOverLimit_;
    auto take = [&](const OverlapExtreme& e, bool wall, double& best, nlohmann::json& where) {
        if (e.slot == OverlapExtreme::kNoSlot || !(e.ratio > best)) return;
        best = e.ratio;
        where = describeContact(sim, e, wall, phase, wallNames);
        if (e.ratio > max_) {
            max_ = e.ratio;
            worst_ = where;
        }
    };
    take(st.maxPairOverlap, false, p.pairMax, p.pair);
    take(st.maxWallOverlap, true, p.wallMax, p.wall);
}

nlohmann::json OverlapRecord::toJson() const {
    nlohmann::json byPhase = nlohmann::json::object();
    for (const std::string& name : order_) {
        const Phase& p = phases_.at(name);
        byPhase[name] = {{"particle_particle", p.pair}, {"particle_wall", p.wall}};
    }
    return {{"limit_over_r", kLimitOverR},
            {"steps_over_limit", stepsOverLimit_},
            {"max_over_r", max_},
            {"worst", worst_},
            {"by_phase", byPhase}};
}

std::string OverlapRecord::describeWorst() const {
    if (worst_.is_null()) return "";
    const std::string partner =
        worst_.contains("with_wall")
            ? fmt::format("the wall {}", worst_["with_wall"].get<std::string>())
            : fmt::format("particle {}", worst_["with_particle_id"].get<std::uint64_t>());
    return fmt::format(", particle {} against {} at t = {:.4f} s ({})",
                       worst_["particle_id"].get<std::uint64_t>(), partner,
                       worst_["time"].get<double>(), worst_["phase"].get<std::string>());
}

}  // namespace sdfdem
