// How the scenario reader spells things in its messages: numbers as people write them in TOML,
// the value the user wrote ("a string ("1e-6s")"), lists of keys, and the nearest valid key
// to a misspelt one. Internal to sdfdem_scenario.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace sdfdem::scenario_toml {

/// Key names (or option names) as the reader compares them.
using Keys = std::vector<std::string_view>;

/// The candidate closest to `word` (case-insensitive edit distance), when it is close enough to
/// be what the user meant; a far-fetched suggestion misleads more than none.
std::optional<std::string_view> nearest(std::string_view word, const Keys& candidates);

/// Numbers as people write them in TOML: 1e-6, not 1e-06; -2500, not -2500.000000.
std::string formatNumber(double v);

/// "'a', 'b' or 'c'" (or "and": `conjunction`).
std::string quotedList(const Keys& words, std::string_view quote = "'",
                       std::string_view conjunction = "or");

/// "a string ("1e-6s")", "an integer (3)", "a table": what the user wrote, for type errors.
std::string describe(const toml::node& n);

}  // namespace sdfdem::scenario_toml
