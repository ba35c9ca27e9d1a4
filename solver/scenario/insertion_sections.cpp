// [[insertion]] and its diameter distribution (insertion_sections.h; docs/scenario.md for the
// keys).
#include "solver/scenario/insertion_sections.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "solver/scenario/coarse_grain.h"

namespace sdfdem::scenario_toml {
namespace {

/// The parameters of a uniform, normal or log-normal diameter table.
void readDistributionParameters(const Section& t, const std::string& why, DiameterSpec& d) {
    using Distribution = DiameterSpec::Distribution;
    if (d.distribution == Distribution::Uniform) {
        d.min = t.requiredNumber("min", Range::Diameter, why);
        d.max = t.requiredNumber("max", Range::Diameter, why);
        if (!(d.max > d.min)) {
            t.fail("max", fmt::format("must be > min ({}), got {}", formatNumber(d.min),
                                      formatNumber(d.max)));
        }
    } else {
        d.mean = t.requiredNumber("mean", Range::Diameter, why);
        d.std = t.requiredNumber("std", Range::NonNegative, why);
        d.min = t.number("min", 0.0, Range::NonNegative);
        d.max = t.number("max", 0.0, Range::NonNegative);
        if (d.min > 0.0 && d.max > 0.0 && !(d.max > d.min)) {
            t.fail("max", fmt::format("must be > min ({}), got {}", formatNumber(d.min),
                                      formatNumber(d.max)));
        }
    }
}

/// `diameter`: a number (m) or a table { distribution = ..., ... }.
DiameterSpec readDiameter(const Section& s) {
    using Distribution = DiameterSpec::Distribution;
    DiameterSpec d;
    d.where = s.whereKey("diameter");
    const toml::node* n = s.get("diameter");
    if (!n) s.missing("diameter");
    if (n->is_number()) {
        d.value = *s.number("diameter", Range::Diameter);
        return d;
    }
    if (!n->is_table()) {
        s.fail("diameter", fmt::format("expected a number (m) or a table {{ distribution = ... }}, "
                                       "got {}",
                                       describe(*n)));
    }
    const Section t = *s.table("diameter", {"distribution", "mean", "std", "min", "max"});
    if (!t.has("distribution"))
        t.missing("distribution", "\"uniform\", \"normal\" or \"lognormal\"");
    d.distribution =
        *t.choice<Distribution>("distribution", {{"uniform", Distribution::Uniform},
                                                 {"normal", Distribution::Normal},
                                                 {"lognormal", Distribution::LogNormal}});
    const std::string name = *t.string("distribution");
    t.rejectKeysNotFor("distribution", name, true,
                       {{"mean", {"normal", "lognormal"}}, {"std", {"normal", "lognormal"}}});
    readDistributionParameters(t, fmt::format("distribution = \"{}\"", name), d);
    return d;
}

/// The largest diameter an insertion can produce, when bounded.
std::optional<double> largestDiameter(const DiameterSpec& d) {
    if (d.distribution == DiameterSpec::Distribution::Fixed) return d.value;
    if (d.max > 0.0) return d.max;
    return std::nullopt;
}

/// pattern = "random": exactly one of `count`, `mass` or `volume_fraction`.
void readRandomAmount(const Section& s, InsertionSpec& in) {
    // Exactly one way to say how many: the first in the file wins the argument.
    std::vector<std::string_view> given;
    for (const auto& [key, node] : s.entriesByLine()) {
        if (key == "count" || key == "mass" || key == "volume_fraction") given.push_back(key);
    }
    if (given.empty()) {
        s.missing("count", "give exactly one of 'count', 'mass' (kg) or 'volume_fraction'");
    }
    if (given.size() > 1) {
        s.fail(given[1], fmt::format("give exactly one of 'count', 'mass' or "
                                     "'volume_fraction', but '{}' is also given (line {})",
                                     given[0], s.lineOfKey(given[0])));
    }
    constexpr auto kMax = std::numeric_limits<std::int64_t>::max();
    if (const auto count = s.integer("count", 1, kMax)) {
        in.count = static_cast<std::uint64_t>(*count);
    }
    in.mass = s.number("mass", 0.0, Range::Positive);
    in.volumeFraction = s.number("volume_fraction", 0.0, Range::PackingFraction);
}

/// pattern = "stream": one rate, and an end (a stop time, a total mass or both).
void readStream(const Section& s, InsertionSpec& in) {
    in.massRate = s.number("mass_rate", 0.0, Range::Positive);
    in.particleRate = s.number("rate", 0.0, Range::Positive);
    if (s.has("mass_rate") == s.has("rate")) {
        if (s.has("rate"))
            s.fail("rate", fmt::format("give exactly one of 'mass_rate' (kg/s) and 'rate' "
                                       "(particles/s), but 'mass_rate' is also given (line {})",
                                       s.lineOfKey("mass_rate")));
        s.missing("mass_rate",
                  "pattern = \"stream\" pours at 'mass_rate' (kg/s) or 'rate' "
                  "(particles/s)");
    }
    in.stop = s.number("stop", 0.0, Range::Positive);
    in.totalMass = s.number("total_mass", 0.0, Range::Positive);
    if (!s.has("stop") && !s.has("total_mass"))
        s.missing("total_mass", "a stream needs an end: 'stop' (s), 'total_mass' (kg) or both");
    if (s.has("stop") && !(in.stop > in.time))
        s.fail("stop", fmt::format("must be after the stream's start (time = {} s), got {}",
                                   formatNumber(in.time), formatNumber(in.stop)));
    in.batchInterval = s.number("batch_interval", 0.0, Range::Positive);
}

/// pattern = "lattice": a spacing no smaller than the largest (parcel) diameter.
void readLatticeSpacing(const Section& s, const std::string& why, InsertionSpec& in) {
    in.latticeSpacing = s.requiredNumber("spacing", Range::Positive, why);
    if (const auto dmax = largestDiameter(in.diameter); dmax && in.latticeSpacing < *dmax) {
        const bool parcels = in.originalDiameter && largestDiameter(*in.originalDiameter) != dmax;
        s.fail("spacing",
               fmt::format("must be >= the largest {}diameter ({} m), got {}: neighbouring "
                           "particles would overlap",
                           parcels ? "parcel " : "", formatNumber(*dmax),
                           formatNumber(in.latticeSpacing)));
    }
}

/// Where the particles go: the region (random, lattice) and what the pattern needs.
void readPlacement(const Section& s, const std::string& patternName, InsertionSpec& in) {
    using Pattern = InsertionSpec::Pattern;
    const std::string why = fmt::format("pattern = \"{}\"", patternName);
    if (in.pattern != Pattern::List) {
        const auto region = s.table("region", {"min", "max"});
        if (!region) s.missing("region", why);
        in.regionMin = region->requiredVec3("min");
        in.regionMax = region->requiredVec3("max");
        checkBox(*region, in.regionMin, in.regionMax);
        in.avoidWalls = s.boolean("avoid_walls").value_or(true);
    }
    switch (in.pattern) {
        case Pattern::Random:
            readRandomAmount(s, in);
            break;
        case Pattern::Lattice:
            readLatticeSpacing(s, why, in);
            break;
        case Pattern::Stream:
            readStream(s, in);
            break;
        case Pattern::List:
            if (!s.has("positions")) s.missing("positions", why);
            in.positions = *s.vec3s("positions");
            if (in.positions.empty()) s.fail("positions", "needs at least one position");
            break;
    }
}

InsertionSpec readInsertion(const Section& s, std::size_t index, Names& names,
                            const Names& materials, const std::vector<MaterialSpec>& specs) {
    using Pattern = InsertionSpec::Pattern;
    InsertionSpec in;
    in.name = s.string("name").value_or(fmt::format("insertion {}", index + 1));
    names.add(s, "name", in.name);
    in.where = s.where();
    in.material = materialRef(s, "material", materials);
    in.time = s.number("time", 0.0, Range::NonNegative);
    in.originalDiameter = readDiameter(s);
    double lambda = 1.0;
    for (const MaterialSpec& m : specs)
        if (m.name == in.material) lambda = m.coarseGrain;
    in.diameter = parcelDiameters(*in.originalDiameter, lambda);

    const auto pattern = s.choice<Pattern>("pattern", {{"random", Pattern::Random},
                                                       {"lattice", Pattern::Lattice},
                                                       {"list", Pattern::List},
                                                       {"stream", Pattern::Stream}});
    in.pattern = pattern.value_or(Pattern::Random);
    const std::string patternName = s.string("pattern").value_or("random");
    s.rejectKeysNotFor("pattern", patternName, pattern.has_value(),
                       {{"region", {"random", "lattice", "stream"}},
                        {"avoid_walls", {"random", "lattice", "stream"}},
                        {"count", {"random"}},
                        {"mass", {"random"}},
                        {"volume_fraction", {"random"}},
                        {"spacing", {"lattice"}},
                        {"positions", {"list"}},
                        {"mass_rate", {"stream"}},
                        {"rate", {"stream"}},
                        {"stop", {"stream"}},
                        {"total_mass", {"stream"}},
                        {"batch_interval", {"stream"}}});
    readPlacement(s, patternName, in);
    in.velocity = s.vec3("velocity", in.velocity);
    in.angularVelocity = s.vec3("angular_velocity", in.angularVelocity);
    return in;
}

}  // namespace

std::vector<InsertionSpec> readInsertions(const SourceFile& f, const toml::table& root,
                                          const Names& materials,
                                          const std::vector<MaterialSpec>& specs) {
    std::vector<InsertionSpec> insertions;
    Names names("insertion");
    forEachElement(root, "insertion", [&](const toml::table& t, std::size_t i) {
        insertions.push_back(readInsertion(
            Section(
                f, t, elementLabel("insertion", t, i), "",
                {"name", "material", "time", "diameter", "pattern", "region", "avoid_walls",
                 "count", "mass", "volume_fraction", "spacing", "positions", "velocity",
                 "angular_velocity", "mass_rate", "rate", "stop", "total_mass", "batch_interval"}),
            i, names, materials, specs));
    });
    return insertions;
}

}  // namespace sdfdem::scenario_toml
