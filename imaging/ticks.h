// Axis ticks a reader expects: round numbers (multiples of 1, 2, 2.5 or 5 × 10^k) on linear
// axes, decades or 1-2-5 sequences on logarithmic ones, and labels with one number of decimals
// per axis, a true minus sign and powers of ten as 10ⁿ.
//
// Example:
//   niceTicks(0.0, 0.43);               // {0, 0.1, 0.2, 0.3, 0.4}
//   tickLabels({0, 0.1, 0.2});          // {"0.0", "0.1", "0.2"}
//   LogTicks t = logTicks(1e-3, 10.0);  // major {1e-3, 1e-2, 0.1, 1, 10}, minor 2e-3 … 9
//   logTickLabels(t.major);             // {"0.001", "0.01", "0.1", "1", "10"}
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace sdfdem {

/// The step niceTicks uses: the smallest of 1, 2, 2.5, 5 × 10^k giving at most maxTicks ticks.
double niceStep(double lo, double hi, int maxTicks);

/// Multiples of niceStep inside [lo, hi] (both ends included up to rounding), ascending;
/// values within rounding of zero are exactly 0. Empty if the range is empty or not finite.
/// @param maxTicks  at most this many ticks (≥ 2)
std::vector<double> niceTicks(double lo, double hi, int maxTicks = 7);

struct LogTicks {
    std::vector<double> major;  ///< labelled
    std::vector<double> minor;  ///< short unlabelled ticks (the other 1…9 × 10^k)
};

/// Ticks of a logarithmic axis over [lo, hi] (0 < lo < hi): decades when the range spans
/// enough of them (every second or third one on long ranges), else 1-2-5 or 1…9 × 10^k, and
/// for less than a decade with too few of those, linear nice ticks.
LogTicks logTicks(double lo, double hi, int maxTicks = 7);

/// Labels for linear ticks: one number of decimals, enough for the step; for very large or
/// small values a common form "1.5×10⁻⁵".
std::vector<std::string> tickLabels(const std::vector<double>& ticks);

/// Labels for log-axis ticks: plain numbers when all lie between 0.001 and 10⁴, else powers
/// of ten for all ("10⁻⁶", "2×10⁵").
std::vector<std::string> logTickLabels(const std::vector<double>& ticks);

/// The axis range for data spanning [lo, hi]: widened by `pad` of the span on each side (on a
/// log axis in log space), and a sensible range around a single value.
std::pair<double, double> paddedRange(double lo, double hi, bool logAxis, double pad = 0.04);

}  // namespace sdfdem
