// The critical-velocity law of die filling (Wu, Dihoru & Cocks 2003, Powder Technology 134;
// Wu & Cocks 2004): the fill ratio δ — die mass over the mass of a full die at the powder's bulk
// density — is 1 up to a critical shoe speed v_c and falls as a power law above it,
//
//     δ(v) = 1              for v ≤ v_c,
//     δ(v) = (v_c / v)^n    for v > v_c.
//
// fitCriticalVelocity() takes the (v_i, δ_i) of a sweep of die-filling runs (typically 4–8
// speeds, noisy, δ_i possibly slightly above 1) and returns v_c, n and their standard errors. It
// never returns a quietly wrong number: when the data cannot separate v_c from n (no point, or a
// single point, clearly above v_c) the status says so, v_c and n are NaN and only bounds are given.
//
// Usage:
//
//     #include "solver/diefill/critical_velocity_fit.h"
//
//     const std::vector<double> speed = {0.02, 0.05, 0.1, 0.2, 0.4};    // m/s
//     const std::vector<double> fill = {1.01, 0.99, 0.75, 0.31, 0.126};  // die mass / full mass
//     const sdfdem::CriticalVelocityFit fit = sdfdem::fitCriticalVelocity(speed, fill);
//     if (fit.ok()) {
//         fmt::print("v_c = {:.4f} ± {:.4f} m/s, n = {:.3f} ± {:.3f}\n", fit.vc, fit.vcStdError,
//                    fit.n, fit.nStdError);
//     } else {
//         fmt::print("{}\n", fit.message);  // e.g. "fewer than 2 points above v_c: ..."
//     }
#pragma once

#include <utility>
#include <vector>

#include <limits>
#include <string>
#include <vector>

namespace sdfdem {

/// The law itself: 1 for v ≤ v_c, (v_c / v)^n above.
/// @param v   shoe speed, > 0 (any unit, the same as vc)
/// @param vc  critical speed, > 0
/// @param n   exponent of the power law
double criticalVelocityLaw(double v, double vc, double n);

/// The law sampled for a plot: 101 speeds spaced evenly in log v from lo to hi (> 0), and δ
/// at each.
/// Example: auto [v, delta] = sampleCriticalVelocityLaw(fit.vc, fit.n, 0.04, 0.5);
std::pair<std::vector<double>, std::vector<double>> sampleCriticalVelocityLaw(double vc, double n,
                                                                              double lo, double hi);

/// What the data allowed the fit to say.
enum class CriticalVelocityFitStatus {
    Ok,               ///< v_c inside the sweep and ≥ 2 points above it: v_c, n and errors valid
    VcBelowSlowest,   ///< every point is above v_c: v_c is an extrapolation below the sweep
    NoPointAboveVc,   ///< δ never falls with speed: v_c ≥ the fastest speed, n undetermined
    OnePointAboveVc,  ///< one point above v_c: v_c and n not separable, only bounds
    NotTheLaw,        ///< no significant fall of δ with speed (n ≤ 2σ(n)), or δ ≈ const < 1
};

/// Tuning of the fit; the defaults suit every sweep of a handful of speeds.
struct CriticalVelocityFitOptions {
    int gridPointsPerInterval = 64;  ///< start grid: candidate v_c per gap between sorted speeds
    int maxIterations = 200;         ///< Levenberg–Marquardt iterations per start
    double tolerance = 1e-13;        ///< LM stops when the relative step in (ln v_c, n) is below
};

struct CriticalVelocityFit {
    static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

    CriticalVelocityFitStatus status = CriticalVelocityFitStatus::NoPointAboveVc;
    std::string message;  ///< one line for the user: what was fitted, or why it could not be

    double vc = kNaN;            ///< critical speed, same unit as the speeds; NaN unless ok()
    double n = kNaN;             ///< exponent; NaN unless ok()
    double vcStdError = kNaN;    ///< standard error of v_c (= v_c · lnVcStdError, delta method)
    double nStdError = kNaN;     ///< standard error of n
    double lnVcStdError = kNaN;  ///< standard error of ln v_c, the parameter actually fitted
    double correlation = kNaN;   ///< correlation of the estimates of ln v_c and n

    /// Bounds that hold whatever the status (for Ok they bracket v_c by the neighbouring speeds):
    /// v_c ∈ [vcLower, vcUpper), n ≥ nLower (nLower = 0 when nothing bounds n).
    double vcLower = 0.0;
    double vcUpper = std::numeric_limits<double>::infinity();
    double nLower = 0.0;

    double residualRms = 0.0;  ///< RMS of the residuals of ln δ (≈ relative residual of δ)
    int pointsAboveVc = 0;     ///< number of speeds v_i > v_c in the fitted law
    int dof = 0;               ///< degrees of freedom of the residual variance, N − 2
    int iterations = 0;        ///< Levenberg–Marquardt iterations of the accepted start
    /// v_c sits exactly at a data speed whose δ exceeds 1 (a kink of the objective): the standard
    /// errors are then the one-sided ones of the smooth side and understate the uncertainty.
    bool vcAtDataSpeed = false;

    /// True when vc and n are numbers (Ok or VcBelowSlowest).
    bool ok() const {
        return status == CriticalVelocityFitStatus::Ok ||
               status == CriticalVelocityFitStatus::VcBelowSlowest;
    }
};

/// Least-squares fit of the critical-velocity law to a sweep of die fills, in log space.
/// @param speed    shoe speeds v_i, all > 0, finite and distinct, any order (≥ 3 of them)
/// @param fill     fill ratios δ_i at those speeds, all > 0 and finite (values > 1 are fine)
/// @param options  start grid and Levenberg–Marquardt settings
/// @return v_c, n, standard errors from s²(JᵀJ)⁻¹, residual RMS, status and message
/// @throws UsageError when the sizes differ, there are fewer than 3 points, a speed is ≤ 0,
///         non-finite or repeated, or a fill ratio is ≤ 0 or non-finite
CriticalVelocityFit fitCriticalVelocity(const std::vector<double>& speed,
                                        const std::vector<double>& fill,
                                        const CriticalVelocityFitOptions& options = {});

}  // namespace sdfdem
