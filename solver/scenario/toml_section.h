// The generic part of the scenario reader: one TOML table checked against the keys it may hold,
// its values read with their types and ranges, and every fault reported as
// "file:line: label key 'path': problem" with a hint. The section readers (*_sections.cpp)
// say which keys a section has and what they mean; this says how a key is read and how a
// mistake is reported. Internal to sdfdem_scenario.
//
// Example:
//   const Section s(file, table, "[domain]", "", {"min", "max"});  // unknown keys: error
//   const Vec3Spec min = s.requiredVec3("min");
//   const double e = s.number("restitution", 0.5, Range::Restitution);
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "solver/scenario/scenario.h"
#include "solver/scenario/toml_text.h"

namespace sdfdem::scenario_toml {

inline constexpr const char* kDocsHint = "docs/scenario.md describes every key";

/// The scenario file being read: its name as the user wrote it (for messages) and its folder
/// (for relative paths).
struct SourceFile {
    std::string name;
    std::filesystem::path folder;

    /// Throws UsageError "drop.toml:14: [[wall]] 'floor' key 'motion.velocty': unknown key; ..."
    /// with `hint`, or the docs hint when none is given.
    [[noreturn]] void fail(int line, std::string_view label, std::string_view keyPath,
                           std::string_view problem, std::string hint = {}) const;
};

/// The 1-based line a node starts on, `fallback` when toml++ knows none.
int lineOf(const toml::node& n, int fallback = 1);

/// Which values a number must take; the message states the rule in the user's terms.
/// Diameter and Density bound the scales a DEM run can mean (0.1 µm – 10 m; 1 – 100,000 kg/m³):
/// beyond them the contact time or the mass underflows and the run turns to NaN.
enum class Range {
    Any,
    Positive,
    NonNegative,
    Restitution,
    PoissonRatio,
    PackingFraction,
    Diameter,
    Density
};

/// One TOML table of the scenario: a section ([simulation], one [[wall]]) or a table inside one
/// (a wall's motion, an insertion's diameter). Reads typed values and reports errors against
/// the section's label and the key's dotted path.
class Section {
  public:
    /// Rejects unknown keys at once: a misspelt key must be reported as such, not as the
    /// required key it was meant to be going missing.
    Section(const SourceFile& file, const toml::table& table, std::string label, std::string prefix,
            Keys keys);

    const SourceFile& file() const { return file_; }
    int line() const { return lineOf(table_); }
    std::string path(std::string_view key) const { return prefix_ + std::string(key); }
    const toml::node* get(std::string_view key) const { return table_.get(key); }
    bool has(std::string_view key) const { return get(key) != nullptr; }
    int lineOfKey(std::string_view key) const {
        const toml::node* n = get(key);
        return n ? lineOf(*n, line()) : line();
    }

    /// "drop.toml:12 [[wall]] 'floor'" (or "... key motion" for a table inside a section).
    std::string where() const;
    /// "drop.toml:14 [[wall]] 'floor' key grid"
    std::string whereKey(std::string_view key) const;

    /// The keys present, in the order they appear in the file (toml++ sorts them by name), so
    /// that of several faults the first one in the file is reported.
    std::vector<std::pair<std::string_view, const toml::node*>> entriesByLine() const;

    [[noreturn]] void fail(std::string_view key, std::string_view problem,
                           std::string hint = {}) const;
    [[noreturn]] void failAt(const toml::node& n, std::string_view keyPath,
                             std::string_view problem) const;
    /// Missing keys are reported at the section's own line: there is no line of theirs.
    [[noreturn]] void missing(std::string_view key, std::string_view why = {}) const;

    // ---- typed values; each returns nullopt when the key is absent ----

    std::optional<double> number(std::string_view key, Range range = Range::Any,
                                 bool allowInfinity = false) const;
    double number(std::string_view key, double fallback, Range range = Range::Any) const {
        return number(key, range).value_or(fallback);
    }
    double requiredNumber(std::string_view key, Range range = Range::Any,
                          std::string_view why = {}) const {
        if (!has(key)) missing(key, why);
        return *number(key, range);
    }

    std::optional<std::int64_t> integer(std::string_view key, std::int64_t min,
                                        std::int64_t max) const;

    std::optional<std::string> string(std::string_view key) const;
    std::string requiredString(std::string_view key) const {
        if (!has(key)) missing(key);
        return *string(key);
    }

    std::optional<bool> boolean(std::string_view key) const;

    std::optional<Vec3Spec> vec3(std::string_view key) const;
    Vec3Spec vec3(std::string_view key, const Vec3Spec& fallback) const {
        return vec3(key).value_or(fallback);
    }
    Vec3Spec requiredVec3(std::string_view key, std::string_view why = {}) const {
        if (!has(key)) missing(key, why);
        return *vec3(key);
    }
    /// A direction: non-zero, stored normalised so that no consumer has to remember to.
    Vec3Spec direction(std::string_view key, const Vec3Spec& fallback) const;

    /// An array; `what` names the expected content for the type error ("an array of ...").
    const toml::array* array(std::string_view key, std::string_view what) const;
    std::optional<std::vector<double>> numbers(std::string_view key) const;
    std::optional<std::vector<Vec3Spec>> vec3s(std::string_view key) const;

    /// A table inside this one (inline `{ ... }` or a `[wall.motion]` header).
    std::optional<Section> table(std::string_view key, Keys keys) const;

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
                          const std::map<std::string_view, Keys>& owners) const;

  private:
    double toNumber(const toml::node& n, std::string_view keyPath) const;
    Vec3Spec toVec3(const toml::node& n, const std::string& keyPath) const;
    void checkRange(std::string_view key, double v, Range range) const;

    const SourceFile& file_;
    const toml::table& table_;
    std::string label_;
    std::string prefix_;
    Keys keys_;
};

/// "max > min in every axis", reported at the max key.
void checkBox(const Section& s, const Vec3Spec& min, const Vec3Spec& max);

/// Calls `read(table, index)` for every element of an array of tables (checkTopLevel has
/// made sure that each element is a table).
template <class F>
void forEachElement(const toml::table& root, std::string_view name, F read) {
    const auto* array = root.get_as<toml::array>(name);
    if (!array) return;
    for (std::size_t i = 0; i < array->size(); ++i) read(*(*array)[i].as_table(), i);
}

}  // namespace sdfdem::scenario_toml
