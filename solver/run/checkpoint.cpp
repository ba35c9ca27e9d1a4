#include "solver/run/checkpoint.h"

#include <fmt/format.h>

#include "core/atomic_file.h"
#include "core/error.h"
#include "solver/output/build_attributes.h"
#include "solver/output/hdf5_file.h"

namespace sdfdem {

namespace {

constexpr const char* kFormat = "sdfdem-checkpoint/1";

void writeVec3s(Hdf5File& f, const std::string& path, const std::vector<Vec3>& v) {
    f.writeDoubles(path, v.empty() ? nullptr : v[0].data(), {v.size(), 3});
}

std::vector<Vec3> readVec3s(const Hdf5File& f, const std::string& path) {
    Hdf5Shape shape;
    const std::vector<double> d = f.readDoubles(path, &shape);
    if (shape.size() != 2 || shape[1] != 3)
        throw InputError(fmt::format("{}: dataset {} is not N×3", f.path().string(), path));
    std::vector<Vec3> v(shape[0]);
    for (std::size_t k = 0; k < v.size(); ++k) v[k] = Vec3(d[3 * k], d[3 * k + 1], d[3 * k + 2]);
    return v;
}

void writeSizes(Hdf5File& f, const std::string& path, const std::vector<double>& v) {
    f.writeDoubles(path, v.data(), {v.size()});
}

// A checkpoint is read whole before any of it is used: every array that describes the same
// things (particles, pair springs, wall springs, lost particles) must have one length, or the
// file is refused here instead of being indexed past its end later.
void requireLength(const Hdf5File& f, const std::string& dataset, std::size_t size,
                   std::size_t expected, const char* what) {
    if (size != expected)
        throw InputError(fmt::format("{}: dataset {} has {} entries but there are {} {}",
                                     f.path().string(), dataset, size, expected, what),
                         "the checkpoint is damaged; restart from an earlier one or rerun");
}

std::string readOneString(const Hdf5File& f, const std::string& dataset) {
    const std::vector<std::string> strings = f.readStrings(dataset);
    requireLength(f, dataset, strings.size(), 1, "strings expected");
    return strings[0];
}

// What each stream insertion has poured (stream_insertion.h), one entry per insertion.
void writeStreams(Hdf5File& f, const std::vector<StreamState>& streams) {
    std::vector<std::uint64_t> batches, particles, idle;
    std::vector<double> mass;
    std::vector<std::uint8_t> done;
    for (const StreamState& st : streams) {
        batches.push_back(st.batches);
        particles.push_back(st.particles);
        idle.push_back(st.idle);
        mass.push_back(st.mass);
        done.push_back(st.done ? 1 : 0);
    }
    f.writeUInt64s("/insertions/stream_batches", batches.data(), {batches.size()});
    f.writeUInt64s("/insertions/stream_particles", particles.data(), {particles.size()});
    f.writeUInt64s("/insertions/stream_idle", idle.data(), {idle.size()});
    f.writeDoubles("/insertions/stream_mass", mass.data(), {mass.size()});
    f.writeUInt8s("/insertions/stream_done", done.data(), {done.size()});
}

// A checkpoint written before streams existed has none of these: no stream has poured.
std::vector<StreamState> readStreams(const Hdf5File& f, std::size_t insertions) {
    std::vector<StreamState> streams(insertions);
    if (!f.exists("/insertions/stream_batches")) return streams;
    const auto batches = f.readUInt64s("/insertions/stream_batches");
    const auto particles = f.readUInt64s("/insertions/stream_particles");
    const auto idle = f.readUInt64s("/insertions/stream_idle");
    const auto mass = f.readDoubles("/insertions/stream_mass");
    const auto done = f.readUInt8s("/insertions/stream_done");
    const std::pair<const char*, std::size_t> arrays[] = {
        {"/insertions/stream_batches", batches.size()},
        {"/insertions/stream_particles", particles.size()},
        {"/insertions/stream_idle", idle.size()},
        {"/insertions/stream_mass", mass.size()},
        {"/insertions/stream_done", done.size()}};
    for (const auto& [dataset, size] : arrays)
        requireLength(f, dataset, size, insertions, "insertions");
    for (std::size_t k = 0; k < insertions; ++k)
        streams[k] = {batches[k], particles[k], mass[k], idle[k], done[k] != 0};
    return streams;
}

void readParticles(const Hdf5File& f, SimulationState& s) {
    Particles& p = s.particles;
    p.position = readVec3s(f, "/particles/position");
    p.velocity = readVec3s(f, "/particles/velocity");
    p.angularVelocity = readVec3s(f, "/particles/angular_velocity");
    p.force = readVec3s(f, "/particles/force");
    p.torque = readVec3s(f, "/particles/torque");
    s.referencePositions = readVec3s(f, "/particles/reference_position");
    p.radius = f.readDoubles("/particles/radius");
    p.mass = f.readDoubles("/particles/mass");
    p.invMass = f.readDoubles("/particles/inv_mass");
    p.invInertia = f.readDoubles("/particles/inv_inertia");
    p.id = f.readUInt64s("/particles/id");
    p.material = f.readUInt32s("/particles/material");
    const std::size_t n = p.position.size();
    const std::pair<const char*, std::size_t> arrays[] = {
        {"/particles/velocity", p.velocity.size()},
        {"/particles/angular_velocity", p.angularVelocity.size()},
        {"/particles/force", p.force.size()},
        {"/particles/torque", p.torque.size()},
        {"/particles/reference_position", s.referencePositions.size()},
        {"/particles/radius", p.radius.size()},
        {"/particles/mass", p.mass.size()},
        {"/particles/inv_mass", p.invMass.size()},
        {"/particles/inv_inertia", p.invInertia.size()},
        {"/particles/id", p.id.size()},
        {"/particles/material", p.material.size()}};
    for (const auto& [dataset, size] : arrays) requireLength(f, dataset, size, n, "particles");
}

void readHistories(const Hdf5File& f, SimulationState& s) {
    const auto lo = f.readUInt64s("/history/pairs/id_low");
    const auto hi = f.readUInt64s("/history/pairs/id_high");
    const auto springs = readVec3s(f, "/history/pairs/spring");
    requireLength(f, "/history/pairs/id_high", hi.size(), lo.size(), "pair springs");
    requireLength(f, "/history/pairs/spring", springs.size(), lo.size(), "pair springs");
    for (std::size_t k = 0; k < lo.size(); ++k) s.pairHistory.push_back({lo[k], hi[k], springs[k]});

    const auto ids = f.readUInt64s("/history/walls/id");
    const auto walls = f.readUInt32s("/history/walls/wall");
    const auto wallSprings = readVec3s(f, "/history/walls/spring");
    requireLength(f, "/history/walls/wall", walls.size(), ids.size(), "wall springs");
    requireLength(f, "/history/walls/spring", wallSprings.size(), ids.size(), "wall springs");
    for (std::size_t k = 0; k < ids.size(); ++k)
        s.wallHistory.push_back({ids[k], walls[k], wallSprings[k]});

    for (std::uint8_t d : f.readUInt8s("/insertions/done"))
        s.insertionDone.push_back(static_cast<char>(d));
    s.streams = readStreams(f, s.insertionDone.size());

    const auto lostIds = f.readUInt64s("/lost/id");
    const auto lostTimes = f.readDoubles("/lost/time");
    const auto lostWhere = readVec3s(f, "/lost/position");
    requireLength(f, "/lost/time", lostTimes.size(), lostIds.size(), "lost particles");
    requireLength(f, "/lost/position", lostWhere.size(), lostIds.size(), "lost particles");
    for (std::size_t k = 0; k < lostIds.size(); ++k)
        s.lost.push_back({lostIds[k], lostTimes[k], lostWhere[k]});
}

}  // namespace

void writeCheckpoint(const std::filesystem::path& path, const Checkpoint& c) {
    AtomicFile out(path);
    {
        Hdf5File f = Hdf5File::create(out.tempPath());
        const SimulationState& s = c.state;
        f.writeAttribute("/", "format", kFormat);
        writeBuildAttributes(f, c.build);
        f.writeAttribute("/", "time", s.time);
        f.writeAttribute("/", "step", s.step);
        f.writeAttribute("/", "next_id", s.nextId);
        f.writeAttribute("/", "rebuilds", s.rebuilds);
        f.writeAttribute("/", "rebuild_time", s.rebuildTime);
        f.writeAttribute("/", "end_time", c.endTime);
        f.writeAttribute("/", "diefill_phase", static_cast<std::int64_t>(c.dieFill.phase));
        f.writeAttribute("/", "diefill_stroke_start", c.dieFill.strokeStart);
        f.writeAttribute("/", "diefill_bulk_density", c.dieFill.bulkDensity);
        f.writeAttribute("/", "diefill_settled_time", c.dieFill.settledTime);
        f.writeAttribute("/", "diefill_rest_time", c.dieFill.restTime);
        f.writeAttribute("/", "next_snapshot", c.counters.nextSnapshot);
        f.writeAttribute("/", "next_series", c.counters.nextSeries);
        f.writeAttribute("/", "next_checkpoint", c.counters.nextCheckpoint);
        f.writeAttribute("/", "last_snapshot_step", c.counters.lastSnapshotStep);
        f.writeStrings("/scenario/file", {c.scenarioFile.string()});
        f.writeStrings("/scenario/text", {c.scenarioText});

        const Particles& p = s.particles;
        writeVec3s(f, "/particles/position", p.position);
        writeVec3s(f, "/particles/velocity", p.velocity);
        writeVec3s(f, "/particles/angular_velocity", p.angularVelocity);
        writeVec3s(f, "/particles/force", p.force);
        writeVec3s(f, "/particles/torque", p.torque);
        writeVec3s(f, "/particles/reference_position", s.referencePositions);
        writeSizes(f, "/particles/radius", p.radius);
        writeSizes(f, "/particles/mass", p.mass);
        writeSizes(f, "/particles/inv_mass", p.invMass);
        writeSizes(f, "/particles/inv_inertia", p.invInertia);
        f.writeUInt64s("/particles/id", p.id.data(), {p.id.size()});
        f.writeUInt32s("/particles/material", p.material.data(), {p.material.size()});

        std::vector<std::uint64_t> lo, hi;
        std::vector<Vec3> springs;
        for (const PairHistory& h : s.pairHistory) {
            lo.push_back(h.idLow);
            hi.push_back(h.idHigh);
            springs.push_back(h.spring);
        }
        f.writeUInt64s("/history/pairs/id_low", lo.data(), {lo.size()});
        f.writeUInt64s("/history/pairs/id_high", hi.data(), {hi.size()});
        writeVec3s(f, "/history/pairs/spring", springs);
        std::vector<std::uint64_t> ids;
        std::vector<std::uint32_t> walls;
        springs.clear();
        for (const WallHistory& h : s.wallHistory) {
            ids.push_back(h.id);
            walls.push_back(h.wall);
            springs.push_back(h.spring);
        }
        f.writeUInt64s("/history/walls/id", ids.data(), {ids.size()});
        f.writeUInt32s("/history/walls/wall", walls.data(), {walls.size()});
        writeVec3s(f, "/history/walls/spring", springs);

        std::vector<std::uint8_t> done(s.insertionDone.begin(), s.insertionDone.end());
        f.writeUInt8s("/insertions/done", done.data(), {done.size()});
        writeStreams(f, s.streams);
        ids.clear();
        std::vector<double> times;
        std::vector<Vec3> where;
        for (const LostParticle& l : s.lost) {
            ids.push_back(l.id);
            times.push_back(l.time);
            where.push_back(l.position);
        }
        f.writeUInt64s("/lost/id", ids.data(), {ids.size()});
        f.writeDoubles("/lost/time", times.data(), {times.size()});
        writeVec3s(f, "/lost/position", where);
        f.close();
    }
    out.commit();
}

Checkpoint readCheckpoint(const std::filesystem::path& path) {
    Hdf5File f = Hdf5File::openReadOnly(path);
    if (!f.hasAttribute("/", "format") || f.readAttributeString("/", "format") != kFormat)
        throw FileError(fmt::format("{} is not an sdfdem checkpoint (no format attribute '{}')",
                                    path.string(), kFormat),
                        "pass the checkpoint.h5 of an sdfdem run");
    Checkpoint c;
    c.build = readBuildAttributes(f);
    SimulationState& s = c.state;
    s.time = f.readAttributeDouble("/", "time");
    s.step = static_cast<std::uint64_t>(f.readAttributeInt("/", "step"));
    s.nextId = static_cast<std::uint64_t>(f.readAttributeInt("/", "next_id"));
    s.rebuilds = static_cast<std::uint64_t>(f.readAttributeInt("/", "rebuilds"));
    s.rebuildTime = f.readAttributeDouble("/", "rebuild_time");
    c.endTime = f.readAttributeDouble("/", "end_time");
    c.dieFill.phase = static_cast<int>(f.readAttributeInt("/", "diefill_phase"));
    c.dieFill.strokeStart = f.readAttributeDouble("/", "diefill_stroke_start");
    c.dieFill.bulkDensity = f.readAttributeDouble("/", "diefill_bulk_density");
    c.dieFill.settledTime = f.readAttributeDouble("/", "diefill_settled_time");
    c.dieFill.restTime = f.readAttributeDouble("/", "diefill_rest_time");
    c.counters.nextSnapshot = static_cast<std::uint64_t>(f.readAttributeInt("/", "next_snapshot"));
    c.counters.nextSeries = static_cast<std::uint64_t>(f.readAttributeInt("/", "next_series"));
    c.counters.nextCheckpoint =
        static_cast<std::uint64_t>(f.readAttributeInt("/", "next_checkpoint"));
    c.counters.lastSnapshotStep =
        static_cast<std::uint64_t>(f.readAttributeInt("/", "last_snapshot_step"));
    c.scenarioFile = readOneString(f, "/scenario/file");
    c.scenarioText = readOneString(f, "/scenario/text");
    readParticles(f, s);
    readHistories(f, s);
    return c;
}

std::string checkpointBuildNote(const BuildRecord& written, const BuildRecord& running,
                                const std::filesystem::path& checkpoint) {
    const std::string file = checkpoint.string();
    if (!written.recorded)
        return fmt::format(
            "{} does not say which build wrote it (it is older than that record); "
            "it continues bit-identically only if that build was this one ({})",
            file, running.commit);
    if (written.commit != running.commit)
        throw UsageError(
            fmt::format("{} was written by sdfdem {} (commit {}), this is sdfdem {} (commit {}): "
                        "another build's results may differ, so the restart would not continue "
                        "the run exactly",
                        file, written.version, written.commit, running.version, running.commit),
            fmt::format("restart it with the build of commit {}, or run the scenario again "
                        "from the start with this one",
                        written.commit));
    if (written.commit == "unknown" || written.commit.find("-dirty") != std::string::npos)
        return fmt::format(
            "{} was written by a build of commit {}: whether its sources were "
            "this build's cannot be checked",
            file, written.commit);
    if (written.simd != running.simd)
        return fmt::format(
            "{} was written at SIMD level {}, this build is {}: the levels give "
            "the same results, so the run continues exactly",
            file, written.simd, running.simd);
    return {};
}

}  // namespace sdfdem
