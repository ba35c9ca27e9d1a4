// Checks for the numbers of a command line, as strict as the scenario's keys: a flag's value
// that cannot be meant is refused (exit 2, "--end-time: nan is not a finite number > 0"), never
// ignored. CLI11's own PositiveNumber lets "nan" and "inf" through, and an unsigned option
// takes "-5" as 2^64 − 5.
//
// Example:
//   app.add_option("--end-time", endTime, "...")->check(cli::FinitePositive);
//   app.add_option("--sample", sample, "...")->check(cli::WholeNumber);
#pragma once

#include <CLI/CLI.hpp>

namespace sdfdem::cli {

/// A finite number > 0 (refuses 0, negatives, nan, inf and what is not a number).
extern const CLI::Validator FinitePositive;
/// A finite number ≥ 0.
extern const CLI::Validator FiniteNonNegative;
/// A whole number ≥ 0 in decimal digits, no sign ("100", not "-5", "1e3" or "0x10").
extern const CLI::Validator WholeNumber;

}  // namespace sdfdem::cli
