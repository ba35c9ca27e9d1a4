#include "solver/run/run_summary.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <vector>

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/sha256.h"
#include "solver/diefill/die_fill_observer.h"
#include "solver/output/build_attributes.h"
#include "solver/run/overlap_record.h"
#include "solver/scenario/coarse_grain.h"

namespace sdfdem {

namespace {

nlohmann::json inputs(const Scenario& scenario, const Simulation& sim, const RunFacts& facts) {
    const double dt = sim.timeStep();
    nlohmann::json grids = nlohmann::json::array();
    for (const HashedFile& g : facts.gridFiles)
        grids.push_back({{"file", g.path.string()}, {"sha256", g.sha256}});
    return {{"time_step", dt},
            {"end_time", scenario.simulation.endTime},
            {"contact_time", sim.contactTime()},
            {"time_step_over_contact_time", dt / sim.contactTime()},
            {"skin", sim.skin()},
            {"threads", scenario.simulation.threads},
            {"ranks", sim.ranks().size()},  // MPI processes; threads are per rank
            {"seed", scenario.simulation.seed},
            {"walls", sim.walls().size()},
            {"restarted_from", facts.restartedFrom.string()},
            {"scenario_sha256", sha256Hex(scenario.text)},
            {"grid_files", grids}};
}

/// The snapshots this process wrote and what they cost; bytes are the snapshot files' sizes.
nlohmann::json snapshotsJson(const OutputSpec& o, const SnapshotCost& c) {
    using C = OutputSpec::Compression;
    const char* compression = o.snapshotCompression == C::On    ? "on"
                              : o.snapshotCompression == C::Off ? "off"
                                                                : "auto";
    return {{"written", c.written},
            {"bytes", c.bytes},
            {"write_s", c.seconds},
            {"compression", compression},
            {"wall_surface_adaptivity", o.wallSurfaceAdaptivity}};
}

nlohmann::json diameterJson(const DiameterSpec& d) {
    switch (d.distribution) {
        case DiameterSpec::Distribution::Fixed:
            return {{"distribution", "fixed"}, {"value", d.value}};
        case DiameterSpec::Distribution::Uniform:
            return {{"distribution", "uniform"}, {"min", d.min}, {"max", d.max}};
        case DiameterSpec::Distribution::Normal:
        case DiameterSpec::Distribution::LogNormal:
            break;
    }
    return {{"distribution",
             d.distribution == DiameterSpec::Distribution::Normal ? "normal" : "lognormal"},
            {"mean", d.mean},
            {"std", d.std},
            {"min", d.min},
            {"max", d.max}};
}

// The coarse-grain ratio of the run's powder, each insertion's two sizes, and the counts of
// the powder's particles the parcels stand for (λ³ each; λ = 1: the same numbers).
nlohmann::json coarseGrainSummary(const Scenario& scenario, const Simulation& sim,
                                  const DieFillObserver* dieFill) {
    const double lambda = runCoarseGrain(scenario);
    nlohmann::json insertions = nlohmann::json::array();
    for (const InsertionSpec& ins : scenario.insertions) {
        insertions.push_back(
            {{"name", ins.name},
             {"material", ins.material},
             {"original_diameter", diameterJson(ins.originalDiameter.value_or(ins.diameter))},
             {"parcel_diameter", diameterJson(ins.diameter)}});
    }
    const double perParcel = lambda * lambda * lambda;
    nlohmann::json out = {
        {"ratio", lambda},
        {"particles_per_parcel", perParcel},
        {"insertions", insertions},
        {"parcels", sim.particleCount()},
        {"original_particles", perParcel * static_cast<double>(sim.particleCount())},
        {"inserted_parcels", sim.insertedCount()},
        {"inserted_original_particles", perParcel * static_cast<double>(sim.insertedCount())}};
    if (dieFill) {
        const MassBalance b = dieFill->job().massBalance(sim);
        out["die_parcels"] = b.inDie;
        out["die_original_particles"] = perParcel * static_cast<double>(b.inDie);
    }
    return out;
}

// What the particles do to each wall at the end (series.csv has it at every row): the force
// and the torque about the wall frame's origin.
nlohmann::json wallLoads(const Simulation& sim) {
    nlohmann::json out = nlohmann::json::array();
    const std::vector<WallLoad>& loads = sim.statistics().wallLoads;
    for (std::size_t w = 0; w < sim.walls().size(); ++w) {
        const WallLoad load = w < loads.size() ? loads[w] : WallLoad{};
        out.push_back({{"name", sim.walls()[w].name},
                       {"force_N", {load.force.x(), load.force.y(), load.force.z()}},
                       {"torque_Nm", {load.torque.x(), load.torque.y(), load.torque.z()}}});
    }
    return out;
}

nlohmann::json finalState(const Simulation& sim, const OverlapRecord& overlaps) {
    const StepStatistics& st = sim.statistics();
    nlohmann::json lostIds = nlohmann::json::array();
    nlohmann::json lostWhere = nlohmann::json::array();
    for (const LostParticle& l : sim.lost()) {
        lostIds.push_back(l.id);
        lostWhere.push_back({{"id", l.id},
                             {"time", l.time},
                             {"position", {l.position.x(), l.position.y(), l.position.z()}}});
    }
    return {{"time", sim.time()},
            {"step", sim.stepCount()},
            {"kinetic_energy", sim.particles().kineticEnergy()},
            {"particles", sim.particleCount()},
            {"inserted", sim.insertedCount()},
            {"lost", sim.lost().size()},
            {"lost_ids", lostIds},
            {"lost_particles", lostWhere},
            {"inside_walls", st.insideWalls},
            {"pair_contacts", st.pairContacts},
            {"wall_contacts", st.wallContacts},
            {"max_overlap_over_r", st.maxOverlapRatio},
            {"max_overlap_over_r_during_run", overlaps.maxOverR()},
            {"wall_loads", wallLoads(sim)},
            {"state_sha256", sim.stateHash()}};
}

nlohmann::json dieFillSummary(const Scenario& scenario, const Simulation& sim,
                              const DieFillObserver& dieFill) {
    const DieFill& job = dieFill.job();
    const MassBalance b = job.massBalance(sim);
    const DieFillState& ds = job.state();
    const std::uint64_t inside = sim.statistics().insideWalls;
    // The frontal projected area at the sample nearest mid-stroke (the figure that compares
    // dies); −1 before the stroke reached its middle.
    const DieFillSample* mid = dieFill.midStrokeSample();
    return {{"phase", phaseName(job.phase())},
            {"shoe_speed", scenario.dieFill.shoeSpeed},
            {"cavity_volume_m3", job.cavityVolume()},
            // The end of pouring (the last insertion, a stream's last batch): settling starts.
            {"pour_end", sim.insertionsPending() ? -1.0 : sim.lastInsertionTime()},
            {"settled_time", ds.settledTime},
            {"stroke_start", ds.strokeStart},
            {"stroke_end", ds.strokeStart >= 0.0 ? ds.strokeStart + scenario.dieFill.stroke /
                                                                        scenario.dieFill.shoeSpeed
                                                 : -1.0},
            {"rest_time", ds.restTime},
            {"projected_area_mid_stroke_m2", mid ? mid->projectedArea : -1.0},
            {"bulk_density", ds.bulkDensity},
            {"die_mass_kg", b.dieMass},
            {"fill_ratio", job.fillRatio(sim)},
            {"mass_balance",
             {{"inserted", b.inserted},
              {"in_die", b.inDie},
              {"in_shoe", b.inShoe},
              {"on_table", b.onTable},
              {"off_table", b.offTable},
              {"lost", b.lost},
              {"elsewhere", b.elsewhere},
              {"inside_walls", inside},
              {"exact", b.exact() && inside == 0}}}};
}

}  // namespace

std::vector<HashedFile> hashGridFiles(const Scenario& scenario) {
    std::vector<HashedFile> files;
    for (const WallSpec& w : scenario.walls) {
        if (w.gridFile.empty()) continue;
        const bool seen = std::any_of(files.begin(), files.end(),
                                      [&](const HashedFile& f) { return f.path == w.gridFile; });
        if (!seen) files.push_back({w.gridFile, sha256OfFile(w.gridFile)});
    }
    return files;
}

nlohmann::json runSummary(const Scenario& scenario, const Simulation& sim, const RunFacts& facts,
                          const OverlapRecord& overlaps, const DieFillObserver* dieFill) {
    const double seconds = facts.loopSeconds;
    const double steps = static_cast<double>(facts.steps);
    nlohmann::json summary;
    summary["scenario"] = {{"file", std::filesystem::absolute(scenario.file).string()},
                           {"name", scenario.simulation.name},
                           {"text", scenario.text}};
    summary["inputs"] = inputs(scenario, sim, facts);
    summary["interrupted"] = facts.interrupted;
    summary["wall_clock_s"] = seconds;
    summary["total_wall_clock_s"] = facts.totalSeconds;
    summary["steps"] = facts.steps;
    summary["particles"] = sim.particleCount();
    summary["steps_per_s"] = seconds > 0 ? steps / seconds : 0.0;
    summary["particle_steps_per_s"] =
        seconds > 0 ? steps * static_cast<double>(sim.particleCount()) / seconds : 0.0;
    summary["neighbour_rebuilds"] = sim.rebuildCount();
    // How evenly the MPI ranks shared the force pass (1 in one process; docs/scaling.md).
    const Simulation::RankLoad load = sim.rankLoad();
    // And what rank 0's collectives moved and how long it spent in them (waiting included).
    const RankTraffic traffic = sim.ranks().traffic();
    const double perStep = steps > 0 ? 1.0 / steps : 0.0;
    summary["rank_load"] = {
        {"ranks", sim.ranks().size()},
        {"mean_imbalance", load.meanImbalance},
        {"max_imbalance", load.maxImbalance},
        {"mean_busy_imbalance", load.meanBusyImbalance},
        {"max_busy_imbalance", load.maxBusyImbalance},
        {"balance_comparisons", load.balanceComparisons},
        {"cuts_by_speed", load.cutsBySpeed},
        {"mean_ghosts_per_rank", load.meanGhosts},
        {"mean_halo_bytes_per_rank_per_step", load.meanHaloBytes},
        {"max_ghosts_per_rank", load.maxGhosts},
        {"collectives_per_step", static_cast<double>(traffic.collectives) * perStep},
        {"bytes_sent_per_step", static_cast<double>(traffic.bytesSent) * perStep},
        {"bytes_received_per_step", static_cast<double>(traffic.bytesReceived) * perStep},
        {"halo_bytes_received_per_step", static_cast<double>(traffic.peerBytesReceived) * perStep},
        {"state_gathers", sim.stateGathers()},
        {"seconds_in_collectives", traffic.seconds},
        {"least_seconds_in_collectives", facts.leastSecondsInCollectives},
        {"share_in_collectives", seconds > 0 ? traffic.seconds / seconds : 0.0}};
    summary["snapshots"] = snapshotsJson(scenario.output, facts.snapshots);
    summary["simd"] = SDFDEM_SIMD_LEVEL;  // the build's SIMD level (cmake/Simd.cmake)
    summary["build"] = buildJson();
    summary["final"] = finalState(sim, overlaps);
    summary["overlap"] = overlaps.toJson();
    if (dieFill) summary["die_fill"] = dieFillSummary(scenario, sim, *dieFill);
    summary["coarse_grain"] = coarseGrainSummary(scenario, sim, dieFill);
    return summary;
}

double leastOverRanks(const RankGroup& ranks, double seconds) {
    std::vector<char> mine(sizeof seconds), all;
    std::memcpy(mine.data(), &seconds, sizeof seconds);
    ranks.allGather(
        mine, all,
        std::vector<std::size_t>(static_cast<std::size_t>(ranks.size()), sizeof seconds));
    double least = seconds;
    for (std::size_t k = 0; k + sizeof seconds <= all.size(); k += sizeof seconds) {
        double s = 0.0;
        std::memcpy(&s, all.data() + k, sizeof s);
        least = std::min(least, s);
    }
    return least;
}

void writeRunSummary(const std::filesystem::path& path, const nlohmann::json& summary) {
    AtomicFile file(path);
    file.write(summary.dump(2) + "\n");
    file.commit();
}

}  // namespace sdfdem
