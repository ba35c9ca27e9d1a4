#include "cli/number_checks.h"

#include <cmath>
#include <cstdlib>
#include <string>

namespace sdfdem::cli {

namespace {

/// The number `text` holds when all of it is one (strtod's syntax), else NaN with `ok` false.
double wholeText(const std::string& text, bool& ok) {
    const char* begin = text.c_str();
    char* end = nullptr;
    const double x = std::strtod(begin, &end);
    ok = end != begin && *end == '\0';
    return x;
}

CLI::Validator finiteAtLeast(bool allowZero) {
    const std::string want = allowZero ? "a finite number >= 0" : "a finite number > 0";
    return CLI::Validator(
        [allowZero, want](std::string& text) -> std::string {
            bool ok = false;
            const double x = wholeText(text, ok);
            if (ok && std::isfinite(x) && (allowZero ? x >= 0.0 : x > 0.0)) return {};
            return "'" + text + "' is not " + want;
        },
        allowZero ? "FINITE>=0" : "FINITE>0");
}

}  // namespace

const CLI::Validator FinitePositive = finiteAtLeast(false);
const CLI::Validator FiniteNonNegative = finiteAtLeast(true);

const CLI::Validator WholeNumber(
    [](std::string& text) -> std::string {
        if (!text.empty() && text.find_first_not_of("0123456789") == std::string::npos) return {};
        return "'" + text + "' is not a whole number >= 0 (digits only)";
    },
    "WHOLE>=0");

}  // namespace sdfdem::cli
