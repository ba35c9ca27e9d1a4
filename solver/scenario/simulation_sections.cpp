// [simulation], [domain] and [output] (simulation_sections.h; docs/scenario.md for the keys).
#include "solver/scenario/simulation_sections.h"

#include <cstdint>
#include <limits>

#include <fmt/format.h>

namespace sdfdem::scenario_toml {

SimulationSpec readSimulation(const SourceFile& f, const toml::table& t,
                              const std::filesystem::path& file) {
    const Section s(
        f, t, "[simulation]", "",
        {"name", "time_step", "end_time", "gravity", "seed", "threads", "skin", "reorder_every"});
    SimulationSpec sim;
    sim.name = s.string("name").value_or(file.stem().empty() ? "scenario" : file.stem().string());
    // The name becomes part of output file names.
    if (sim.name.find_first_of("/\\") != std::string::npos) {
        s.fail("name", fmt::format("must not contain '/' or '\\', got \"{}\"", sim.name));
    }
    sim.timeStep = s.requiredNumber("time_step", Range::Positive);
    sim.whereTimeStep =
        fmt::format("{}:{} [simulation] time_step", s.file().name, s.lineOfKey("time_step"));
    sim.endTime = s.requiredNumber("end_time", Range::Positive);
    sim.gravity = s.vec3("gravity", sim.gravity);
    sim.seed = static_cast<std::uint64_t>(
        s.integer("seed", 0, std::numeric_limits<std::int64_t>::max()).value_or(1));
    constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
    sim.threads = static_cast<int>(s.integer("threads", 0, kIntMax).value_or(0));
    sim.skin = s.number("skin", -1.0, Range::Positive);
    sim.reorderEvery = static_cast<int>(s.integer("reorder_every", 1, kIntMax).value_or(20));
    return sim;
}

DomainSpec readDomain(const SourceFile& f, const toml::table& t) {
    const Section s(f, t, "[domain]", "", {"min", "max"});
    DomainSpec d;
    d.min = s.requiredVec3("min");
    d.max = s.requiredVec3("max");
    checkBox(s, d.min, d.max);
    d.where = s.where();
    return d;
}

OutputSpec readOutput(const SourceFile& f, const toml::table& t) {
    const Section s(f, t, "[output]", "",
                    {"snapshot_interval", "series_interval", "checkpoint_interval", "wall_surfaces",
                     "wall_surface_adaptivity", "contacts", "snapshot_compression"});
    OutputSpec o;
    o.snapshotInterval = s.number("snapshot_interval", 0.0, Range::NonNegative);
    o.seriesInterval = s.number("series_interval", 0.0, Range::NonNegative);
    o.checkpointInterval = s.number("checkpoint_interval", 0.0, Range::NonNegative);
    o.wallSurfaces = s.boolean("wall_surfaces").value_or(true);
    o.wallSurfaceAdaptivity =
        s.number("wall_surface_adaptivity", OutputSpec{}.wallSurfaceAdaptivity, Range::NonNegative);
    if (o.wallSurfaceAdaptivity > 1.0) {
        s.fail("wall_surface_adaptivity",
               fmt::format("is {}; volumeToMesh's adaptivity runs from 0 to 1",
                           o.wallSurfaceAdaptivity),
               "0 keeps every voxel's vertex; 0.5 draws flat parts with few large triangles");
    }
    o.contacts = s.boolean("contacts").value_or(false);
    using C = OutputSpec::Compression;
    o.snapshotCompression =
        s.choice<C>("snapshot_compression", {{"auto", C::Auto}, {"on", C::On}, {"off", C::Off}})
            .value_or(C::Auto);
    return o;
}

}  // namespace sdfdem::scenario_toml
