#include "solver/run/run_job.h"

#include <chrono>
#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/atomic_file.h"
#include "core/error.h"
#include "sdfgrid/grid_validation.h"
#include "solver/run/checkpoint.h"
#include "solver/diefill/die_fill.h"
#include "solver/diefill/die_fill_pictures.h"
#include "solver/diefill/die_fill_record.h"
#include "solver/run/overlap_record.h"
#include "solver/output/series_file.h"
#include "solver/engine/simulation.h"
#include "solver/output/snapshot_file.h"

namespace sdfdem {

namespace {

std::array<double, 16> poseMatrix(const RigidPose& p) {
    std::array<double, 16> m{};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) m[4 * r + c] = p.rotation(r, c);
        m[4 * r + 3] = p.translation[r];
    }
    m[15] = 1.0;
    return m;
}

SnapshotFrame makeFrame(const Simulation& sim) {
    SnapshotFrame f;
    f.time = sim.time();
    f.step = sim.stepCount();
    const Particles& p = sim.particles();
    for (std::size_t k = 0; k < p.size(); ++k) {
        for (int c = 0; c < 3; ++c) {
            f.position.push_back(p.position[k][c]);
            f.velocity.push_back(p.velocity[k][c]);
            f.angularVelocity.push_back(p.angularVelocity[k][c]);
        }
    }
    f.radius = p.radius;
    f.id = p.id;
    f.material = p.material;
    for (std::size_t w = 0; w < sim.walls().size(); ++w)
        f.walls.push_back({sim.walls()[w].name, poseMatrix(sim.wallKinematics(w).pose)});
    return f;
}

NamedWallSurfaces wallSurfaces(const Scenario& s) {
    NamedWallSurfaces out;
    if (!s.output.wallSurfaces) return out;
    const double size = 0.5 * std::sqrt(std::pow(s.domain.max[0] - s.domain.min[0], 2) +
                                        std::pow(s.domain.max[1] - s.domain.min[1], 2) +
                                        std::pow(s.domain.max[2] - s.domain.min[2], 2));
    for (const WallSpec& w : s.walls) {
        if (w.kind == WallSpec::Kind::Plane) {
            out.emplace_back(w.name, planeSurface(w.planePoint, w.planeNormal, size));
        } else {
            WallGrid grid = loadWallGrid(w.gridFile, w.gridName);
            out.emplace_back(w.name, extractWallSurface(*grid.grid));
        }
    }
    return out;
}

std::string formatDuration(double s) {
    if (!std::isfinite(s)) return "?";
    if (s < 60) return fmt::format("{:.0f}s", s);
    if (s < 3600) return fmt::format("{:.0f}m{:02.0f}s", std::floor(s / 60), std::fmod(s, 60));
    return fmt::format("{:.0f}h{:02.0f}m", std::floor(s / 3600), std::fmod(s / 60, 60));
}

/// The output files a run writes, removed before a fresh run so nothing stale is mixed in.
void clearPreviousRun(const std::filesystem::path& dir) {
    for (const char* name : {"snapshots.h5", "snapshots.xdmf", "walls.h5", "series.csv",
                             "summary.json", "checkpoint.h5", "diefill.h5"})
        std::filesystem::remove(dir / name);
    std::filesystem::remove_all(dir / "snapshots");
    // The pictures of an earlier run, whose front views are named by their times and would
    // otherwise stand beside the new ones; anything else in images/ is left alone.
    std::error_code ec;
    const std::filesystem::path images = dir / "images";
    if (std::filesystem::is_directory(images, ec)) {
        std::vector<std::filesystem::path> ours;
        for (const auto& e : std::filesystem::directory_iterator(images, ec)) {
            const std::string name = e.path().filename().string();
            const bool png = e.path().extension() == ".png";
            if (png && (name.rfind("front_", 0) == 0 || name.rfind("fill_map_", 0) == 0 ||
                        name == "piv_midstroke.png" || name == "fill_ratio.png" ||
                        name == "projected_area.png"))
                ours.push_back(e.path());
        }
        for (const auto& p : ours) std::filesystem::remove(p, ec);
    }
}

}  // namespace

RunResult runScenario(const RunOptions& options, Progress& progress) {
    const auto wallStart = std::chrono::steady_clock::now();
    auto warn = [&](const std::string& w) { progress.message("warning: " + w); };

    // 1. Everything that can be wrong with the input, before any output exists.
    Scenario scenario;
    std::optional<Checkpoint> checkpoint;
    if (!options.restart.empty()) {
        checkpoint = readCheckpoint(options.restart);
        scenario = parseScenario(checkpoint->scenarioText, checkpoint->scenarioFile);
        scenario.file = checkpoint->scenarioFile;
    } else {
        scenario = loadScenarioFile(options.scenario);
    }
    if (options.threads >= 0) scenario.simulation.threads = options.threads;
    // A restart goes on to the end the interrupted run was heading for, unless told otherwise.
    if (checkpoint) scenario.simulation.endTime = checkpoint->endTime;
    if (options.endTime) {
        if (!(*options.endTime > 0.0))
            throw UsageError(fmt::format("--end-time {} must be > 0", *options.endTime));
        scenario.simulation.endTime = *options.endTime;
    }
    if (options.shoeSpeed) {
        if (!scenario.dieFill.enabled)
            throw UsageError(
                fmt::format("--shoe-speed: {} has no [die_fill] section", scenario.file.string()));
        if (!(*options.shoeSpeed > 0.0))
            throw UsageError(fmt::format("--shoe-speed {} must be > 0 (m/s)", *options.shoeSpeed));
        scenario.dieFill.shoeSpeed = *options.shoeSpeed;
    }
    std::filesystem::path dir = options.outputDir;
    if (dir.empty())
        dir = checkpoint ? options.restart.parent_path()
                         : std::filesystem::path("out") / scenario.simulation.name;

    Simulation sim(scenario, warn);
    if (checkpoint) {
        if (checkpoint->state.insertionDone.size() != scenario.insertions.size())
            throw InputError(
                fmt::format("{}: the checkpoint's scenario has {} insertions, its "
                            "state {}",
                            options.restart.string(), scenario.insertions.size(),
                            checkpoint->state.insertionDone.size()));
        sim.restore(checkpoint->state);
    } else {
        progress.beginStage("insert", 1);
        sim.initialize();
        progress.endStage();
    }
    std::optional<DieFill> dieFill;
    if (scenario.dieFill.enabled) {
        progress.beginStage("cavity volume", 1);
        dieFill.emplace(scenario, sim);
        progress.endStage();
        if (checkpoint) dieFill->restore(checkpoint->dieFill, sim);
        progress.message(fmt::format(
            "die fill: cavity of wall '{}' holds {:.1f} mm³ of free "
            "space (from its grid); shoe '{}' at {:.3g} m/s over {:.1f} mm",
            scenario.dieFill.dieWall, dieFill->cavityVolume() * 1e9, scenario.dieFill.shoeWall,
            scenario.dieFill.shoeSpeed, scenario.dieFill.stroke * 1e3));
    }
    const std::string extraHeader = dieFill ? DieFill::seriesHeader() : "";
    DieFillRecord record;
    if (dieFill && checkpoint) record = DieFillRecord::read(dir / "diefill.h5", sim.time());
    // A series row of a die fill also records its fields (diefill.h5).
    auto extraValues = [&] {
        if (!dieFill) return std::string();
        DieFillSample sample;
        sample.time = sim.time();
        sample.fillRatio = dieFill->fillRatio(sim);
        sample.dieMass = dieFill->massBalance(sim).dieMass;
        sample.shoeX = sim.wallKinematics(dieFill->shoeWall()).pose.translation.x();
        sample.velocity = frontVelocityField(*dieFill, sim, meanDiameter(sim.particles()));
        sample.projectedArea = frontProjectedArea(*dieFill, sim, &sample.profile);
        record.add(std::move(sample));
        return dieFill->seriesValues(sim);
    };
    progress.message(fmt::format(
        "{}: {} particles, {} walls, dt = {:.3g} s = t_c/{:.1f}, skin {:.3g} mm, until t = {:.4g} "
        "s",
        scenario.simulation.name, sim.particles().size(), sim.walls().size(), sim.timeStep(),
        sim.contactTime() / sim.timeStep(), sim.skin() * 1e3, scenario.simulation.endTime));

    // 2. Outputs.
    std::filesystem::create_directories(dir);
    checkWritableDestination(dir / "summary.json", "-o");
    OutputCounters counters = checkpoint ? checkpoint->counters : OutputCounters{};
    const NamedWallSurfaces surfaces = wallSurfaces(scenario);
    std::optional<SnapshotWriter> snapshots;
    std::optional<SeriesFile> series;
    if (checkpoint) {
        snapshots.emplace(SnapshotWriter::resume(dir, sim.time(), sim.stepCount(), surfaces,
                                                 sim.contactTable().names()));
        series.emplace(SeriesFile::resume(dir / "series.csv", sim.stepCount(), extraHeader));
    } else {
        clearPreviousRun(dir);
        snapshots.emplace(dir, surfaces, sim.contactTable().names());
        series.emplace(SeriesFile::create(dir / "series.csv", extraHeader));
    }
    OutputSpec out = scenario.output;
    if (dieFill && out.seriesInterval <= 0.0) out.seriesInterval = scenario.dieFill.measureInterval;
    const double dt = sim.timeStep();
    // Output times are k · interval, reached by the first step at or past them.
    auto due = [&](double interval, std::uint64_t k) {
        return sim.time() >= static_cast<double>(k) * interval - 0.5 * dt;
    };
    auto writeSnapshot = [&] {
        snapshots->write(makeFrame(sim));
        counters.lastSnapshotStep = sim.stepCount();
    };
    auto saveCheckpoint = [&] {
        if (dieFill) record.write(dir / "diefill.h5");
        writeCheckpoint(dir / "checkpoint.h5",
                        {sim.state(), counters, scenario.simulation.endTime,
                         dieFill ? dieFill->state() : DieFillState{},
                         std::filesystem::absolute(scenario.file), scenario.text});
    };
    if (!checkpoint) {
        series->append(sim, extraValues());
        counters.nextSeries = 1;
        writeSnapshot();
        counters.nextSnapshot = 1;
    }

    // 3. The step loop.
    const double endTime = scenario.simulation.endTime;
    const std::uint64_t endStep = static_cast<std::uint64_t>(std::llround(endTime / dt));
    const std::uint64_t firstStep = sim.stepCount();
    const std::uint64_t seriesEvery = 100;
    bool interrupted = false;
    progress.beginStage("simulate", endStep > firstStep ? endStep - firstStep : 0);
    const auto loopStart = std::chrono::steady_clock::now();
    auto lastLog = loopStart;
    // Front views at the moments an experimenter films: the settled powder, mid-stroke (the
    // shoe over the die), the end of the stroke, and the end.
    const std::filesystem::path images = dir / "images";
    auto frontView = [&](const std::string& label) {
        std::filesystem::create_directories(images);
        writeFrontView(
            *dieFill, sim,
            fmt::format("{}: {} (t = {:.3f} s)", scenario.simulation.name, label, sim.time()),
            images / fmt::format("front_{:.3f}s.png", sim.time()));
    };
    // The stroke's front views (fractions of it) already drawn; a restart skips those passed.
    const double strokeDuration = scenario.dieFill.stroke / scenario.dieFill.shoeSpeed;
    std::size_t strokeViewsShown = 0;
    const std::vector<double>& strokeViews = scenario.dieFill.frontViews;
    if (dieFill && dieFill->state().strokeStart >= 0.0)
        while (strokeViewsShown < strokeViews.size() &&
               sim.time() >
                   dieFill->state().strokeStart + strokeViews[strokeViewsShown] * strokeDuration)
            ++strokeViewsShown;
    // The largest overlap of the whole run (since this process started), against the ≤ 1 % of
    // the diameter a stiffness choice should keep.
    // Where and when it happened goes into summary.json, so a user can look at that contact.
    OverlapRecord overlaps;
    std::vector<std::string> wallNames;
    for (const WallSpec& w : scenario.walls) wallNames.push_back(w.name);
    auto phaseLabel = [&]() -> std::string {
        return dieFill ? phaseName(dieFill->phase()) : "run";
    };
    while (sim.stepCount() < endStep && !(dieFill && dieFill->done())) {
        const std::string phase = phaseLabel();  // the phase this step belongs to
        sim.step();
        overlaps.observe(sim, phase, wallNames);
        if (dieFill) {
            const DieFillPhase before = dieFill->phase();
            dieFill->afterStep(sim);
            const DieFillPhase now = dieFill->phase();
            const DieFillState& ds = dieFill->state();
            if (before == DieFillPhase::Settle && now == DieFillPhase::Stroke)
                frontView("settled, the stroke starts");
            while (now == DieFillPhase::Stroke && strokeViewsShown < strokeViews.size() &&
                   sim.time() >= ds.strokeStart + strokeViews[strokeViewsShown] * strokeDuration) {
                const double f = strokeViews[strokeViewsShown++];
                frontView(f == 0.5 ? std::string("mid-stroke")
                                   : fmt::format("{:.0f} % of the stroke", 100.0 * f));
            }
            if (before == DieFillPhase::Stroke && now == DieFillPhase::Rest)
                frontView("the stroke ends");
        }
        const bool seriesDue = out.seriesInterval > 0.0
                                   ? due(out.seriesInterval, counters.nextSeries)
                                   : sim.stepCount() % seriesEvery == 0;
        if (seriesDue) {
            series->append(sim, extraValues());
            counters.nextSeries = out.seriesInterval > 0.0
                                      ? static_cast<std::uint64_t>(std::floor(
                                            (sim.time() + 0.5 * dt) / out.seriesInterval)) +
                                            1
                                      : counters.nextSeries + 1;
        }
        if (out.snapshotInterval > 0.0 && due(out.snapshotInterval, counters.nextSnapshot)) {
            writeSnapshot();
            counters.nextSnapshot = static_cast<std::uint64_t>(std::floor((sim.time() + 0.5 * dt) /
                                                                          out.snapshotInterval)) +
                                    1;
        }
        if (out.checkpointInterval > 0.0 && due(out.checkpointInterval, counters.nextCheckpoint) &&
            sim.stepCount() < endStep) {
            counters.nextCheckpoint = static_cast<std::uint64_t>(std::floor(
                                          (sim.time() + 0.5 * dt) / out.checkpointInterval)) +
                                      1;
            saveCheckpoint();
        }
        progress.advance(1);
        const auto now = std::chrono::steady_clock::now();
        if (now - lastLog > std::chrono::milliseconds(500)) {
            const double elapsed = std::chrono::duration<double>(now - loopStart).count();
            const double rate = static_cast<double>(sim.stepCount() - firstStep) / elapsed;
            const double eta = static_cast<double>(endStep - sim.stepCount()) / rate;
            std::string detail = fmt::format("t = {:.4g} s  {:.0f} steps/s  ", sim.time(), rate);
            if (!dieFill) {
                detail += "ETA " + formatDuration(eta);
            } else {
                // A die fill ends on criteria, not at end_time (a ceiling): say what it waits
                // for, and during the stroke how long until the shoe stops.
                const DieFillState& ds = dieFill->state();
                const DieFillPhase current = dieFill->phase();
                if (current == DieFillPhase::Settle) {
                    detail += "pour and settle";
                } else if (current == DieFillPhase::Stroke) {
                    const double left = ds.strokeStart + strokeDuration - sim.time();
                    detail += fmt::format("stroke {:.0f} %, its end in {}",
                                          100.0 * (1.0 - left / strokeDuration),
                                          formatDuration(left / dt / rate));
                } else {
                    detail += "the die's powder coming to rest";
                }
            }
            progress.setDetail(detail);
            if (progress.mode() == Progress::Mode::Lines &&
                now - lastLog > std::chrono::seconds(10)) {
                progress.message(fmt::format("{}: {}", scenario.simulation.name, detail));
                lastLog = now;
            } else if (progress.mode() != Progress::Mode::Lines) {
                lastLog = now;
            }
        }
        if (progress.wasInterrupted()) {
            interrupted = true;
            break;
        }
    }
    progress.endStage();
    const double loopSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - loopStart).count();

    // 4. The end (or the interruption): last snapshot, checkpoint, summary.
    // The measurement nearest mid-stroke, when the stroke got there (null otherwise).
    auto midStrokeSample = [&]() -> const DieFillSample* {
        const DieFillState& ds = dieFill->state();
        if (ds.strokeStart < 0.0) return nullptr;
        const double mid = ds.strokeStart + 0.5 * strokeDuration;
        const DieFillSample* best = nullptr;
        for (const DieFillSample& s : record.samples())
            if (!best || std::abs(s.time - mid) < std::abs(best->time - mid)) best = &s;
        return best && std::abs(best->time - mid) <= scenario.dieFill.measureInterval ? best
                                                                                      : nullptr;
    };
    if (counters.lastSnapshotStep != sim.stepCount()) writeSnapshot();
    if (dieFill && !interrupted) {
        progress.beginStage("fill maps, pictures", 1);
        FillMaps maps = computeFillMaps(*dieFill, sim, 0.5 * meanDiameter(sim.particles()));
        std::filesystem::create_directories(images);
        writeFillMapPictures(maps, scenario.simulation.name, images);
        record.setFillMaps(std::move(maps));
        writeDieFillPlots(record, *dieFill, scenario.simulation.name, images);
        if (const DieFillSample* mid = midStrokeSample())
            writeVelocityFieldPicture(
                mid->velocity,
                fmt::format("{}: velocity at the shoe's front wall, mid-stroke (t = {:.3f} s)",
                            scenario.simulation.name, mid->time),
                images / "piv_midstroke.png");
        frontView(dieFill->done() ? "the die's powder at rest" : "the end");
        progress.endStage();
    }
    saveCheckpoint();
    const std::uint64_t steps = sim.stepCount() - firstStep;
    const StepStatistics& st = sim.statistics();
    nlohmann::json summary;
    summary["scenario"] = {{"file", std::filesystem::absolute(scenario.file).string()},
                           {"name", scenario.simulation.name},
                           {"text", scenario.text}};
    summary["inputs"] = {{"time_step", dt},
                         {"end_time", endTime},
                         {"contact_time", sim.contactTime()},
                         {"time_step_over_contact_time", dt / sim.contactTime()},
                         {"skin", sim.skin()},
                         {"threads", scenario.simulation.threads},
                         {"seed", scenario.simulation.seed},
                         {"walls", sim.walls().size()},
                         {"restarted_from", options.restart.string()}};
    summary["interrupted"] = interrupted;
    summary["wall_clock_s"] = loopSeconds;
    summary["total_wall_clock_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
    summary["steps"] = steps;
    summary["particles"] = sim.particles().size();
    summary["steps_per_s"] = loopSeconds > 0 ? static_cast<double>(steps) / loopSeconds : 0.0;
    summary["particle_steps_per_s"] =
        loopSeconds > 0
            ? static_cast<double>(steps) * static_cast<double>(sim.particles().size()) / loopSeconds
            : 0.0;
    summary["neighbour_rebuilds"] = sim.rebuildCount();
    summary["simd"] = SDFDEM_SIMD_LEVEL;  // the build's SIMD level (cmake/Simd.cmake)
    nlohmann::json lostIds = nlohmann::json::array();
    nlohmann::json lostWhere = nlohmann::json::array();
    for (const LostParticle& l : sim.lost()) {
        lostIds.push_back(l.id);
        lostWhere.push_back({{"id", l.id},
                             {"time", l.time},
                             {"position", {l.position.x(), l.position.y(), l.position.z()}}});
    }
    summary["final"] = {{"time", sim.time()},
                        {"step", sim.stepCount()},
                        {"kinetic_energy", sim.particles().kineticEnergy()},
                        {"particles", sim.particles().size()},
                        {"inserted", sim.insertedCount()},
                        {"lost", sim.lost().size()},
                        {"lost_ids", lostIds},
                        {"lost_particles", lostWhere},
                        {"inside_walls", st.insideWalls},
                        {"pair_contacts", st.pairContacts},
                        {"wall_contacts", st.wallContacts},
                        {"max_overlap_over_r", st.maxOverlapRatio},
                        {"max_overlap_over_r_during_run", overlaps.maxOverR()},
                        {"state_sha256", sim.stateHash()}};
    // The frontal projected area at the sample nearest mid-stroke (the figure that compares
    // dies); −1 before the stroke reached its middle.
    auto midStrokeArea = [&] {
        const DieFillSample* mid = midStrokeSample();
        return mid ? mid->projectedArea : -1.0;
    };
    summary["overlap"] = overlaps.toJson();
    bool leak = false;
    if (dieFill) {
        const MassBalance b = dieFill->massBalance(sim);
        const DieFillState& ds = dieFill->state();
        leak = !b.exact() || st.insideWalls > 0;
        const double fill = dieFill->fillRatio(sim);
        summary["die_fill"] = {
            {"phase", phaseName(dieFill->phase())},
            {"shoe_speed", scenario.dieFill.shoeSpeed},
            {"cavity_volume_m3", dieFill->cavityVolume()},
            {"settled_time", ds.settledTime},
            {"stroke_start", ds.strokeStart},
            {"stroke_end", ds.strokeStart >= 0.0 ? ds.strokeStart + scenario.dieFill.stroke /
                                                                        scenario.dieFill.shoeSpeed
                                                 : -1.0},
            {"rest_time", ds.restTime},
            {"projected_area_mid_stroke_m2", midStrokeArea()},
            {"bulk_density", ds.bulkDensity},
            {"die_mass_kg", b.dieMass},
            {"fill_ratio", fill},
            {"mass_balance",
             {{"inserted", b.inserted},
              {"in_die", b.inDie},
              {"in_shoe", b.inShoe},
              {"on_table", b.onTable},
              {"off_table", b.offTable},
              {"lost", b.lost},
              {"elsewhere", b.elsewhere},
              {"inside_walls", st.insideWalls},
              {"exact", b.exact() && st.insideWalls == 0}}}};
        progress.message(fmt::format(
            "die fill: δ = {:.3f} (die {:.4g} g, cavity {:.1f} mm³, bulk density {:.0f} kg/m³); "
            "phase {}",
            fill, b.dieMass * 1e3, dieFill->cavityVolume() * 1e9, ds.bulkDensity,
            phaseName(dieFill->phase())));
        progress.message(fmt::format(
            "mass balance: inserted {} = shoe {} + table {} + die {} + off the table {} + lost "
            "{}{}; inside walls {}{}",
            b.inserted, b.inShoe, b.onTable, b.inDie, b.offTable, b.lost,
            b.elsewhere ? fmt::format(" + elsewhere {}", b.elsewhere) : "", st.insideWalls,
            leak ? "  — LEAK: the run failed" : "  (exact)"));
        progress.message(fmt::format(
            "largest overlap during the run: {:.2f} % of the diameter{}; {} steps above 1 %",
            50.0 * overlaps.maxOverR(), overlaps.describeWorst(), overlaps.stepsOverLimit()));
    }
    {
        AtomicFile file(dir / "summary.json");
        std::ofstream o(file.tempPath());
        o << summary.dump(2) << "\n";
        o.close();
        if (!o) throw UsageError(fmt::format("cannot write {}", (dir / "summary.json").string()));
        file.commit();
    }
    if (!sim.lost().empty())
        progress.message(
            fmt::format("{} particles left the domain (ids in summary.json)", sim.lost().size()));

    RunResult r;
    r.outputDir = dir;
    r.interrupted = interrupted;
    r.steps = steps;
    r.wallClockSeconds = loopSeconds;
    r.stateHash = sim.stateHash();
    r.leak = leak;
    if (dieFill) r.fillRatio = dieFill->fillRatio(sim);
    return r;
}

}  // namespace sdfdem
