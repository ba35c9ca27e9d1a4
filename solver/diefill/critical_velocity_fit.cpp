// Fit of the critical-velocity law δ(v) = min(1, (v_c / v)^n) — derivation.
//
// Variables. x_i = ln v_i, y_i = ln δ_i, a = ln v_c, d_i(a) = (x_i − a)₊ = max(x_i − a, 0).
// In log space the law is
//
//     ln δ(x) = −n · (x − a)₊,
//
// zero below v_c and a straight line of slope −n in (ln v, ln δ) above it.
//
// Why residuals of ln δ and not of δ.
//  * The scatter of a die fill is multiplicative: a run scatters by a fraction of its own mass,
//    so ±2 % noise is ±0.02 in δ at a full die but only ±0.005 at δ = 0.25. Residuals of ln δ
//    weigh every speed alike under such noise; residuals of δ would all but ignore the fast,
//    nearly empty dies that carry most of the information on n.
//  * For a fixed v_c the model is linear in n, so the best n is a closed-form 1-D least squares:
//    that gives an exact profile for the start grid and removes n from the search for v_c.
//  * Fitting a = ln v_c rather than v_c keeps v_c > 0 without a constraint and makes the problem
//    scale-free (the same fit in m/s or mm/s).
// The uncertainty is therefore the one of (ln v_c, n) in this same log-space least squares; the
// error of v_c follows by the delta method, σ(v_c) = v_c σ(a).
//
// Objective. With residuals r_i = y_i − model_i = y_i + n d_i(a),
//
//     S(a, n) = Σ_i r_i² = Σ_i (y_i + n d_i)².
//
// Profile in n. ∂S/∂n = 2 Σ (y_i + n d_i) d_i = 0 gives
//
//     n̂(a) = −Σ y_i d_i / Σ d_i²,   S_p(a) = Σ y_i² − (Σ y_i d_i)² / Σ d_i²,
//
// taken with n̂ ≥ 0 (clamped: the law only ever falls with speed; n = 0 is "δ = 1 everywhere").
//
// Gauss–Newton / Levenberg–Marquardt in p = (a, n). The Jacobian of the residuals is
//
//     ∂r_i/∂a = −n · [x_i > a],   ∂r_i/∂n = d_i,
//
// and each step solves (JᵀJ + λ diag JᵀJ) Δp = −Jᵀr, λ shrinking ×10 after an accepted step and
// growing ×10 after a rejected one (S did not decrease, or n would turn ≤ 0).
//
// Why a grid first. S is smooth only between consecutive data speeds: where the set A of points
// above v_c is fixed the model is bilinear in (a, n), but as a crosses a data point x_k the term
// (y_k + n (x_k − a)₊)² has a kink whose one-sided slopes differ by 2 n y_k. So S_p(a) can have
// one local minimum per gap between speeds, and a Newton method started in the wrong gap stays
// there. Within one gap there is at most one: with b = n a the residuals y_i + n x_i − b (i ∈ A)
// are linear in (b, n), S is a convex quadratic q(b, n), and S_p(a) is q minimised along the ray
// b = a n — the squared distance (in q's metric) from q's centre to a ray, unimodal in the ray's
// direction. The start grid therefore samples S_p(a) in every gap (and one sweep-width below the
// slowest speed, where all points are above v_c), and LM runs from the best sample of each gap;
// the lowest S wins.
//
// Two limits of the law are not fits. (1) For a ≥ x_max no point is above v_c and S = S₀ = Σ y²;
// a fit must beat S₀, so data with every δ ≥ 1 (or scattering around 1 without a fall) give
// "no point above v_c", never a made-up v_c.
// (2) For a → −∞ with n (x̄ − a) held fixed, n → 0 and the law tends to a constant ln δ = c: a
// flat line, S → S_flat = Σ (y − ȳ)². If no finite (a, n) beats S_flat the infimum is that limit
// — δ about constant below 1 across the sweep — and LM would run off towards v_c = 0; the fit
// reports that the data do not show the law instead of a v_c ≈ 0. Nearly flat data with a
// slight downward trend do have a finite optimum, but with n within its error of 0 and an
// arbitrary v_c; a fit needs n > 2σ(n) (see the covariance below) to count.
//
// Kinks. A kink at x_k is convex (can hold a minimum) only if y_k > 0, i.e. δ_k > 1. LM then
// creeps towards x_k with shrinking steps; the fit snaps a onto x_k, refits n in closed form and
// flags vcAtDataSpeed.
//
// Covariance. With s² = S / (N − 2) (every point counts, also those below v_c whose residual is
// just their noise around δ = 1; two parameters are fitted),
//
//     C = s² (JᵀJ)⁻¹,   σ(a) = √C_aa, σ(n) = √C_nn, ρ = C_an / (σ(a) σ(n)).
//
// JᵀJ is singular unless at least two points are above v_c: with one point, y_k = −n (x_k − a)
// is one equation for two unknowns, so that case only reports bounds (v_c between the two fastest
// speeds, n at least the slope that puts v_c at the second fastest).
#include "solver/diefill/critical_velocity_fit.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <fmt/format.h>
#include <Eigen/Dense>

#include "core/error.h"

namespace sdfdem {

double criticalVelocityLaw(double v, double vc, double n) {
    return v <= vc ? 1.0 : std::pow(vc / v, n);
}

std::pair<std::vector<double>, std::vector<double>> sampleCriticalVelocityLaw(double vc, double n,
                                                                              double lo,
                                                                              double hi) {
    std::vector<double> v, delta;
    for (int k = 0; k <= 100; ++k) {
        v.push_back(lo * std::pow(hi / lo, k / 100.0));
        delta.push_back(criticalVelocityLaw(v.back(), vc, n));
    }
    return {v, delta};
}

namespace {

constexpr const char* kWhere = "fitCriticalVelocity";

/// One fitted point of the search: parameters and objective.
struct Candidate {
    double a = 0.0;  ///< ln v_c
    double n = 0.0;
    double sse = std::numeric_limits<double>::infinity();  ///< S(a, n)
    int iterations = 0;
};

/// The data in log space, sorted by speed.
struct LogData {
    std::vector<double> x;  ///< ln v, ascending
    std::vector<double> y;  ///< ln δ
    std::vector<double> v;  ///< v, ascending (for messages and bounds)
};

void validate(const std::vector<double>& speed, const std::vector<double>& fill) {
    if (speed.size() != fill.size()) {
        throw UsageError(
            fmt::format("{}: {} speeds but {} fill ratios", kWhere, speed.size(), fill.size()),
            "give one fill ratio per simulated shoe speed");
    }
    if (speed.size() < 3) {
        throw UsageError(fmt::format("{}: {} point(s); the law has two parameters and needs at "
                                     "least 3 points to estimate their errors",
                                     kWhere, speed.size()),
                         "run the die-filling sweep at 3 or more shoe speeds (4–8 is typical)");
    }
    for (std::size_t i = 0; i < speed.size(); ++i) {
        if (!std::isfinite(speed[i]) || speed[i] <= 0.0) {
            throw UsageError(
                fmt::format("{}: speed[{}] = {} must be finite and > 0", kWhere, i, speed[i]),
                "shoe speeds are magnitudes; drop the run or fix its speed");
        }
        if (!std::isfinite(fill[i]) || fill[i] <= 0.0) {
            throw UsageError(fmt::format("{}: fill[{}] = {} (at speed {}) must be finite and > 0",
                                         kWhere, i, fill[i], speed[i]),
                             "the fill ratio is die mass / full-die mass, fitted in log space: "
                             "an empty die (δ = 0) cannot enter, drop that run");
        }
    }
    std::vector<std::size_t> order(speed.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t i, std::size_t j) { return speed[i] < speed[j]; });
    for (std::size_t k = 1; k < order.size(); ++k) {
        if (speed[order[k]] == speed[order[k - 1]]) {
            throw UsageError(fmt::format("{}: speed[{}] and speed[{}] are both {}", kWhere,
                                         order[k - 1], order[k], speed[order[k]]),
                             "average repeated runs at one speed into one fill ratio first");
        }
    }
}

LogData toLogData(const std::vector<double>& speed, const std::vector<double>& fill) {
    std::vector<std::size_t> order(speed.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(),
              [&](std::size_t i, std::size_t j) { return speed[i] < speed[j]; });
    LogData d;
    for (std::size_t i : order) {
        d.v.push_back(speed[i]);
        d.x.push_back(std::log(speed[i]));
        d.y.push_back(std::log(fill[i]));
    }
    return d;
}

double sumOfSquares(const LogData& d, double a, double n) {
    double s = 0.0;
    for (std::size_t i = 0; i < d.x.size(); ++i) {
        const double r = d.y[i] + n * std::max(d.x[i] - a, 0.0);
        s += r * r;
    }
    return s;
}

/// The profile n̂(a) = max(0, −Σ y d / Σ d²) at a fixed a = ln v_c.
double profileExponent(const LogData& d, double a) {
    double yd = 0.0;
    double dd = 0.0;
    for (std::size_t i = 0; i < d.x.size(); ++i) {
        const double di = std::max(d.x[i] - a, 0.0);
        yd += d.y[i] * di;
        dd += di * di;
    }
    return dd > 0.0 ? std::max(0.0, -yd / dd) : 0.0;
}

/// Residuals r_i = y_i + n d_i and their Jacobian with respect to (a, n).
void residuals(const LogData& d, double a, double n, Eigen::VectorXd& r, Eigen::MatrixX2d& jac) {
    const Eigen::Index m = static_cast<Eigen::Index>(d.x.size());
    r.resize(m);
    jac.resize(m, 2);
    for (Eigen::Index i = 0; i < m; ++i) {
        const std::size_t k = static_cast<std::size_t>(i);
        const double di = std::max(d.x[k] - a, 0.0);
        r(i) = d.y[k] + n * di;
        jac(i, 0) = d.x[k] > a ? -n : 0.0;
        jac(i, 1) = di;
    }
}

/// Levenberg–Marquardt from (a0, n0 > 0); keeps n > 0.
Candidate levenbergMarquardt(const LogData& d, double a0, double n0,
                             const CriticalVelocityFitOptions& options) {
    Candidate c{a0, n0, sumOfSquares(d, a0, n0), 0};
    Eigen::VectorXd r;
    Eigen::MatrixX2d jac;
    double lambda = 1e-3;
    for (int it = 0; it < options.maxIterations && c.sse > 0.0; ++it) {
        c.iterations = it + 1;
        residuals(d, c.a, c.n, r, jac);
        const Eigen::Matrix2d jtj = jac.transpose() * jac;
        const Eigen::Vector2d g = jac.transpose() * r;
        // Marquardt's scaling by diag(JᵀJ) makes λ dimensionless; the floor keeps the damped
        // matrix invertible when a column vanishes (no point above v_c: ∂r/∂a = 0).
        const double floor = 1e-12 * std::max(jtj.trace(), 1e-300);
        bool accepted = false;
        while (!accepted && lambda < 1e16) {
            Eigen::Matrix2d damped = jtj;
            damped(0, 0) += lambda * std::max(jtj(0, 0), floor);
            damped(1, 1) += lambda * std::max(jtj(1, 1), floor);
            const Eigen::Vector2d step = damped.ldlt().solve(-g);
            const double a1 = c.a + step(0);
            const double n1 = c.n + step(1);
            const double s1 = (std::isfinite(a1) && n1 > 0.0)
                                  ? sumOfSquares(d, a1, n1)
                                  : std::numeric_limits<double>::infinity();
            if (s1 < c.sse) {
                const bool converged =
                    std::abs(step(0)) <= options.tolerance * (1.0 + std::abs(c.a)) &&
                    std::abs(step(1)) <= options.tolerance * (1.0 + std::abs(c.n));
                c.a = a1;
                c.n = n1;
                c.sse = s1;
                lambda = std::max(lambda * 0.1, 1e-15);
                accepted = true;
                if (converged) return c;
            } else {
                lambda *= 10.0;
            }
        }
        if (!accepted) break;  // no step lowers S: a minimum to machine precision (or a kink)
    }
    return c;
}

/// The best point of the start grid of the profile S_p(a) in each gap between sorted speeds (and
/// in one sweep-width below the slowest), where n̂ > 0.
std::vector<Candidate> gridStarts(const LogData& d, const CriticalVelocityFitOptions& options) {
    const double span = d.x.back() - d.x.front();
    std::vector<double> knots;
    knots.push_back(d.x.front() - span);
    knots.insert(knots.end(), d.x.begin(), d.x.end());
    const int per = std::max(options.gridPointsPerInterval, 1);
    std::vector<Candidate> starts;
    for (std::size_t k = 0; k + 1 < knots.size(); ++k) {
        // Mid-cell samples, never a knot itself: started on a knot, LM would see the one-sided
        // Jacobian of the gap to the right and miss a minimum just left of it.
        Candidate best;
        for (int j = 0; j < per; ++j) {
            const double a = knots[k] + (knots[k + 1] - knots[k]) * (j + 0.5) / per;
            const double n = profileExponent(d, a);
            const double s = sumOfSquares(d, a, n);
            if (n > 0.0 && s < best.sse) best = {a, n, s, 0};
        }
        if (std::isfinite(best.sse)) starts.push_back(best);
    }
    return starts;
}

std::string formatSpeed(double v) {
    return fmt::format("{:.6g}", v);
}

/// LM from the best grid point of every gap (within a gap S_p(a) has at most one minimum, see
/// above, so this reaches every local minimum); the lowest S wins. Then, when LM ended a hair
/// away from a data speed, the optimum is snapped onto that kink; `atDataSpeed` tells whether
/// it is a true kink (δ > 1 there).
Candidate searchOptimum(const LogData& d, const CriticalVelocityFitOptions& options,
                        bool& atDataSpeed) {
    Candidate best;
    for (const Candidate& start : gridStarts(d, options)) {
        const Candidate c = levenbergMarquardt(d, start.a, start.n, options);
        if (c.sse < best.sse) best = c;
    }
    if (!std::isfinite(best.sse)) return best;
    for (std::size_t k = 0; k < d.x.size(); ++k) {
        if (std::abs(best.a - d.x[k]) <= 1e-8 * (1.0 + std::abs(d.x[k]))) {
            const double n = profileExponent(d, d.x[k]);
            const double s = sumOfSquares(d, d.x[k], n);
            if (n > 0.0 && s <= best.sse * (1.0 + 1e-9)) {
                best.a = d.x[k];
                best.n = n;
                best.sse = std::min(s, best.sse);
                atDataSpeed = d.y[k] > 0.0;
            }
        }
    }
    return best;
}

/// The two limits of the law that a fit has to beat (see the top of this file).
struct Limits {
    double s0 = 0.0;       ///< S with no point above v_c: Σ y²
    double yMean = 0.0;    ///< ȳ, the flat limit's ln δ
    double sFlat = 0.0;    ///< S of the flat limit: Σ (y − ȳ)²
    bool allFull = false;  ///< every δ ≥ 1
};

Limits limitsOf(const LogData& d) {
    Limits l;
    for (double yi : d.y) l.s0 += yi * yi;
    l.yMean = std::accumulate(d.y.begin(), d.y.end(), 0.0) / static_cast<double>(d.y.size());
    for (double yi : d.y) l.sFlat += (yi - l.yMean) * (yi - l.yMean);
    l.allFull = std::all_of(d.y.begin(), d.y.end(), [](double yi) { return yi >= 0.0; });
    return l;
}

/// "Not the law", with or without numbers: vc, n, their errors and the bounds are cleared.
CriticalVelocityFit notTheLaw(CriticalVelocityFit fit, const std::string& why) {
    fit.status = CriticalVelocityFitStatus::NotTheLaw;
    fit.vc = fit.n = fit.vcStdError = fit.nStdError = CriticalVelocityFit::kNaN;
    fit.lnVcStdError = fit.correlation = CriticalVelocityFit::kNaN;
    fit.vcLower = 0.0;
    fit.vcUpper = std::numeric_limits<double>::infinity();
    fit.nLower = 0.0;
    fit.vcAtDataSpeed = false;
    fit.pointsAboveVc = 0;
    fit.message = fmt::format(
        "{}; the data do not show the critical-velocity law (check the full-die mass used "
        "for δ, or extend the sweep to slower and faster speeds)",
        why);
    return fit;
}

/// Nothing beats a full die. Either δ scatters around 1 (v_c beyond the sweep) or it sits
/// clearly below 1 at every speed without falling — then the law's best is the flat limit (2)
/// and there is no bound on v_c. "Clearly" is ȳ more than 2 standard errors below 0.
CriticalVelocityFit noPointAboveVc(CriticalVelocityFit fit, const LogData& d, const Limits& l) {
    const double m = static_cast<double>(d.x.size());
    if (!l.allFull) {
        const double sd = std::sqrt(l.sFlat / (m - 1.0));
        if (-l.yMean > 2.0 * sd / std::sqrt(m)) {
            fit.residualRms = std::sqrt(l.sFlat / m);
            return notTheLaw(
                fit,
                fmt::format("δ (mean {:.4g}) stays below a full die and does not fall with speed",
                            std::exp(l.yMean)));
        }
    }
    fit.status = CriticalVelocityFitStatus::NoPointAboveVc;
    fit.residualRms = std::sqrt(l.s0 / m);
    fit.vcLower = d.v.back();
    fit.vcUpper = std::numeric_limits<double>::infinity();
    fit.vcAtDataSpeed = false;
    fit.message = l.allFull ? fmt::format("all points at δ ≥ 1: v_c ≥ max speed {}, n undetermined",
                                          formatSpeed(d.v.back()))
                            : fmt::format(
                                  "δ does not fall with speed beyond its scatter around 1: v_c ≥ "
                                  "max speed {}, n undetermined",
                                  formatSpeed(d.v.back()));
    return fit;
}

/// Only the fastest point is below a full die: y_m = −n (x_m − a) for any a in [x_{m−1}, x_m),
/// so v_c is bracketed by the two fastest speeds and n is at least the slope that puts v_c at
/// the second fastest.
CriticalVelocityFit onePointAboveVc(CriticalVelocityFit fit, const LogData& d) {
    const std::size_t m = d.x.size();
    fit.status = CriticalVelocityFitStatus::OnePointAboveVc;
    fit.vcLower = d.v[m - 2];
    fit.vcUpper = d.v[m - 1];
    fit.nLower = -d.y[m - 1] / (d.x[m - 1] - d.x[m - 2]);
    fit.vcAtDataSpeed = false;
    fit.message = fmt::format(
        "fewer than 2 points above v_c: n and v_c not separable; only a bound: "
        "{} ≤ v_c < {}, n ≥ {:.4g} (add speeds between these two)",
        formatSpeed(fit.vcLower), formatSpeed(fit.vcUpper), fit.nLower);
    return fit;
}

/// v_c, n and their covariance s² (JᵀJ)⁻¹ at the optimum; the strict [x_i > a] makes a kink
/// one-sided.
void setEstimates(CriticalVelocityFit& fit, const LogData& d, const Candidate& best) {
    fit.vc = std::exp(best.a);
    fit.n = best.n;
    Eigen::VectorXd r;
    Eigen::MatrixX2d jac;
    residuals(d, best.a, best.n, r, jac);
    const Eigen::Matrix2d jtj = jac.transpose() * jac;
    const double s2 = best.sse / static_cast<double>(fit.dof);
    const Eigen::Matrix2d cov = s2 * jtj.inverse();
    fit.lnVcStdError = std::sqrt(std::max(cov(0, 0), 0.0));
    fit.nStdError = std::sqrt(std::max(cov(1, 1), 0.0));
    fit.vcStdError = fit.vc * fit.lnVcStdError;
    const double denom = fit.lnVcStdError * fit.nStdError;
    fit.correlation = denom > 0.0 ? cov(0, 1) / denom : 0.0;
}

/// Two or more points above v_c: the estimates with their errors, if n is significant.
CriticalVelocityFit fitWithErrors(CriticalVelocityFit fit, const LogData& d,
                                  const Candidate& best) {
    setEstimates(fit, d, best);
    // A fall of δ with speed within its own scatter is no evidence of the law: the fit would
    // then come with an arbitrary v_c (the line through nearly flat data hits δ = 1 anywhere).
    // 2σ is a lenient test of n > 0 (Student's t with N − 2 dof is wider), so this only catches
    // data with no trend at all.
    constexpr double kSignificance = 2.0;
    if (!(fit.n > kSignificance * fit.nStdError)) {
        return notTheLaw(fit,
                         fmt::format("n = {:.3g} ± {:.2g} is not significantly > 0 (v_c would "
                                     "be {:.3g}): δ does not fall with speed beyond its scatter",
                                     fit.n, fit.nStdError, fit.vc));
    }

    // Neighbouring speeds bracket v_c.
    const auto firstAbove = std::upper_bound(d.v.begin(), d.v.end(), fit.vc);
    fit.vcUpper = *firstAbove;  // above ≥ 2, so there is one
    fit.vcLower = firstAbove == d.v.begin() ? 0.0 : *(firstAbove - 1);

    const std::size_t m = d.x.size();
    const std::string values = fmt::format(
        "v_c = {:.6g} ± {:.2g}, n = {:.6g} ± {:.2g}, {} of {} points above v_c, "
        "rms(ln δ) = {:.3g}",
        fit.vc, fit.vcStdError, fit.n, fit.nStdError, fit.pointsAboveVc, m, fit.residualRms);
    if (fit.pointsAboveVc == static_cast<int>(m)) {
        fit.status = CriticalVelocityFitStatus::VcBelowSlowest;
        fit.message = fmt::format(
            "{}; every point is above v_c, so v_c is extrapolated below the "
            "slowest speed {}",
            values, formatSpeed(d.v.front()));
    } else {
        fit.status = CriticalVelocityFitStatus::Ok;
        fit.message = fit.vcAtDataSpeed
                          ? fmt::format(
                                "{}; v_c sits at a data speed with δ > 1, the standard "
                                "errors are one-sided",
                                values)
                          : values;
    }
    return fit;
}

}  // namespace

CriticalVelocityFit fitCriticalVelocity(const std::vector<double>& speed,
                                        const std::vector<double>& fill,
                                        const CriticalVelocityFitOptions& options) {
    validate(speed, fill);
    const LogData d = toLogData(speed, fill);
    const std::size_t m = d.x.size();

    CriticalVelocityFit fit;
    fit.dof = static_cast<int>(m) - 2;
    const Candidate best = searchOptimum(d, options, fit.vcAtDataSpeed);
    const Limits limits = limitsOf(d);
    // Limit (1): a fit must beat S₀ to put any point above v_c.
    const int above = std::isfinite(best.sse) && best.sse < limits.s0 * (1.0 - 1e-12)
                          ? static_cast<int>(std::count_if(d.x.begin(), d.x.end(),
                                                           [&](double xi) { return xi > best.a; }))
                          : 0;
    fit.pointsAboveVc = above;
    fit.iterations = best.iterations;
    if (above == 0) return noPointAboveVc(fit, d, limits);
    // Limit (2): no finite (a, n) beats the flat line.
    if (best.sse >= limits.sFlat * (1.0 - 1e-9)) {
        fit.residualRms = std::sqrt(limits.sFlat / static_cast<double>(m));
        return notTheLaw(fit, fmt::format("δ stays below a full die without the law's fall (mean "
                                          "δ {:.4g}): the best fit runs off to v_c → 0, n → 0",
                                          std::exp(limits.yMean)));
    }
    fit.residualRms = std::sqrt(best.sse / static_cast<double>(m));
    if (above == 1) return onePointAboveVc(fit, d);
    return fitWithErrors(fit, d, best);
}

}  // namespace sdfdem
