// [[wall]] and its [wall.motion] (wall_sections.h; docs/scenario.md for the keys).
#include "solver/scenario/wall_sections.h"

#include <string>

#include <fmt/format.h>

namespace sdfdem::scenario_toml {
namespace {

namespace fs = std::filesystem;

/// Keyframe motion: at least two strictly increasing times, one position offset per time.
void readKeyframes(const Section& s, const std::string& why, MotionSpec& m) {
    if (!s.has("times")) s.missing("times", why);
    if (!s.has("positions")) s.missing("positions", why);
    m.times = *s.numbers("times");
    if (m.times.size() < 2) {
        s.fail("times", fmt::format("needs at least 2 times, got {}", m.times.size()));
    }
    for (std::size_t i = 1; i < m.times.size(); ++i) {
        if (!(m.times[i] > m.times[i - 1])) {
            s.fail("times",
                   fmt::format("must be strictly increasing, but times[{}] = {} "
                               "<= times[{}] = {}",
                               i, formatNumber(m.times[i]), i - 1, formatNumber(m.times[i - 1])));
        }
    }
    m.positions = *s.vec3s("positions");
    if (m.positions.size() != m.times.size()) {
        s.fail("positions", fmt::format("has {} entries but 'times' has {}: give one "
                                        "position offset per time",
                                        m.positions.size(), m.times.size()));
    }
}

/// The window [start, stop] of a velocity or rotation motion.
void readMotionWindow(const Section& s, MotionSpec& m) {
    m.start = s.number("start", 0.0, Range::NonNegative);
    if (const auto stop = s.number("stop", Range::Any, /*allowInfinity=*/true)) {
        if (!(*stop > m.start)) {
            s.fail("stop", fmt::format("must be > start ({}), got {}", formatNumber(m.start),
                                       formatNumber(*stop)));
        }
        m.stop = *stop;
    }
}

MotionSpec readMotion(const Section& s) {
    using Type = MotionSpec::Type;
    MotionSpec m;
    if (!s.has("type")) s.missing("type", "\"fixed\", \"velocity\", \"keyframes\" or \"rotation\"");
    m.type = *s.choice<Type>("type", {{"fixed", Type::Fixed},
                                      {"velocity", Type::Velocity},
                                      {"keyframes", Type::Keyframes},
                                      {"rotation", Type::Rotation}});
    const std::string type = *s.string("type");
    s.rejectKeysNotFor("type", type, true,
                       {{"velocity", {"velocity"}},
                        {"start", {"velocity", "rotation"}},
                        {"stop", {"velocity", "rotation"}},
                        {"times", {"keyframes"}},
                        {"positions", {"keyframes"}},
                        {"axis", {"rotation"}},
                        {"center", {"rotation"}},
                        {"angular_velocity", {"rotation"}}});
    const std::string why = fmt::format("type = \"{}\"", type);
    switch (m.type) {
        case Type::Fixed:
            break;
        case Type::Velocity:
            m.velocity = s.requiredVec3("velocity", why);
            break;
        case Type::Keyframes:
            readKeyframes(s, why, m);
            break;
        case Type::Rotation:
            m.axis = s.direction("axis", m.axis);
            m.center = s.vec3("center", m.center);
            m.angularVelocity = s.requiredNumber("angular_velocity", Range::Any, why);
            break;
    }
    if (m.type == Type::Velocity || m.type == Type::Rotation) readMotionWindow(s, m);
    m.where = s.where();
    return m;
}

/// A wall's grid file, absolute and normalised; it must exist and be a regular file.
fs::path readGridFile(const Section& s, const std::string& grid) {
    fs::path path = fs::path(grid);
    if (path.is_relative()) path = s.file().folder / path;
    path = fs::absolute(path).lexically_normal();
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (!fs::exists(status)) {
        s.fail("grid", fmt::format("no such file: {}", path.string()),
               "a relative grid path is taken from the scenario file's folder");
    }
    if (!fs::is_regular_file(status)) {
        s.fail("grid", fmt::format("not a regular file: {}", path.string()));
    }
    return path;
}

/// What the wall is: exactly one of `grid` (with an optional `grid_name`) or `plane`.
void readWallShape(const Section& s, WallSpec& w) {
    if (s.has("grid") && s.has("plane")) {
        const bool gridFirst = s.lineOfKey("grid") <= s.lineOfKey("plane");
        s.fail(gridFirst ? "plane" : "grid",
               "'grid' and 'plane' exclude each other: give exactly one");
    }
    if (const auto grid = s.string("grid")) {
        w.kind = WallSpec::Kind::Grid;
        w.gridFile = readGridFile(s, *grid);
        w.whereGrid = s.whereKey("grid");
        w.gridName = s.string("grid_name").value_or("");
    } else if (const auto plane = s.table("plane", {"point", "normal"})) {
        w.kind = WallSpec::Kind::Plane;
        if (s.has("grid_name")) s.fail("grid_name", "is for walls given by a 'grid'");
        w.planePoint = plane->vec3("point", w.planePoint);
        if (!plane->has("normal")) plane->missing("normal");
        w.planeNormal = plane->direction("normal", w.planeNormal);
    } else {
        s.missing("grid", "give exactly one of 'grid' (a .vdb level set) or 'plane'");
    }
}

WallSpec readWall(const Section& s, Names& names, const Names& materials) {
    WallSpec w;
    w.name = s.requiredString("name");
    names.add(s, "name", w.name);
    w.where = s.where();
    readWallShape(s, w);
    w.material = materialRef(s, "material", materials);
    w.limitForce = s.boolean("limit_force").value_or(false);
    w.pose.position = s.vec3("position", w.pose.position);
    if (const auto rotation = s.table("rotation", {"axis", "angle"})) {
        if (!rotation->has("axis")) rotation->missing("axis");
        w.pose.rotationAxis = rotation->direction("axis", w.pose.rotationAxis);
        w.pose.rotationAngleDeg = rotation->requiredNumber("angle");
    }
    if (const auto motion =
            s.table("motion", {"type", "velocity", "start", "stop", "times", "positions", "axis",
                               "center", "angular_velocity"})) {
        w.motion = readMotion(*motion);
    } else {
        w.motion.where = w.where;
    }
    return w;
}

}  // namespace

std::vector<WallSpec> readWalls(const SourceFile& f, const toml::table& root,
                                const Names& materials) {
    std::vector<WallSpec> walls;
    Names names("wall");
    forEachElement(root, "wall", [&](const toml::table& t, std::size_t i) {
        walls.push_back(readWall(Section(f, t, elementLabel("wall", t, i), "",
                                         {"name", "grid", "grid_name", "plane", "material",
                                          "limit_force", "position", "rotation", "motion"}),
                                 names, materials));
    });
    return walls;
}

}  // namespace sdfdem::scenario_toml
