// The scenario file (TOML) → plain Scenario data. docs/scenario.md documents every key.
//
// Why so strict: a DEM run takes hours, and a misspelt key that quietly falls back to its
// default wastes them. So unknown keys, wrong types, missing keys, out-of-range values and
// dangling material names all stop the program before it starts, naming the file, the line and
// the key, and the nearest valid key or value when one is close.
#include "solver/scenario/scenario.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>
#include <utility>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/error.h"

namespace sdfdem {
namespace {

namespace fs = std::filesystem;
using Keys = std::vector<std::string_view>;

constexpr const char* kDocsHint = "docs/scenario.md describes every key";

// ---- text -------------------------------------------------------------------------------------

/// Optimal string alignment distance, case-insensitive: one edit per inserted, deleted,
/// replaced or swapped character, which catches the usual typing slips.
std::size_t editDistance(std::string_view a, std::string_view b) {
    const auto lower = [](char c) { return std::tolower(static_cast<unsigned char>(c)); };
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t cost = lower(a[i - 1]) == lower(b[j - 1]) ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && lower(a[i - 1]) == lower(b[j - 2]) &&
                lower(a[i - 2]) == lower(b[j - 1])) {
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
            }
        }
    }
    return d[a.size()][b.size()];
}

/// The candidate closest to `word`, when it is close enough to be what the user meant; a
/// far-fetched suggestion misleads more than none.
std::optional<std::string_view> nearest(std::string_view word, const Keys& candidates) {
    const std::size_t limit = word.size() <= 4 ? 1 : word.size() <= 8 ? 2 : 3;
    std::optional<std::string_view> best;
    std::size_t bestDistance = limit + 1;
    for (std::string_view c : candidates) {
        const std::size_t d = editDistance(word, c);
        if (d < bestDistance) best = c, bestDistance = d;
    }
    return best;
}

/// Numbers as people write them in TOML: 1e-6, not 1e-06; -2500, not -2500.000000.
std::string formatNumber(double v) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    std::string s = fmt::format("{:.12g}", v);
    const std::size_t e = s.find('e');
    if (e != std::string::npos) {
        std::size_t i = e + 1;
        if (s[i] == '+') s.erase(i, 1);
        if (s[i] == '-') ++i;
        while (i + 1 < s.size() && s[i] == '0') s.erase(i, 1);
    }
    return s;
}

/// "'a', 'b' or 'c'" (or "and": `conjunction`).
std::string quotedList(const Keys& words, std::string_view quote = "'",
                       std::string_view conjunction = "or") {
    std::string out;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i > 0) out += i + 1 == words.size() ? fmt::format(" {} ", conjunction) : ", ";
        out += fmt::format("{}{}{}", quote, words[i], quote);
    }
    return out;
}

std::string truncated(std::string s, std::size_t max = 60) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    s.erase(std::unique(s.begin(), s.end(), [](char a, char b) { return a == ' ' && b == ' '; }),
            s.end());
    if (s.size() > max) s = s.substr(0, max - 3) + "...";
    return s;
}

/// A value as TOML would spell it, shortened: [0, -9.81], "1e-6s", { ... }.
std::string render(const toml::node& n) {
    if (const auto* s = n.as_string()) return fmt::format("\"{}\"", s->get());
    if (const auto* i = n.as_integer()) return std::to_string(i->get());
    if (const auto* d = n.as_floating_point()) return formatNumber(d->get());
    if (const auto* b = n.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* a = n.as_array()) {
        std::string out = "[";
        for (std::size_t i = 0; i < a->size() && out.size() < 80; ++i) {
            out += (i > 0 ? ", " : "") + render((*a)[i]);
        }
        return out + "]";
    }
    if (n.is_table()) return "{ ... }";
    return "...";  // dates and times: no key takes one
}

/// "a string ("1e-6s")", "an integer (3)", "a table": what the user wrote, for type errors.
std::string describe(const toml::node& n) {
    std::string what;
    switch (n.type()) {
        case toml::node_type::string:
            what = "a string";
            break;
        case toml::node_type::integer:
            what = "an integer";
            break;
        case toml::node_type::floating_point:
            what = "a floating-point number";
            break;
        case toml::node_type::boolean:
            what = "a boolean";
            break;
        case toml::node_type::array:
            what = fmt::format("an array of {}", n.as_array()->size());
            break;
        case toml::node_type::table:
            return "a table";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        default:
            return "nothing";
    }
    return fmt::format("{} ({})", what, truncated(render(n)));
}

// ---- the file and its sections ----------------------------------------------------------------

/// The scenario file being read: its name as the user wrote it (for messages) and its folder
/// (for relative paths).
struct File {
    std::string name;
    fs::path folder;

    /// "drop.toml:14: [[wall]] 'floor' key 'motion.velocty': unknown key; ..."
    [[noreturn]] void fail(int line, std::string_view label, std::string_view keyPath,
                           std::string_view problem, std::string hint = {}) const {
        std::string subject(label);
        if (!keyPath.empty())
            subject += fmt::format("{}key '{}'", label.empty() ? "" : " ", keyPath);
        throw UsageError(subject.empty()
                             ? fmt::format("{}:{}: {}", name, line, problem)
                             : fmt::format("{}:{}: {}: {}", name, line, subject, problem),
                         hint.empty() ? std::string(kDocsHint) : std::move(hint));
    }
};

int lineOf(const toml::node& n, int fallback = 1) {
    const int line = static_cast<int>(n.source().begin.line);
    return line > 0 ? line : fallback;
}

/// Which values a number must take; the message states the rule in the user's terms.
enum class Range { Any, Positive, NonNegative, Restitution, PackingFraction };

/// One TOML table of the scenario: a section ([simulation], one [[wall]]) or a table inside one
/// (a wall's motion, an insertion's diameter). Reads typed values and reports errors against
/// the section's label and the key's dotted path.
class Section {
  public:
    /// Rejects unknown keys at once: a misspelt key must be reported as such, not as the
    /// required key it was meant to be going missing.
    Section(const File& file, const toml::table& table, std::string label, std::string prefix,
            Keys keys)
        : file_(file),
          table_(table),
          label_(std::move(label)),
          prefix_(std::move(prefix)),
          keys_(std::move(keys)) {
        for (const auto& [key, node] : entriesByLine()) {
            if (std::find(keys_.begin(), keys_.end(), key) != keys_.end()) continue;
            const auto suggestion = nearest(key, keys_);
            file_.fail(lineOf(*node, line()), label_, path(key),
                       suggestion
                           ? fmt::format("unknown key; did you mean '{}'?", path(*suggestion))
                           : "unknown key",
                       fmt::format("valid keys here: {}", quotedList(keys_, "'", "and")));
        }
    }

    const File& file() const { return file_; }
    int line() const { return lineOf(table_); }
    std::string path(std::string_view key) const { return prefix_ + std::string(key); }
    const toml::node* get(std::string_view key) const { return table_.get(key); }
    bool has(std::string_view key) const { return get(key) != nullptr; }
    int lineOfKey(std::string_view key) const {
        const toml::node* n = get(key);
        return n ? lineOf(*n, line()) : line();
    }

    /// "drop.toml:12 [[wall]] 'floor'" (or "... key motion" for a table inside a section).
    std::string where() const {
        std::string w = fmt::format("{}:{} {}", file_.name, line(), label_);
        if (!prefix_.empty()) w += fmt::format(" key {}", prefix_.substr(0, prefix_.size() - 1));
        return w;
    }
    /// "drop.toml:14 [[wall]] 'floor' key grid"
    std::string whereKey(std::string_view key) const {
        return fmt::format("{}:{} {} key {}", file_.name, lineOfKey(key), label_, path(key));
    }

    /// The keys present, in the order they appear in the file (toml++ sorts them by name), so
    /// that of several faults the first one in the file is reported.
    std::vector<std::pair<std::string_view, const toml::node*>> entriesByLine() const {
        std::vector<std::pair<std::string_view, const toml::node*>> entries;
        for (const auto& [key, node] : table_) entries.emplace_back(key.str(), &node);
        std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
            const auto& pa = a.second->source().begin;
            const auto& pb = b.second->source().begin;
            return std::pair(pa.line, pa.column) < std::pair(pb.line, pb.column);
        });
        return entries;
    }

    [[noreturn]] void fail(std::string_view key, std::string_view problem,
                           std::string hint = {}) const {
        file_.fail(lineOfKey(key), label_, path(key), problem, std::move(hint));
    }
    [[noreturn]] void failAt(const toml::node& n, std::string_view keyPath,
                             std::string_view problem) const {
        file_.fail(lineOf(n, line()), label_, keyPath, problem);
    }
    /// Missing keys are reported at the section's own line: there is no line of theirs.
    [[noreturn]] void missing(std::string_view key, std::string_view why = {}) const {
        file_.fail(line(), label_, path(key),
                   why.empty() ? std::string("required key is missing")
                               : fmt::format("required key is missing ({})", why));
    }

    // ---- typed values; each returns nullopt when the key is absent ----

    std::optional<double> number(std::string_view key, Range range = Range::Any,
                                 bool allowInfinity = false) const {
        const toml::node* n = get(key);
        if (!n) return std::nullopt;
        const double v = toNumber(*n, path(key));
        if (std::isnan(v) || (std::isinf(v) && !allowInfinity)) {
            fail(key, fmt::format("must be a finite number, got {}", formatNumber(v)));
        }
        checkRange(key, v, range);
        return v;
    }
    double number(std::string_view key, double fallback, Range range = Range::Any) const {
        return number(key, range).value_or(fallback);
    }
    double requiredNumber(std::string_view key, Range range = Range::Any,
                          std::string_view why = {}) const {
        if (!has(key)) missing(key, why);
        return *number(key, range);
    }

    std::optional<std::int64_t> integer(std::string_view key, std::int64_t min,
                                        std::int64_t max) const {
        const toml::node* n = get(key);
        if (!n) return std::nullopt;
        const auto* i = n->as_integer();
        if (!i) fail(key, fmt::format("expected an integer, got {}", describe(*n)));
        const std::int64_t v = i->get();
        if (v < min) fail(key, fmt::format("must be >= {}, got {}", min, v));
        if (v > max) fail(key, fmt::format("must be <= {}, got {}", max, v));
        return v;
    }

    std::optional<std::string> string(std::string_view key) const {
        const toml::node* n = get(key);
        if (!n) return std::nullopt;
        const auto* s = n->as_string();
        if (!s) fail(key, fmt::format("expected a string, got {}", describe(*n)));
        if (s->get().empty()) fail(key, "must not be empty");
        return s->get();
    }
    std::string requiredString(std::string_view key) const {
        if (!has(key)) missing(key);
        return *string(key);
    }

    std::optional<bool> boolean(std::string_view key) const {
        const toml::node* n = get(key);
        if (!n) return std::nullopt;
        const auto* b = n->as_boolean();
        if (!b) fail(key, fmt::format("expected true or false, got {}", describe(*n)));
        return b->get();
    }

    std::optional<Vec3Spec> vec3(std::string_view key) const {
        const toml::node* n = get(key);
        if (!n) return std::nullopt;
        return toVec3(*n, path(key));
    }
    Vec3Spec vec3(std::string_view key, const Vec3Spec& fallback) const {
        return vec3(key).value_or(fallback);
    }
    Vec3Spec requiredVec3(std::string_view key, std::string_view why = {}) const {
        if (!has(key)) missing(key, why);
        return *vec3(key);
    }
    /// A direction: non-zero, stored normalised so that no consumer has to remember to.
    Vec3Spec direction(std::string_view key, const Vec3Spec& fallback) const {
        const auto v = vec3(key);
        if (!v) return fallback;
        const double length = std::sqrt((*v)[0] * (*v)[0] + (*v)[1] * (*v)[1] + (*v)[2] * (*v)[2]);
        if (!(length > 0.0)) fail(key, "must be a non-zero vector, got [0, 0, 0]");
        return {(*v)[0] / length, (*v)[1] / length, (*v)[2] / length};
    }

    const toml::array* array(std::string_view key, std::string_view what) const {
        const toml::node* n = get(key);
        if (!n) return nullptr;
        const auto* a = n->as_array();
        if (!a) fail(key, fmt::format("expected {}, got {}", what, describe(*n)));
        return a;
    }
    std::optional<std::vector<double>> numbers(std::string_view key) const {
        const toml::array* a = array(key, "an array of numbers");
        if (!a) return std::nullopt;
        std::vector<double> out;
        for (std::size_t i = 0; i < a->size(); ++i) {
            const std::string elementPath = fmt::format("{}[{}]", path(key), i);
            out.push_back(toNumber((*a)[i], elementPath));
            if (!std::isfinite(out.back())) {
                failAt((*a)[i], elementPath,
                       fmt::format("must be a finite number, got {}", formatNumber(out.back())));
            }
        }
        return out;
    }
    std::optional<std::vector<Vec3Spec>> vec3s(std::string_view key) const {
        const toml::array* a = array(key, "an array of [x, y, z] arrays");
        if (!a) return std::nullopt;
        std::vector<Vec3Spec> out;
        for (std::size_t i = 0; i < a->size(); ++i) {
            out.push_back(toVec3((*a)[i], fmt::format("{}[{}]", path(key), i)));
        }
        return out;
    }

    /// A table inside this one (inline `{ ... }` or a `[wall.motion]` header).
    std::optional<Section> table(std::string_view key, Keys keys) const {
        const toml::node* n = get(key);
        if (!n) return std::nullopt;
        const auto* t = n->as_table();
        if (!t) fail(key, fmt::format("expected a table {{ ... }}, got {}", describe(*n)));
        return Section(file_, *t, label_, path(key) + ".", std::move(keys));
    }

    /// A string naming one of `options`, e.g. type = "keyframes".
    template <class E>
    std::optional<E> choice(std::string_view key,
                            const std::vector<std::pair<std::string_view, E>>& options) const {
        const auto s = string(key);
        if (!s) return std::nullopt;
        Keys names;
        for (const auto& [name, value] : options) {
            if (*s == name) return value;
            names.push_back(name);
        }
        const auto suggestion = nearest(*s, names);
        fail(key, fmt::format("must be {}, got \"{}\"{}", quotedList(names, "\""), *s,
                              suggestion ? fmt::format("; did you mean \"{}\"?", *suggestion)
                                         : std::string()));
    }

    /// Keys that only make sense for some values of a selector key (the motion's `type`, the
    /// insertion's `pattern`): one given for another value is an error, not silently ignored.
    void rejectKeysNotFor(std::string_view selector, std::string_view value, bool explicitValue,
                          const std::map<std::string_view, Keys>& owners) const {
        for (const auto& [key, node] : entriesByLine()) {
            const auto it = owners.find(key);
            if (it == owners.end()) continue;
            const Keys& values = it->second;
            if (std::find(values.begin(), values.end(), value) != values.end()) continue;
            fail(key, fmt::format("this key is for {} = {}, but {} = \"{}\"{}", selector,
                                  quotedList(values, "\""), selector, value,
                                  explicitValue ? "" : " (the default)"));
        }
    }

  private:
    double toNumber(const toml::node& n, std::string_view keyPath) const {
        if (const auto* d = n.as_floating_point()) return d->get();
        if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
        failAt(n, keyPath, fmt::format("expected a number, got {}", describe(n)));
    }

    Vec3Spec toVec3(const toml::node& n, const std::string& keyPath) const {
        const auto* a = n.as_array();
        if (!a || a->size() != 3) {
            failAt(n, keyPath,
                   fmt::format("expected an array of 3 numbers [x, y, z], got {}", describe(n)));
        }
        Vec3Spec v{};
        for (std::size_t i = 0; i < 3; ++i) {
            const std::string elementPath = fmt::format("{}[{}]", keyPath, i);
            v[i] = toNumber((*a)[i], elementPath);
            if (!std::isfinite(v[i])) {
                failAt((*a)[i], elementPath,
                       fmt::format("must be a finite number, got {}", formatNumber(v[i])));
            }
        }
        return v;
    }

    void checkRange(std::string_view key, double v, Range range) const {
        const std::string got = formatNumber(v);
        switch (range) {
            case Range::Any:
                return;
            case Range::Positive:
                if (!(v > 0.0)) fail(key, fmt::format("must be > 0, got {}", got));
                return;
            case Range::NonNegative:
                if (!(v >= 0.0)) fail(key, fmt::format("must be >= 0, got {}", got));
                return;
            case Range::Restitution:
                if (!(v > 0.0 && v <= 1.0)) {
                    fail(key, fmt::format("must be in (0, 1] (0 < e <= 1), got {}", got));
                }
                return;
            case Range::PackingFraction:
                // Random packings of spheres cannot exceed ~0.64; 0.74 is the densest packing.
                if (!(v > 0.0 && v < 0.74)) {
                    fail(key, fmt::format("must be in (0, 0.74), got {}", got));
                }
                return;
        }
    }

    const File& file_;
    const toml::table& table_;
    std::string label_;
    std::string prefix_;
    Keys keys_;
};

/// "max > min in every axis", reported at the max key.
void checkBox(const Section& s, const Vec3Spec& min, const Vec3Spec& max) {
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
        if (!(max[i] > min[i])) {
            s.fail("max", fmt::format("must be > min in every axis, but {}: max = {} <= min = {}",
                                      kAxis[i], formatNumber(max[i]), formatNumber(min[i])));
        }
    }
}

/// The label of one element of an array of tables: "[[wall]] 'floor'", or "[[wall]] #2"
/// while it has no usable name.
std::string elementLabel(std::string_view kind, const toml::table& t, std::size_t index) {
    if (const auto* name = t.get_as<std::string>("name"); name && !name->get().empty()) {
        return fmt::format("[[{}]] '{}'", kind, name->get());
    }
    return fmt::format("[[{}]] #{}", kind, index + 1);
}

/// The names defined so far, with their lines, to reject duplicates.
class Names {
  public:
    explicit Names(std::string kind) : kind_(std::move(kind)) {}
    void add(const Section& s, std::string_view key, const std::string& name) {
        const auto [it, inserted] = lines_.emplace(name, s.lineOfKey(key));
        if (!inserted) {
            s.fail(key, fmt::format("duplicate {} name '{}' (first defined at line {}); names "
                                    "must be unique",
                                    kind_, name, it->second));
        }
        order_.push_back(name);
    }
    bool contains(const std::string& name) const { return lines_.count(name) > 0; }
    const std::vector<std::string>& list() const { return order_; }

  private:
    std::string kind_;
    std::map<std::string, int> lines_;
    std::vector<std::string> order_;
};

/// A reference to a [[material]] by name; undefined names list the defined ones.
std::string materialRef(const Section& s, const toml::node& n, std::string_view keyPath,
                        const Names& materials) {
    const auto* str = n.as_string();
    if (!str) s.failAt(n, keyPath, fmt::format("expected a material name, got {}", describe(n)));
    const std::string& name = str->get();
    if (materials.contains(name)) return name;
    Keys defined(materials.list().begin(), materials.list().end());
    const auto suggestion = nearest(name, defined);
    s.failAt(n, keyPath,
             fmt::format("undefined material '{}'{}; defined materials: {}", name,
                         suggestion ? fmt::format(" (did you mean '{}'?)", *suggestion) : "",
                         quotedList(defined, "'", "and")));
}

std::string materialRef(const Section& s, std::string_view key, const Names& materials) {
    if (!s.has(key)) s.missing(key);
    return materialRef(s, *s.get(key), s.path(key), materials);
}

// ---- the sections -----------------------------------------------------------------------------

SimulationSpec readSimulation(const Section& s, const fs::path& file) {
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

DomainSpec readDomain(const Section& s) {
    DomainSpec d;
    d.min = s.requiredVec3("min");
    d.max = s.requiredVec3("max");
    checkBox(s, d.min, d.max);
    d.where = s.where();
    return d;
}

ContactSpec readContact(const Section& s) {
    ContactSpec c;
    c.normalStiffness = s.requiredNumber("normal_stiffness", Range::Positive);
    c.tangentialStiffness = s.number("tangential_stiffness", -1.0, Range::Positive);
    const auto absolute = s.choice<bool>("damping", {{"restitution", false}, {"absolute", true}});
    c.absoluteDamping = absolute.value_or(false);
    s.rejectKeysNotFor("damping", c.absoluteDamping ? "absolute" : "restitution",
                       absolute.has_value(),
                       {{"normal_damping", {"absolute"}}, {"tangential_damping", {"absolute"}}});
    if (c.absoluteDamping) {
        c.normalDamping =
            s.requiredNumber("normal_damping", Range::NonNegative, "damping = \"absolute\"");
        c.tangentialDamping = s.number("tangential_damping", c.normalDamping, Range::NonNegative);
    }
    c.where = s.where();
    return c;
}

MaterialSpec readMaterial(const Section& s, Names& names) {
    MaterialSpec m;
    m.name = s.requiredString("name");
    names.add(s, "name", m.name);
    m.density = s.requiredNumber("density", Range::Positive);
    m.restitution = s.number("restitution", m.restitution, Range::Restitution);
    m.friction = s.number("friction", m.friction, Range::NonNegative);
    m.rollingFriction = s.number("rolling_friction", m.rollingFriction, Range::NonNegative);
    m.where = s.where();
    return m;
}

PairSpec readPair(const Section& s, const Names& materials,
                  std::map<std::pair<std::string, std::string>, int>& seen) {
    PairSpec p;
    const toml::array* names = s.array("materials", "an array of two material names");
    if (!names) s.missing("materials");
    if (names->size() != 2) {
        s.fail("materials", fmt::format("expected two material names, got {}", names->size()));
    }
    p.materialA = materialRef(s, (*names)[0], s.path("materials[0]"), materials);
    p.materialB = materialRef(s, (*names)[1], s.path("materials[1]"), materials);
    const auto key = std::minmax(p.materialA, p.materialB);
    const auto [it, inserted] = seen.emplace(key, s.lineOfKey("materials"));
    if (!inserted) {
        s.fail("materials", fmt::format("the pair '{}'/'{}' is already given at line {}", key.first,
                                        key.second, it->second));
    }
    p.restitution = s.number("restitution", Range::Restitution);
    p.friction = s.number("friction", Range::NonNegative);
    p.rollingFriction = s.number("rolling_friction", Range::NonNegative);
    p.where = s.where();
    return p;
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
        case Type::Keyframes: {
            if (!s.has("times")) s.missing("times", why);
            if (!s.has("positions")) s.missing("positions", why);
            m.times = *s.numbers("times");
            if (m.times.size() < 2) {
                s.fail("times", fmt::format("needs at least 2 times, got {}", m.times.size()));
            }
            for (std::size_t i = 1; i < m.times.size(); ++i) {
                if (!(m.times[i] > m.times[i - 1])) {
                    s.fail("times", fmt::format("must be strictly increasing, but times[{}] = {} "
                                                "<= times[{}] = {}",
                                                i, formatNumber(m.times[i]), i - 1,
                                                formatNumber(m.times[i - 1])));
                }
            }
            m.positions = *s.vec3s("positions");
            if (m.positions.size() != m.times.size()) {
                s.fail("positions", fmt::format("has {} entries but 'times' has {}: give one "
                                                "position offset per time",
                                                m.positions.size(), m.times.size()));
            }
            break;
        }
        case Type::Rotation:
            m.axis = s.direction("axis", m.axis);
            m.center = s.vec3("center", m.center);
            m.angularVelocity = s.requiredNumber("angular_velocity", Range::Any, why);
            break;
    }
    if (m.type == Type::Velocity || m.type == Type::Rotation) {
        m.start = s.number("start", 0.0, Range::NonNegative);
        if (const auto stop = s.number("stop", Range::Any, /*allowInfinity=*/true)) {
            if (!(*stop > m.start)) {
                s.fail("stop", fmt::format("must be > start ({}), got {}", formatNumber(m.start),
                                           formatNumber(*stop)));
            }
            m.stop = *stop;
        }
    }
    m.where = s.where();
    return m;
}

WallSpec readWall(const Section& s, Names& names, const Names& materials) {
    WallSpec w;
    w.name = s.requiredString("name");
    names.add(s, "name", w.name);
    w.where = s.where();

    if (s.has("grid") && s.has("plane")) {
        const bool gridFirst = s.lineOfKey("grid") <= s.lineOfKey("plane");
        s.fail(gridFirst ? "plane" : "grid",
               "'grid' and 'plane' exclude each other: give exactly one");
    }
    if (const auto grid = s.string("grid")) {
        w.kind = WallSpec::Kind::Grid;
        fs::path path = fs::path(*grid);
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
        w.gridFile = path;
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

    w.material = materialRef(s, "material", materials);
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

DiameterSpec readDiameter(const Section& s) {
    using Distribution = DiameterSpec::Distribution;
    DiameterSpec d;
    d.where = s.whereKey("diameter");
    const toml::node* n = s.get("diameter");
    if (!n) s.missing("diameter");
    if (n->is_number()) {
        d.value = *s.number("diameter", Range::Positive);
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
    const std::string why = fmt::format("distribution = \"{}\"", name);
    if (d.distribution == Distribution::Uniform) {
        d.min = t.requiredNumber("min", Range::Positive, why);
        d.max = t.requiredNumber("max", Range::Positive, why);
        if (!(d.max > d.min)) {
            t.fail("max", fmt::format("must be > min ({}), got {}", formatNumber(d.min),
                                      formatNumber(d.max)));
        }
    } else {
        d.mean = t.requiredNumber("mean", Range::Positive, why);
        d.std = t.requiredNumber("std", Range::NonNegative, why);
        d.min = t.number("min", 0.0, Range::NonNegative);
        d.max = t.number("max", 0.0, Range::NonNegative);
        if (d.min > 0.0 && d.max > 0.0 && !(d.max > d.min)) {
            t.fail("max", fmt::format("must be > min ({}), got {}", formatNumber(d.min),
                                      formatNumber(d.max)));
        }
    }
    return d;
}

/// The largest diameter an insertion can produce, when bounded.
std::optional<double> largestDiameter(const DiameterSpec& d) {
    if (d.distribution == DiameterSpec::Distribution::Fixed) return d.value;
    if (d.max > 0.0) return d.max;
    return std::nullopt;
}

InsertionSpec readInsertion(const Section& s, std::size_t index, Names& names,
                            const Names& materials) {
    using Pattern = InsertionSpec::Pattern;
    InsertionSpec in;
    in.name = s.string("name").value_or(fmt::format("insertion {}", index + 1));
    names.add(s, "name", in.name);
    in.where = s.where();
    in.material = materialRef(s, "material", materials);
    in.time = s.number("time", 0.0, Range::NonNegative);
    in.diameter = readDiameter(s);

    const auto pattern = s.choice<Pattern>(
        "pattern",
        {{"random", Pattern::Random}, {"lattice", Pattern::Lattice}, {"list", Pattern::List}});
    in.pattern = pattern.value_or(Pattern::Random);
    const std::string patternName = s.string("pattern").value_or("random");
    s.rejectKeysNotFor("pattern", patternName, pattern.has_value(),
                       {{"region", {"random", "lattice"}},
                        {"avoid_walls", {"random", "lattice"}},
                        {"count", {"random"}},
                        {"mass", {"random"}},
                        {"volume_fraction", {"random"}},
                        {"spacing", {"lattice"}},
                        {"positions", {"list"}}});
    const std::string why = fmt::format("pattern = \"{}\"", patternName);

    if (in.pattern == Pattern::Random || in.pattern == Pattern::Lattice) {
        const auto region = s.table("region", {"min", "max"});
        if (!region) s.missing("region", why);
        in.regionMin = region->requiredVec3("min");
        in.regionMax = region->requiredVec3("max");
        checkBox(*region, in.regionMin, in.regionMax);
        in.avoidWalls = s.boolean("avoid_walls").value_or(true);
    }
    switch (in.pattern) {
        case Pattern::Random: {
            // Exactly one way to say how many: the first in the file wins the argument.
            std::vector<std::string_view> given;
            for (const auto& [key, node] : s.entriesByLine()) {
                if (key == "count" || key == "mass" || key == "volume_fraction")
                    given.push_back(key);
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
            break;
        }
        case Pattern::Lattice:
            in.latticeSpacing = s.requiredNumber("spacing", Range::Positive, why);
            if (const auto dmax = largestDiameter(in.diameter); dmax && in.latticeSpacing < *dmax) {
                s.fail("spacing",
                       fmt::format("must be >= the largest diameter ({} m), got {}: neighbouring "
                                   "particles would overlap",
                                   formatNumber(*dmax), formatNumber(in.latticeSpacing)));
            }
            break;
        case Pattern::List:
            if (!s.has("positions")) s.missing("positions", why);
            in.positions = *s.vec3s("positions");
            if (in.positions.empty()) s.fail("positions", "needs at least one position");
            break;
    }
    in.velocity = s.vec3("velocity", in.velocity);
    in.angularVelocity = s.vec3("angular_velocity", in.angularVelocity);
    return in;
}

OutputSpec readOutput(const Section& s) {
    OutputSpec o;
    o.snapshotInterval = s.number("snapshot_interval", 0.0, Range::NonNegative);
    o.seriesInterval = s.number("series_interval", 0.0, Range::NonNegative);
    o.checkpointInterval = s.number("checkpoint_interval", 0.0, Range::NonNegative);
    o.wallSurfaces = s.boolean("wall_surfaces").value_or(true);
    return o;
}

DieFillSpec readDieFill(const Section& s, const std::vector<WallSpec>& walls) {
    DieFillSpec d;
    d.enabled = true;
    d.where = s.where();
    auto wallRef = [&](std::string_view key) {
        const std::string name = s.requiredString(key);
        for (const WallSpec& w : walls)
            if (w.name == name) return name;
        std::vector<std::string> names;
        for (const WallSpec& w : walls) names.push_back("'" + w.name + "'");
        s.fail(key, fmt::format("no [[wall]] named '{}'", name),
               fmt::format("walls: {}", fmt::join(names, ", ")));
        return name;
    };
    d.dieWall = wallRef("die");
    d.shoeWall = wallRef("shoe");
    for (const WallSpec& w : walls)
        if (w.name == d.shoeWall && w.motion.type != MotionSpec::Type::Fixed)
            s.fail("shoe", fmt::format("wall '{}' has its own [wall.motion]; [die_fill] moves the "
                                       "shoe itself",
                                       d.shoeWall),
                   "remove the shoe's motion table");
    const auto cavity = s.table("cavity", {"min", "max"});
    if (!cavity) s.missing("cavity", "a box around the die cavity whose top is the table top");
    d.cavityMin = cavity->requiredVec3("min");
    d.cavityMax = cavity->requiredVec3("max");
    checkBox(*cavity, d.cavityMin, d.cavityMax);
    const auto inner = s.table("shoe_inner", {"min", "max"});
    if (!inner) s.missing("shoe_inner", "the shoe's interior as a box in the shoe's own frame");
    d.shoeInnerMin = inner->requiredVec3("min");
    d.shoeInnerMax = inner->requiredVec3("max");
    checkBox(*inner, d.shoeInnerMin, d.shoeInnerMax);
    d.shoeSpeed = s.number("shoe_speed", d.shoeSpeed, Range::Positive);
    d.stroke = s.requiredNumber("stroke", Range::Positive);
    d.settledKineticEnergy =
        s.number("settled_kinetic_energy", d.settledKineticEnergy, Range::Positive);
    d.restKineticEnergy = s.number("rest_kinetic_energy", d.restKineticEnergy, Range::Positive);
    d.minSettleTime = s.number("min_settle_time", d.minSettleTime, Range::NonNegative);
    d.measureInterval = s.number("measure_interval", d.measureInterval, Range::Positive);
    if (const auto views = s.numbers("front_views")) {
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
    return d;
}

// ---- the top level ----------------------------------------------------------------------------

const Keys kTables = {"simulation", "domain", "contact", "output", "die_fill"};
const Keys kArrays = {"material", "pair", "wall", "insertion"};

std::string headerOf(std::string_view name) {
    const bool isArray = std::find(kArrays.begin(), kArrays.end(), name) != kArrays.end();
    return fmt::format(isArray ? "[[{}]]" : "[{}]", name);
}

/// Top-level keys are sections: report unknown ones as sections, with the header to write.
void checkTopLevel(const File& file, const toml::table& root) {
    Keys all = kTables;
    all.insert(all.end(), kArrays.begin(), kArrays.end());
    for (const auto& [key, node] : root) {
        const std::string_view name = key.str();
        const int line = lineOf(node);
        if (std::find(all.begin(), all.end(), name) == all.end()) {
            const auto suggestion = nearest(name, all);
            const std::string what = node.is_table()             ? fmt::format("[{}]", name)
                                     : node.is_array_of_tables() ? fmt::format("[[{}]]", name)
                                                                 : fmt::format("key '{}'", name);
            file.fail(
                line, {}, {},
                fmt::format(
                    "unknown section {}{}", what,
                    suggestion ? fmt::format("; did you mean {}?", headerOf(*suggestion)) : ""),
                "sections: [simulation], [domain], [contact], [[material]], [[pair]], "
                "[[wall]], [[insertion]], [output], [die_fill]");
        }
        const bool isArray = std::find(kArrays.begin(), kArrays.end(), name) != kArrays.end();
        if (isArray && !node.is_array_of_tables()) {
            file.fail(line, {}, {},
                      fmt::format("{} must be an array of tables: write [[{}]], once per {}, got "
                                  "{}",
                                  name, name, name, describe(node)));
        }
        if (!isArray && !node.is_table()) {
            file.fail(
                line, {}, {},
                fmt::format("{} must be a table: write [{}], got {}", name, name, describe(node)));
        }
    }
}

const toml::table& requiredTable(const File& file, const toml::table& root, std::string_view name) {
    const auto* t = root.get_as<toml::table>(name);
    if (!t) {
        throw UsageError(fmt::format("{}: missing required section [{}]", file.name, name),
                         kDocsHint);
    }
    return *t;
}

/// Calls `read(table, index)` for every element of an array of tables.
template <class F>
void forEachElement(const toml::table& root, std::string_view name, F read) {
    const auto* array = root.get_as<toml::array>(name);
    if (!array) return;
    for (std::size_t i = 0; i < array->size(); ++i) read(*(*array)[i].as_table(), i);
}

}  // namespace

Scenario parseScenario(const std::string& text, const std::filesystem::path& file) {
    const File f{file.string(), file.parent_path()};
    toml::table root;
    try {
        root = toml::parse(std::string_view(text), std::string_view(f.name));
    } catch (const toml::parse_error& e) {
        throw UsageError(fmt::format("{}:{}: TOML syntax error: {}", f.name, e.source().begin.line,
                                     e.description()),
                         "see https://toml.io for the syntax; docs/scenario.md for the keys");
    }
    checkTopLevel(f, root);

    Scenario s;
    s.file = file;
    s.text = text;
    s.simulation =
        readSimulation(Section(f, requiredTable(f, root, "simulation"), "[simulation]", "",
                               {"name", "time_step", "end_time", "gravity", "seed", "threads",
                                "skin", "reorder_every"}),
                       file);
    s.domain =
        readDomain(Section(f, requiredTable(f, root, "domain"), "[domain]", "", {"min", "max"}));
    s.contact = readContact(Section(f, requiredTable(f, root, "contact"), "[contact]", "",
                                    {"normal_stiffness", "tangential_stiffness", "damping",
                                     "normal_damping", "tangential_damping"}));

    Names materials("material");
    forEachElement(root, "material", [&](const toml::table& t, std::size_t i) {
        s.materials.push_back(readMaterial(
            Section(f, t, elementLabel("material", t, i), "",
                    {"name", "density", "restitution", "friction", "rolling_friction"}),
            materials));
    });
    if (s.materials.empty()) {
        throw UsageError(fmt::format("{}: no [[material]] section: define at least one", f.name),
                         kDocsHint);
    }

    std::map<std::pair<std::string, std::string>, int> pairsSeen;
    forEachElement(root, "pair", [&](const toml::table& t, std::size_t i) {
        std::string label = fmt::format("[[pair]] #{}", i + 1);
        if (const auto* m = t.get_as<toml::array>("materials");
            m && m->size() == 2 && (*m)[0].is_string() && (*m)[1].is_string()) {
            label = fmt::format("[[pair]] ['{}', '{}']", (*m)[0].as_string()->get(),
                                (*m)[1].as_string()->get());
        }
        s.pairs.push_back(readPair(
            Section(f, t, label, "", {"materials", "restitution", "friction", "rolling_friction"}),
            materials, pairsSeen));
    });

    Names walls("wall");
    forEachElement(root, "wall", [&](const toml::table& t, std::size_t i) {
        s.walls.push_back(readWall(Section(f, t, elementLabel("wall", t, i), "",
                                           {"name", "grid", "grid_name", "plane", "material",
                                            "position", "rotation", "motion"}),
                                   walls, materials));
    });

    Names insertions("insertion");
    forEachElement(root, "insertion", [&](const toml::table& t, std::size_t i) {
        s.insertions.push_back(
            readInsertion(Section(f, t, elementLabel("insertion", t, i), "",
                                  {"name", "material", "time", "diameter", "pattern", "region",
                                   "avoid_walls", "count", "mass", "volume_fraction", "spacing",
                                   "positions", "velocity", "angular_velocity"}),
                          i, insertions, materials));
    });

    if (const auto* output = root.get_as<toml::table>("output")) {
        s.output = readOutput(Section(
            f, *output, "[output]", "",
            {"snapshot_interval", "series_interval", "checkpoint_interval", "wall_surfaces"}));
    }
    if (const auto* dieFill = root.get_as<toml::table>("die_fill")) {
        s.dieFill = readDieFill(
            Section(f, *dieFill, "[die_fill]", "",
                    {"die", "shoe", "cavity", "shoe_inner", "shoe_speed", "stroke",
                     "settled_kinetic_energy", "rest_kinetic_energy", "min_settle_time",
                     "measure_interval", "front_views"}),
            s.walls);
    }
    return s;
}

Scenario loadScenarioFile(const std::filesystem::path& file) {
    std::error_code ec;
    const auto status = fs::status(file, ec);
    if (!fs::exists(status)) {
        throw UsageError(fmt::format("{}: no such file", file.string()),
                         "give the path of a scenario .toml file (docs/scenario.md)");
    }
    if (fs::is_directory(status)) {
        throw UsageError(fmt::format("{}: is a directory, not a scenario file", file.string()),
                         "give the path of a scenario .toml file (docs/scenario.md)");
    }
    std::ifstream in(file, std::ios::binary);
    if (!in) {
        throw UsageError(fmt::format("{}: cannot open: {}", file.string(), std::strerror(errno)),
                         "check the file's permissions");
    }
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) {
        throw UsageError(fmt::format("{}: cannot read: {}", file.string(), std::strerror(errno)));
    }
    return parseScenario(text.str(), file);
}

}  // namespace sdfdem
