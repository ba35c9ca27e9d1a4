// The text of the scenario reader's messages (toml_text.h).
#include "solver/scenario/toml_text.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

namespace sdfdem::scenario_toml {
namespace {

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

}  // namespace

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

std::string quotedList(const Keys& words, std::string_view quote, std::string_view conjunction) {
    std::string out;
    for (std::size_t i = 0; i < words.size(); ++i) {
        if (i > 0) out += i + 1 == words.size() ? fmt::format(" {} ", conjunction) : ", ";
        out += fmt::format("{}{}{}", quote, words[i], quote);
    }
    return out;
}

namespace {

/// One line of at most `max` characters, runs of spaces squeezed.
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

}  // namespace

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

}  // namespace sdfdem::scenario_toml
