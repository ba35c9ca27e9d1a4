#include "solver/run/run_outputs.h"

#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "core/output_paths.h"
#include "sdfgrid/grid_validation.h"
#include "solver/diefill/die_fill_observer.h"
#include "solver/scenario/coarse_grain.h"

namespace sdfdem {

namespace {

/// "a,b" from two comma-separated lists, either of which may be empty.
std::string joinColumns(const std::string& a, const std::string& b) {
    return a.empty() ? b : b.empty() ? a : a + "," + b;
}

// λ of each material of the contact table, in its order (the snapshots' material indices).
std::vector<double> materialCoarseGrain(const Scenario& scenario, const Simulation& sim) {
    std::vector<double> lambda;
    for (const std::string& name : sim.contactTable().names())
        lambda.push_back(coarseGrainOf(scenario, name));
    return lambda;
}

std::array<double, 16> poseMatrix(const RigidPose& p) {
    std::array<double, 16> m{};
    for (int r = 0; r < 3; ++r) {
        for (int c = 0; c < 3; ++c) m[4 * r + c] = p.rotation(r, c);
        m[4 * r + 3] = p.translation[r];
    }
    m[15] = 1.0;
    return m;
}

/// The contact dataset of a snapshot from the force pass's record.
SnapshotContacts snapshotContacts(const Simulation& sim, const ContactList& list) {
    SnapshotContacts c;
    auto push3 = [](std::vector<double>& out, const Vec3& v) {
        out.insert(out.end(), {v.x(), v.y(), v.z()});
    };
    for (const PairContactRecord& p : list.pairs) {
        c.pairRows.insert(c.pairRows.end(), {p.i, p.j});
        push3(c.pairForce, p.force);
        push3(c.pairNormal, p.normal);
        c.pairOverlap.push_back(p.overlap);
    }
    for (const WallContactRecord& w : list.walls) {
        c.wallRow.push_back(w.particle);
        c.wallIndex.push_back(w.wall);
        push3(c.wallForce, w.force);
        push3(c.wallPoint, w.point);
        push3(c.wallNormal, w.normal);
        c.wallOverlap.push_back(w.overlap);
    }
    for (const Wall& w : sim.walls()) c.wallNames.push_back(w.name);
    return c;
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
    const Simulation::ContactState contacts = sim.contactState();
    for (const Vec3& force : contacts.force)
        for (int c = 0; c < 3; ++c) f.contactForce.push_back(force[c]);
    f.coordination = contacts.coordination;
    if (const std::optional<ContactList> list = sim.contacts())
        f.contacts = snapshotContacts(sim, *list);
    for (std::size_t w = 0; w < sim.walls().size(); ++w)
        f.walls.push_back({sim.walls()[w].name, poseMatrix(sim.wallKinematics(w).pose)});
    return f;
}

/// The walls' surfaces for ParaView: a square of the domain's half-diagonal for a plane, the
/// zero iso-surface of a grid.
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
            out.emplace_back(w.name,
                             extractWallSurface(*grid.grid, s.output.wallSurfaceAdaptivity));
        }
    }
    return out;
}

SnapshotCompression snapshotCompression(const OutputSpec& o) {
    switch (o.snapshotCompression) {
        case OutputSpec::Compression::On:
            return SnapshotCompression::On;
        case OutputSpec::Compression::Off:
            return SnapshotCompression::Off;
        case OutputSpec::Compression::Auto:
            break;
    }
    return SnapshotCompression::Auto;
}

/// The output files a run writes in its directory, removed before a fresh run so nothing stale
/// is mixed in.
constexpr std::array<const char*, 7> kRunFiles = {"snapshots.h5", "snapshots.xdmf", "walls.h5",
                                                  "series.csv",   "summary.json",   "checkpoint.h5",
                                                  "diefill.h5"};

void clearPreviousRun(const std::filesystem::path& dir) {
    const auto refuse = [&](const std::filesystem::path& p, const std::error_code& ec) {
        throw UsageError(fmt::format("-o {}: cannot remove the earlier run's '{}': {}",
                                     dir.string(), p.string(), ec.message()),
                         "remove it yourself, or choose another -o");
    };
    std::error_code ec;
    for (const char* name : kRunFiles) {
        std::filesystem::remove(dir / name, ec);
        if (ec) refuse(dir / name, ec);
    }
    // DIR/snapshots/NNNNNN.h5 of an earlier run are removed by the SnapshotWriter, which knows
    // its own names; a file of the user's beside them stays.
    // The pictures of an earlier run, whose front views are named by their times and would
    // otherwise stand beside the new ones; anything else in images/ is left alone.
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

void checkRunDestination(const RunConfig& config, const std::filesystem::path& restart) {
    const std::filesystem::path& dir = config.outputDir;
    checkOutputDirectory(dir, "-o");
    std::vector<std::pair<std::filesystem::path, std::string>> inputs = {
        {config.scenario.file, "the scenario"}, {restart, "--restart"}};
    for (const WallSpec& w : config.scenario.walls)
        if (!w.gridFile.empty())
            inputs.push_back({w.gridFile, "the grid of wall '" + w.name + "'"});
    OutputPaths paths;
    for (const auto& [file, what] : inputs) {
        paths.addInput(file, what);
        // A fresh run empties snapshots/ (SnapshotWriter): no input may live there.
        if (!file.empty() && sameFile(file.parent_path(), dir / "snapshots"))
            throw UsageError(
                fmt::format("-o {}: {} ({}) is in the run's snapshots/ folder, which the run "
                            "replaces",
                            dir.string(), what, file.string()),
                "move the file out of the output folder, or choose another -o");
    }
    for (const char* name : kRunFiles) {
        // A restart continues its own checkpoint, read whole before it is replaced.
        if (!restart.empty() && std::string(name) == "checkpoint.h5") continue;
        paths.addOutput(dir / name, "-o");
    }
    paths.checkNoClashes();
    // What an earlier run left must be files the run can replace (not a directory, say).
    std::error_code ec;
    if (std::filesystem::is_directory(dir, ec))
        for (const char* name : kRunFiles) checkDestinationIsFile(dir / name, "-o");
}

RunOutputs::RunOutputs(const RunConfig& config, Simulation& sim, std::uint64_t endStep,
                       DieFillObserver* dieFill, bool writes)
    : scenario_(config.scenario),
      dir_(config.outputDir),
      dieFill_(dieFill),
      cadence_(config.scenario, sim.timeStep(), endStep,
               config.checkpoint ? config.checkpoint->counters : OutputCounters{}),
      writes_(writes) {
    if (!writes_) {  // the cadence as if the t = 0 row and snapshot had been written
        if (config.checkpoint) return;
        writeSnapshot(sim);
        cadence_.startFresh();
        return;
    }
    createOutputDirectory(dir_, "-o");
    const NamedWallSurfaces surfaces = wallSurfaces(scenario_);
    // The job's columns, then the walls' loads.
    const std::string extraHeader =
        joinColumns(dieFill_ ? DieFillObserver::seriesHeader() : "", wallLoadHeader(sim.walls()));
    if (config.checkpoint) {
        snapshots_.emplace(SnapshotWriter::resume(
            dir_, sim.time(), sim.stepCount(), surfaces, sim.contactTable().names(),
            materialCoarseGrain(scenario_, sim), snapshotCompression(scenario_.output)));
        series_.emplace(SeriesFile::resume(dir_ / "series.csv", sim.stepCount(), extraHeader));
        return;
    }
    clearPreviousRun(dir_);
    snapshots_.emplace(dir_, surfaces, sim.contactTable().names(),
                       materialCoarseGrain(scenario_, sim), snapshotCompression(scenario_.output));
    series_.emplace(SeriesFile::create(dir_ / "series.csv", extraHeader));
    appendSeries(sim);
    writeSnapshot(sim);
    cadence_.startFresh();
}

void RunOutputs::afterStep(Simulation& sim) {
    if (cadence_.seriesDue(sim.time(), sim.stepCount())) {
        appendSeries(sim);
        cadence_.seriesWritten(sim.time());
    }
    if (cadence_.snapshotDue(sim.time())) {
        writeSnapshot(sim);
        cadence_.advanceSnapshots(sim.time());
    }
    if (cadence_.checkpointDue(sim.time(), sim.stepCount())) {
        cadence_.advanceCheckpoints(sim.time());
        saveCheckpoint(sim);
    }
}

void RunOutputs::writeLastSnapshot(Simulation& sim) {
    if (!cadence_.hasSnapshotOf(sim.stepCount())) writeSnapshot(sim);
}

void RunOutputs::saveCheckpoint(Simulation& sim) {
    sim.shareState();
    if (!writes_) return;
    if (dieFill_) dieFill_->saveRecord();
    writeCheckpoint(dir_ / "checkpoint.h5",
                    {sim.state(), cadence_.counters(), scenario_.simulation.endTime,
                     dieFill_ ? dieFill_->job().state() : DieFillState{},
                     std::filesystem::absolute(scenario_.file), scenario_.text, thisBuild()});
}

// Every rank calls the three writers at the same steps: each first shares the state (a
// collective), and only the rank that writes goes on.
void RunOutputs::appendSeries(Simulation& sim) {
    sim.shareState();
    if (!writes_) return;
    series_->append(
        sim, joinColumns(dieFill_ ? dieFill_->measure(sim) : std::string(), wallLoadValues(sim)));
}

void RunOutputs::writeSnapshot(Simulation& sim) {
    sim.shareState();
    if (!writes_) {
        cadence_.snapshotWritten(sim.stepCount());
        return;
    }
    const auto start = std::chrono::steady_clock::now();
    snapshots_->write(makeFrame(sim));
    snapshotCost_.seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::error_code ec;  // a size we cannot read counts as 0: it only informs the summary
    const auto size =
        std::filesystem::file_size(SnapshotWriter::snapshotPath(dir_, snapshots_->count() - 1), ec);
    snapshotCost_.bytes += ec ? 0 : size;
    ++snapshotCost_.written;
    cadence_.snapshotWritten(sim.stepCount());
}

}  // namespace sdfdem
