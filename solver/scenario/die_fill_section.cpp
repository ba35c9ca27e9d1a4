// [die_fill] (die_fill_section.h; docs/scenario.md and docs/diefill.md for the keys).
#include "solver/scenario/die_fill_section.h"

#include <algorithm>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace sdfdem::scenario_toml {
namespace {

/// The [[wall]] named by the required key `key`; an unknown name lists the walls.
std::string wallRef(const Section& s, std::string_view key, const std::vector<WallSpec>& walls) {
    const std::string name = s.requiredString(key);
    for (const WallSpec& w : walls)
        if (w.name == name) return name;
    std::vector<std::string> names;
    for (const WallSpec& w : walls) names.push_back("'" + w.name + "'");
    s.fail(key, fmt::format("no [[wall]] named '{}'", name),
           fmt::format("walls: {}", fmt::join(names, ", ")));
}

/// The required box `key` = { min, max }; `what` says what it is when it is missing.
void readBox(const Section& s, std::string_view key, std::string_view what, Vec3Spec& min,
             Vec3Spec& max) {
    const auto box = s.table(key, {"min", "max"});
    if (!box) s.missing(key, what);
    min = box->requiredVec3("min");
    max = box->requiredVec3("max");
    checkBox(*box, min, max);
}

/// front_views: fractions of the stroke in (0, 1), kept sorted.
void readFrontViews(const Section& s, DieFillSpec& d) {
    const auto views = s.numbers("front_views");
    if (!views) return;
    for (std::size_t i = 0; i < views->size(); ++i)
        if (!((*views)[i] > 0.0 && (*views)[i] < 1.0))
            s.fail("front_views",
                   fmt::format("element {} is {}; it must be a fraction of the stroke "
                               "between 0 and 1",
                               i, formatNumber((*views)[i])),
                   "e.g. front_views = [0.25, 0.5, 0.75]");
    d.frontViews = *views;
    std::sort(d.frontViews.begin(), d.frontViews.end());
}

/// punch = { wall, travel, from, to }: the lower punch of a suction fill.
void readPunch(const Section& s, const std::vector<WallSpec>& walls, DieFillSpec& d) {
    const auto punch = s.table("punch", {"wall", "travel", "from", "to"});
    if (!punch) return;
    d.punchWall = wallRef(*punch, "wall", walls);
    if (d.punchWall == d.dieWall || d.punchWall == d.shoeWall)
        punch->fail("wall", fmt::format("wall '{}' is the die or the shoe", d.punchWall),
                    "the punch is a wall of its own, inside the die's through-hole");
    for (const WallSpec& w : walls)
        if (w.name == d.punchWall && w.motion.type != MotionSpec::Type::Fixed)
            punch->fail("wall",
                        fmt::format("wall '{}' has its own [wall.motion]; [die_fill] moves the "
                                    "punch itself",
                                    d.punchWall),
                        "remove the punch's motion table");
    d.punchTravel = punch->requiredNumber("travel", Range::Positive);
    d.punchFrom = punch->number("from", 0.0, Range::NonNegative);
    d.punchTo = punch->requiredNumber("to", Range::Positive);
    if (!(d.punchTo > d.punchFrom))
        punch->fail("to",
                    fmt::format("{} m is not past from = {} m", formatNumber(d.punchTo),
                                formatNumber(d.punchFrom)),
                    "the punch moves while the shoe travels from `from` to `to`");
    if (d.punchTo > d.stroke)
        punch->fail("to",
                    fmt::format("{} m is beyond the stroke, {} m", formatNumber(d.punchTo),
                                formatNumber(d.stroke)),
                    "the punch must be down before the shoe stops");
}

}  // namespace

DieFillSpec readDieFill(const SourceFile& f, const toml::table& t,
                        const std::vector<WallSpec>& walls) {
    const Section s(
        f, t, "[die_fill]", "",
        {"die", "shoe", "cavity", "shoe_inner", "shoe_speed", "stroke", "settled_kinetic_energy",
         "rest_kinetic_energy", "min_settle_time", "measure_interval", "front_views", "punch"});
    DieFillSpec d;
    d.enabled = true;
    d.where = s.where();
    d.dieWall = wallRef(s, "die", walls);
    d.shoeWall = wallRef(s, "shoe", walls);
    for (const WallSpec& w : walls)
        if (w.name == d.shoeWall && w.motion.type != MotionSpec::Type::Fixed)
            s.fail("shoe",
                   fmt::format("wall '{}' has its own [wall.motion]; [die_fill] moves the "
                               "shoe itself",
                               d.shoeWall),
                   "remove the shoe's motion table");
    readBox(s, "cavity", "a box around the die cavity whose top is the table top", d.cavityMin,
            d.cavityMax);
    readBox(s, "shoe_inner", "the shoe's interior as a box in the shoe's own frame", d.shoeInnerMin,
            d.shoeInnerMax);
    d.shoeSpeed = s.number("shoe_speed", d.shoeSpeed, Range::Positive);
    d.stroke = s.requiredNumber("stroke", Range::Positive);
    d.settledKineticEnergy =
        s.number("settled_kinetic_energy", d.settledKineticEnergy, Range::Positive);
    d.restKineticEnergy = s.number("rest_kinetic_energy", d.restKineticEnergy, Range::Positive);
    d.minSettleTime = s.number("min_settle_time", d.minSettleTime, Range::NonNegative);
    d.measureInterval = s.number("measure_interval", d.measureInterval, Range::Positive);
    readFrontViews(s, d);
    readPunch(s, walls, d);
    return d;
}

}  // namespace sdfdem::scenario_toml
