#include "imaging/ticks.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "imaging/text.h"

namespace sdfdem {

namespace {

int tickCount(double lo, double hi, double step) {
    const double eps = 1e-9 * (hi - lo);
    return static_cast<int>(std::floor((hi + eps) / step) - std::ceil((lo - eps) / step)) + 1;
}

// Smallest number of decimals that prints every value exactly (up to rounding noise).
int decimalsFor(const std::vector<double>& values, int maxDecimals = 12) {
    for (int d = 0; d < maxDecimals; ++d) {
        const double scale = std::pow(10.0, d);
        bool exact = true;
        for (double v : values) {
            const double s = v * scale;
            if (std::abs(s - std::round(s)) > 1e-6 * std::max(1.0, std::abs(s))) exact = false;
        }
        if (exact) return d;
    }
    return maxDecimals;
}

const char* kSuperscripts[10] = {"⁰", "¹", "²", "³", "⁴", "⁵", "⁶", "⁷", "⁸", "⁹"};

std::string superscript(int exponent) {
    std::string out = exponent < 0 ? "⁻" : "";
    for (char c : std::to_string(std::abs(exponent))) out += kSuperscripts[c - '0'];
    return out;
}

}  // namespace

double niceStep(double lo, double hi, int maxTicks) {
    if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return 0.0;
    maxTicks = std::max(maxTicks, 2);
    const double range = hi - lo;
    // Start a few decades below the range and take the first candidate that fits.
    for (int k = static_cast<int>(std::floor(std::log10(range))) - 3;; ++k) {
        for (double m : {1.0, 2.0, 2.5, 5.0}) {
            const double step = m * std::pow(10.0, k);
            if (tickCount(lo, hi, step) <= maxTicks) return step;
        }
    }
}

std::vector<double> niceTicks(double lo, double hi, int maxTicks) {
    const double step = niceStep(lo, hi, maxTicks);
    std::vector<double> ticks;
    if (step <= 0) return ticks;
    const double eps = 1e-9 * (hi - lo);
    const long first = static_cast<long>(std::ceil((lo - eps) / step));
    const long last = static_cast<long>(std::floor((hi + eps) / step));
    for (long i = first; i <= last; ++i) {
        // i × step rather than accumulating, so 0.1 × 3 stays 0.30000000000000004 at worst
        // and zero is exactly zero.
        ticks.push_back(i == 0 ? 0.0 : static_cast<double>(i) * step);
    }
    return ticks;
}

LogTicks logTicks(double lo, double hi, int maxTicks) {
    LogTicks out;
    if (!(lo > 0) || !(hi > lo) || !std::isfinite(hi)) return out;
    const double eps = 1e-9;
    const int k0 = static_cast<int>(std::floor(std::log10(lo))) - 1;
    const int k1 = static_cast<int>(std::ceil(std::log10(hi))) + 1;
    auto inRange = [&](double v) { return v >= lo * (1 - eps) && v <= hi * (1 + eps); };
    auto collect = [&](const std::vector<int>& mantissas, int stride) {
        std::vector<double> ticks;
        for (int k = k0; k <= k1; ++k) {
            if (stride > 1 && ((k % stride) + stride) % stride != 0) continue;
            for (int m : mantissas) {
                const double v = m * std::pow(10.0, k);
                if (inRange(v)) ticks.push_back(v);
            }
        }
        return ticks;
    };
    auto minorExcept = [&](const std::vector<double>& major) {
        std::vector<double> minor;
        for (double v : collect({1, 2, 3, 4, 5, 6, 7, 8, 9}, 1))
            if (std::none_of(major.begin(), major.end(),
                             [&](double m) { return std::abs(m - v) <= eps * v; }))
                minor.push_back(v);
        return minor;
    };
    for (int stride = 1; stride <= 6; ++stride) {
        std::vector<double> decades = collect({1}, stride);
        if (static_cast<int>(decades.size()) > maxTicks) continue;
        if (decades.size() >= 3) {
            out.major = decades;
            if (stride == 1) out.minor = minorExcept(out.major);
            return out;
        }
        break;
    }
    for (const std::vector<int>& mantissas :
         {std::vector<int>{1, 2, 5}, std::vector<int>{1, 2, 3, 4, 5, 6, 7, 8, 9}}) {
        std::vector<double> ticks = collect(mantissas, 1);
        if (ticks.size() >= 3 && static_cast<int>(ticks.size()) <= maxTicks) {
            out.major = ticks;
            out.minor = minorExcept(out.major);
            return out;
        }
    }
    for (double v : niceTicks(lo, hi, maxTicks))
        if (v > 0) out.major.push_back(v);
    out.minor = minorExcept(out.major);
    return out;
}

std::vector<std::string> tickLabels(const std::vector<double>& ticks) {
    std::vector<std::string> labels;
    if (ticks.empty()) return labels;
    double largest = 0;
    for (double v : ticks) largest = std::max(largest, std::abs(v));
    const int exponent = largest > 0 ? static_cast<int>(std::floor(std::log10(largest))) : 0;
    if (exponent >= 5 || exponent <= -4) {
        // One power of ten for the whole axis keeps the labels short and comparable.
        std::vector<double> mantissas;
        for (double v : ticks) mantissas.push_back(v / std::pow(10.0, exponent));
        const int d = decimalsFor(mantissas, 6);
        for (double m : mantissas) {
            labels.push_back(m == 0 ? std::string("0")
                                    : withMinusSign(fmt::format("{:.{}f}", m, d)) + "×10" +
                                          superscript(exponent));
        }
        return labels;
    }
    const int d = decimalsFor(ticks, 8);
    for (double v : ticks) labels.push_back(withMinusSign(fmt::format("{:.{}f}", v, d)));
    return labels;
}

std::vector<std::string> logTickLabels(const std::vector<double>& ticks) {
    // One style per axis: "1000" next to "10⁴" would read as two different scales.
    const bool plain = std::all_of(ticks.begin(), ticks.end(),
                                   [](double v) { return v >= 1e-3 * (1 - 1e-9) && v < 1e4; });
    std::vector<std::string> labels;
    for (double v : ticks) {
        if (plain) {
            labels.push_back(fmt::format("{:.{}f}", v, decimalsFor({v}, 8)));
            continue;
        }
        const int k = static_cast<int>(std::floor(std::log10(v) + 1e-9));
        const double m = v / std::pow(10.0, k);
        const std::string power = "10" + superscript(k);
        labels.push_back(std::abs(m - 1) < 1e-6 ? power : fmt::format("{:g}", m) + "×" + power);
    }
    return labels;
}

std::pair<double, double> paddedRange(double lo, double hi, bool logAxis, double pad) {
    if (logAxis) {
        if (!(lo > 0) || !(hi > 0)) return {1.0, 10.0};
        if (hi <= lo) return {lo / 2, lo * 2};
        const double l0 = std::log10(lo), l1 = std::log10(hi), p = pad * (l1 - l0);
        return {std::pow(10.0, l0 - p), std::pow(10.0, l1 + p)};
    }
    if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};
    if (hi <= lo) {
        const double half = lo == 0 ? 1.0 : 0.1 * std::abs(lo);
        return {lo - half, lo + half};
    }
    const double p = pad * (hi - lo);
    return {lo - p, hi + p};
}

}  // namespace sdfdem
