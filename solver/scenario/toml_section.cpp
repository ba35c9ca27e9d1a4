// One TOML table of the scenario read and checked key by key (toml_section.h).
#include "solver/scenario/toml_section.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace sdfdem::scenario_toml {

void SourceFile::fail(int line, std::string_view label, std::string_view keyPath,
                      std::string_view problem, std::string hint) const {
    std::string subject(label);
    if (!keyPath.empty()) subject += fmt::format("{}key '{}'", label.empty() ? "" : " ", keyPath);
    throw UsageError(subject.empty() ? fmt::format("{}:{}: {}", name, line, problem)
                                     : fmt::format("{}:{}: {}: {}", name, line, subject, problem),
                     hint.empty() ? std::string(kDocsHint) : std::move(hint));
}

int lineOf(const toml::node& n, int fallback) {
    const int line = static_cast<int>(n.source().begin.line);
    return line > 0 ? line : fallback;
}

Section::Section(const SourceFile& file, const toml::table& table, std::string label,
                 std::string prefix, Keys keys)
    : file_(file),
      table_(table),
      label_(std::move(label)),
      prefix_(std::move(prefix)),
      keys_(std::move(keys)) {
    for (const auto& [key, node] : entriesByLine()) {
        if (std::find(keys_.begin(), keys_.end(), key) != keys_.end()) continue;
        const auto suggestion = nearest(key, keys_);
        file_.fail(lineOf(*node, line()), label_, path(key),
                   suggestion ? fmt::format("unknown key; did you mean '{}'?", path(*suggestion))
                              : "unknown key",
                   fmt::format("valid keys here: {}", quotedList(keys_, "'", "and")));
    }
}

std::string Section::where() const {
    std::string w = fmt::format("{}:{} {}", file_.name, line(), label_);
    if (!prefix_.empty()) w += fmt::format(" key {}", prefix_.substr(0, prefix_.size() - 1));
    return w;
}

std::string Section::whereKey(std::string_view key) const {
    return fmt::format("{}:{} {} key {}", file_.name, lineOfKey(key), label_, path(key));
}

std::vector<std::pair<std::string_view, const toml::node*>> Section::entriesByLine() const {
    std::vector<std::pair<std::string_view, const toml::node*>> entries;
    for (const auto& [key, node] : table_) entries.emplace_back(key.str(), &node);
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
        const auto& pa = a.second->source().begin;
        const auto& pb = b.second->source().begin;
        return std::pair(pa.line, pa.column) < std::pair(pb.line, pb.column);
    });
    return entries;
}

void Section::fail(std::string_view key, std::string_view problem, std::string hint) const {
    file_.fail(lineOfKey(key), label_, path(key), problem, std::move(hint));
}

void Section::failAt(const toml::node& n, std::string_view keyPath,
                     std::string_view problem) const {
    file_.fail(lineOf(n, line()), label_, keyPath, problem);
}

void Section::missing(std::string_view key, std::string_view why) const {
    file_.fail(line(), label_, path(key),
               why.empty() ? std::string("required key is missing")
                           : fmt::format("required key is missing ({})", why));
}

// ---- typed values ---------------------------------------------------------------------------

std::optional<double> Section::number(std::string_view key, Range range, bool allowInfinity) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const double v = toNumber(*n, path(key));
    if (std::isnan(v) || (std::isinf(v) && !allowInfinity)) {
        fail(key, fmt::format("must be a finite number, got {}", formatNumber(v)));
    }
    checkRange(key, v, range);
    return v;
}

std::optional<std::int64_t> Section::integer(std::string_view key, std::int64_t min,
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

std::optional<std::string> Section::string(std::string_view key) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const auto* s = n->as_string();
    if (!s) fail(key, fmt::format("expected a string, got {}", describe(*n)));
    if (s->get().empty()) fail(key, "must not be empty");
    return s->get();
}

std::optional<bool> Section::boolean(std::string_view key) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const auto* b = n->as_boolean();
    if (!b) fail(key, fmt::format("expected true or false, got {}", describe(*n)));
    return b->get();
}

std::optional<Vec3Spec> Section::vec3(std::string_view key) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    return toVec3(*n, path(key));
}

Vec3Spec Section::direction(std::string_view key, const Vec3Spec& fallback) const {
    const auto v = vec3(key);
    if (!v) return fallback;
    const double length = std::sqrt((*v)[0] * (*v)[0] + (*v)[1] * (*v)[1] + (*v)[2] * (*v)[2]);
    if (!(length > 0.0)) fail(key, "must be a non-zero vector, got [0, 0, 0]");
    return {(*v)[0] / length, (*v)[1] / length, (*v)[2] / length};
}

const toml::array* Section::array(std::string_view key, std::string_view what) const {
    const toml::node* n = get(key);
    if (!n) return nullptr;
    const auto* a = n->as_array();
    if (!a) fail(key, fmt::format("expected {}, got {}", what, describe(*n)));
    return a;
}

std::optional<std::vector<double>> Section::numbers(std::string_view key) const {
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

std::optional<std::vector<Vec3Spec>> Section::vec3s(std::string_view key) const {
    const toml::array* a = array(key, "an array of [x, y, z] arrays");
    if (!a) return std::nullopt;
    std::vector<Vec3Spec> out;
    for (std::size_t i = 0; i < a->size(); ++i) {
        out.push_back(toVec3((*a)[i], fmt::format("{}[{}]", path(key), i)));
    }
    return out;
}

std::optional<Section> Section::table(std::string_view key, Keys keys) const {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    const auto* t = n->as_table();
    if (!t) fail(key, fmt::format("expected a table {{ ... }}, got {}", describe(*n)));
    return Section(file_, *t, label_, path(key) + ".", std::move(keys));
}

void Section::rejectKeysNotFor(std::string_view selector, std::string_view value,
                               bool explicitValue,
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

// ---- conversions and ranges ------------------------------------------------------------------

double Section::toNumber(const toml::node& n, std::string_view keyPath) const {
    if (const auto* d = n.as_floating_point()) return d->get();
    if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
    failAt(n, keyPath, fmt::format("expected a number, got {}", describe(n)));
}

Vec3Spec Section::toVec3(const toml::node& n, const std::string& keyPath) const {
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

void Section::checkRange(std::string_view key, double v, Range range) const {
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
        case Range::PoissonRatio:
            if (!(v > -1.0 && v <= 0.5)) {
                fail(key,
                     fmt::format("must be in (-1, 0.5] (a stable isotropic solid), got {}", got));
            }
            return;
        case Range::Diameter:
            if (!(v >= 1e-7 && v <= 10.0)) {
                fail(key,
                     fmt::format("must be a particle diameter from 1e-7 m (0.1 µm) to 10 m, "
                                 "got {}",
                                 got),
                     "the scenario's lengths are in metres: 50 µm is 50e-6");
            }
            return;
        case Range::Density:
            if (!(v >= 1.0 && v <= 1e5)) {
                fail(key, fmt::format("must be a density from 1 to 100000 kg/m³, got {}", got),
                     "e.g. 2500 for glass, 7870 for iron");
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

void checkBox(const Section& s, const Vec3Spec& min, const Vec3Spec& max) {
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    for (int i = 0; i < 3; ++i) {
        if (!(max[i] > min[i])) {
            s.fail("max", fmt::format("must be > min in every axis, but {}: max = {} <= min = {}",
                                      kAxis[i], formatNumber(max[i]), formatNumber(min[i])));
        }
    }
}

}  // namespace sdfdem::scenario_toml
