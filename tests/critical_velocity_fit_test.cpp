// The critical-velocity fit: exact recovery without noise, recovery within its own standard errors
// with noise, standard errors that match the Monte Carlo spread of the estimates, the global
// minimum found against a brute-force scan, honest statuses when the data cannot give v_c and n,
// and UsageError for bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/error.h"
#include "solver/diefill/critical_velocity_fit.h"
#include "solver/engine/portable_random.h"

namespace sdfdem {
namespace {

const std::vector<double> kSpeeds = {0.02, 0.05, 0.1, 0.2, 0.4};  // m/s
constexpr double kVc = 0.08;                                      // m/s
constexpr double kN = 1.3;

std::vector<double> lawFills(const std::vector<double>& speeds, double vc, double n) {
    std::vector<double> fill;
    for (double v : speeds) fill.push_back(criticalVelocityLaw(v, vc, n));
    return fill;
}

/// δ_i · exp(σ ε_i), ε standard normal: multiplicative noise, σ ≈ relative error.
std::vector<double> withLogNormalNoise(std::vector<double> fill, double sigma,
                                       PortableRandom& rng) {
    for (double& f : fill) f *= std::exp(sigma * rng.normal());
    return fill;
}

double sumOfSquaresLog(const std::vector<double>& v, const std::vector<double>& fill, double vc,
                       double n) {
    double s = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const double r = std::log(fill[i]) - std::log(criticalVelocityLaw(v[i], vc, n));
        s += r * r;
    }
    return s;
}

/// min over a fine grid of ln v_c of the log-space objective with the best n ≥ 0 at each v_c —
/// an independent brute-force reference for the global minimum.
double bruteForceMinimum(const std::vector<double>& v, const std::vector<double>& fill) {
    double lo = std::log(v.front());
    double hi = lo;
    for (double s : v) {
        lo = std::min(lo, std::log(s));
        hi = std::max(hi, std::log(s));
    }
    const double from = lo - 3.0 * (hi - lo);
    double best = std::numeric_limits<double>::infinity();
    const int steps = 50000;
    for (int j = 0; j <= steps; ++j) {
        const double a = from + (hi - from) * j / steps;
        double yd = 0.0;
        double dd = 0.0;
        for (std::size_t i = 0; i < v.size(); ++i) {
            const double di = std::max(std::log(v[i]) - a, 0.0);
            yd += std::log(fill[i]) * di;
            dd += di * di;
        }
        const double n = dd > 0.0 ? std::max(0.0, -yd / dd) : 0.0;
        best = std::min(best, sumOfSquaresLog(v, fill, std::exp(a), n));
    }
    return best;
}

TEST(CriticalVelocityLaw, FullDieUpToVcThenPowerLaw) {
    EXPECT_EQ(criticalVelocityLaw(0.05, kVc, kN), 1.0);
    EXPECT_EQ(criticalVelocityLaw(kVc, kVc, kN), 1.0);
    EXPECT_DOUBLE_EQ(criticalVelocityLaw(0.16, kVc, kN), std::pow(0.5, kN));
    EXPECT_DOUBLE_EQ(criticalVelocityLaw(0.8, kVc, 1.0), 0.1);
}

TEST(CriticalVelocityFit, RecoversExactParametersWithoutNoise) {
    const CriticalVelocityFit fit = fitCriticalVelocity(kSpeeds, lawFills(kSpeeds, kVc, kN));
    ASSERT_EQ(fit.status, CriticalVelocityFitStatus::Ok) << fit.message;
    EXPECT_NEAR(fit.vc, kVc, 1e-8 * kVc);
    EXPECT_NEAR(fit.n, kN, 1e-8 * kN);
    EXPECT_EQ(fit.pointsAboveVc, 3);
    EXPECT_EQ(fit.dof, 3);
    EXPECT_LT(fit.residualRms, 1e-12);
    EXPECT_LT(fit.vcStdError, 1e-10);
    EXPECT_LT(fit.nStdError, 1e-10);
    EXPECT_EQ(fit.vcLower, 0.05);
    EXPECT_EQ(fit.vcUpper, 0.1);
    EXPECT_FALSE(fit.vcAtDataSpeed);
    fmt::print("exact: {}\n", fit.message);
}

TEST(CriticalVelocityFit, InputOrderDoesNotMatter) {
    const std::vector<double> speeds = {0.2, 0.02, 0.4, 0.1, 0.05};
    const CriticalVelocityFit fit = fitCriticalVelocity(speeds, lawFills(speeds, kVc, kN));
    ASSERT_EQ(fit.status, CriticalVelocityFitStatus::Ok) << fit.message;
    EXPECT_NEAR(fit.vc, kVc, 1e-8 * kVc);
    EXPECT_NEAR(fit.n, kN, 1e-8 * kN);
}

TEST(CriticalVelocityFit, RecoversExactParametersInEveryGap) {
    // v_c in each gap of the sweep, with ≥ 2 points above it, and n over a useful range.
    for (double vc : {0.03, 0.06, 0.15}) {
        for (double n : {0.5, 1.3, 3.0}) {
            const CriticalVelocityFit fit = fitCriticalVelocity(kSpeeds, lawFills(kSpeeds, vc, n));
            ASSERT_EQ(fit.status, CriticalVelocityFitStatus::Ok) << vc << " " << n << fit.message;
            EXPECT_NEAR(fit.vc, vc, 1e-8 * vc) << n;
            EXPECT_NEAR(fit.n, n, 1e-8 * n) << vc;
        }
    }
}

TEST(CriticalVelocityFit, VcBelowTheSweepIsExtrapolatedAndSaysSo) {
    const CriticalVelocityFit fit = fitCriticalVelocity(kSpeeds, lawFills(kSpeeds, 0.01, kN));
    ASSERT_EQ(fit.status, CriticalVelocityFitStatus::VcBelowSlowest) << fit.message;
    EXPECT_TRUE(fit.ok());
    EXPECT_NEAR(fit.vc, 0.01, 1e-8 * 0.01);
    EXPECT_NEAR(fit.n, kN, 1e-8 * kN);
    EXPECT_EQ(fit.pointsAboveVc, 5);
    EXPECT_NE(fit.message.find("extrapolated"), std::string::npos) << fit.message;
}

TEST(CriticalVelocityFit, DeterministicTwoPercentNoiseWithinThreeStandardErrors) {
    // A fixed ±2 % multiplicative sequence (uniform, seed fixed): the slow points land a little
    // above and below δ = 1, as they do in a real sweep.
    PortableRandom rng(20030601);
    std::vector<double> fill = lawFills(kSpeeds, kVc, kN);
    for (double& f : fill) f *= 1.0 + 0.02 * rng.uniform(-1.0, 1.0);
    const CriticalVelocityFit fit = fitCriticalVelocity(kSpeeds, fill);
    ASSERT_EQ(fit.status, CriticalVelocityFitStatus::Ok) << fit.message;
    fmt::print("noisy fills: {:.4f}\nnoisy fit: {}\n", fmt::join(fill, ", "), fit.message);
    EXPECT_EQ(fit.pointsAboveVc, 3);
    EXPECT_GT(fit.vcStdError, 0.0);
    EXPECT_GT(fit.nStdError, 0.0);
    EXPECT_LT(std::abs(fit.vc - kVc), 3.0 * fit.vcStdError);
    EXPECT_LT(std::abs(fit.n - kN), 3.0 * fit.nStdError);
    // The reported RMS is the RMS of the log residuals of the fitted law.
    EXPECT_NEAR(fit.residualRms,
                std::sqrt(sumOfSquaresLog(kSpeeds, fill, fit.vc, fit.n) / kSpeeds.size()), 1e-14);
    EXPECT_LT(fit.residualRms, 0.02);
}

TEST(CriticalVelocityFit, StandardErrorsMatchMonteCarloSpread) {
    // 200 realisations of 2 % log-normal noise: the spread of the estimates is the true standard
    // error; the reported ones (RMS over realisations, since s² is unbiased for σ² and s is not)
    // must agree with it within a factor 1.5.
    constexpr int kRealisations = 200;
    constexpr double kSigma = 0.02;
    PortableRandom rng(0x5DFDE3u);
    const std::vector<double> clean = lawFills(kSpeeds, kVc, kN);
    double sumVc = 0.0, sumVc2 = 0.0, sumN = 0.0, sumN2 = 0.0;
    double sumSeVc2 = 0.0, sumSeN2 = 0.0;
    int within3 = 0;
    for (int k = 0; k < kRealisations; ++k) {
        const CriticalVelocityFit fit =
            fitCriticalVelocity(kSpeeds, withLogNormalNoise(clean, kSigma, rng));
        ASSERT_EQ(fit.status, CriticalVelocityFitStatus::Ok) << k << ": " << fit.message;
        sumVc += fit.vc;
        sumVc2 += fit.vc * fit.vc;
        sumN += fit.n;
        sumN2 += fit.n * fit.n;
        sumSeVc2 += fit.vcStdError * fit.vcStdError;
        sumSeN2 += fit.nStdError * fit.nStdError;
        if (std::abs(fit.n - kN) < 3.0 * fit.nStdError) ++within3;
    }
    const double r = kRealisations;
    const double meanVc = sumVc / r;
    const double meanN = sumN / r;
    const double spreadVc = std::sqrt((sumVc2 - r * meanVc * meanVc) / (r - 1.0));
    const double spreadN = std::sqrt((sumN2 - r * meanN * meanN) / (r - 1.0));
    const double seVc = std::sqrt(sumSeVc2 / r);
    const double seN = std::sqrt(sumSeN2 / r);
    fmt::print(
        "Monte Carlo ({} runs, σ = {}): v_c mean {:.6f} spread {:.3e} reported {:.3e} "
        "(ratio {:.3f}); n mean {:.5f} spread {:.3e} reported {:.3e} (ratio {:.3f}); "
        "|n − n_true| < 3 SE in {} runs\n",
        kRealisations, kSigma, meanVc, spreadVc, seVc, seVc / spreadVc, meanN, spreadN, seN,
        seN / spreadN, within3);
    EXPECT_GT(seVc / spreadVc, 1.0 / 1.5);
    EXPECT_LT(seVc / spreadVc, 1.5);
    EXPECT_GT(seN / spreadN, 1.0 / 1.5);
    EXPECT_LT(seN / spreadN, 1.5);
    // And the estimator is unbiased to within its Monte Carlo error.
    EXPECT_LT(std::abs(meanVc - kVc), 4.0 * spreadVc / std::sqrt(r));
    EXPECT_LT(std::abs(meanN - kN), 4.0 * spreadN / std::sqrt(r));
}

TEST(CriticalVelocityFit, FindsTheGlobalMinimumOnNoisySweeps) {
    // Large noise (10 %) and random v_c make the objective multi-modal (one local minimum per gap
    // between speeds); the fit must never end above a brute-force scan of the profile.
    PortableRandom rng(42);
    const std::vector<double> speeds = {0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.25, 0.4};
    std::map<CriticalVelocityFitStatus, int> statuses;
    for (int k = 0; k < 100; ++k) {
        const double vc =
            std::exp(std::log(0.005) + (std::log(0.5) - std::log(0.005)) * rng.uniform());
        const double n = 0.5 + 2.5 * rng.uniform();
        const std::vector<double> fill = withLogNormalNoise(lawFills(speeds, vc, n), 0.1, rng);
        const CriticalVelocityFit fit = fitCriticalVelocity(speeds, fill);
        const double sse = fit.residualRms * fit.residualRms * static_cast<double>(speeds.size());
        const double brute = bruteForceMinimum(speeds, fill);
        ++statuses[fit.status];
        EXPECT_LE(sse, brute * (1.0 + 1e-9) + 1e-15)
            << k << ": vc " << vc << " n " << n << " — " << fit.message;
        if (fit.ok()) {
            EXPECT_NEAR(sse, sumOfSquaresLog(speeds, fill, fit.vc, fit.n), 1e-12 * (1.0 + sse))
                << k << ": vc " << vc << " n " << n << " — " << fit.message << " fills "
                << fmt::format("{}", fmt::join(fill, ", "));
        }
    }
    fmt::print(
        "statuses over 100 sweeps: Ok {}, VcBelowSlowest {}, NoPointAboveVc {}, "
        "OnePointAboveVc {}, NotTheLaw {}\n",
        statuses[CriticalVelocityFitStatus::Ok],
        statuses[CriticalVelocityFitStatus::VcBelowSlowest],
        statuses[CriticalVelocityFitStatus::NoPointAboveVc],
        statuses[CriticalVelocityFitStatus::OnePointAboveVc],
        statuses[CriticalVelocityFitStatus::NotTheLaw]);
}

TEST(CriticalVelocityFit, AllFullDiesGiveOnlyALowerBoundOnVc) {
    const std::vector<double> fill = {1.0, 1.01, 1.0, 1.005, 1.002};
    const CriticalVelocityFit fit = fitCriticalVelocity(kSpeeds, fill);
    EXPECT_EQ(fit.status, CriticalVelocityFitStatus::NoPointAboveVc);
    EXPECT_FALSE(fit.ok());
    EXPECT_TRUE(std::isnan(fit.vc));
    EXPECT_TRUE(std::isnan(fit.n));
    EXPECT_TRUE(std::isnan(fit.vcStdError));
    EXPECT_EQ(fit.pointsAboveVc, 0);
    EXPECT_EQ(fit.vcLower, 0.4);
    EXPECT_TRUE(std::isinf(fit.vcUpper));
    EXPECT_NE(fit.message.find("all points at δ ≥ 1: v_c ≥ max speed"), std::string::npos)
        << fit.message;
    // Scatter around 1 with some δ < 1 but no fall: still only the bound.
    const CriticalVelocityFit scatter =
        fitCriticalVelocity(kSpeeds, {0.99, 1.02, 0.985, 1.01, 1.0});
    EXPECT_EQ(scatter.status, CriticalVelocityFitStatus::NoPointAboveVc) << scatter.message;
    EXPECT_EQ(scatter.vcLower, 0.4);
    fmt::print("scatter: {}\n", scatter.message);
    // Exactly full dies too (S = 0 for every v_c ≥ max speed: no tie may pass for a fit).
    const CriticalVelocityFit exact = fitCriticalVelocity(kSpeeds, lawFills(kSpeeds, 0.5, kN));
    EXPECT_EQ(exact.status, CriticalVelocityFitStatus::NoPointAboveVc) << exact.message;
}

TEST(CriticalVelocityFit, OnePointAboveVcGivesBoundsNotNumbers) {
    // v_c = 0.3: only 0.4 m/s is above it.
    const CriticalVelocityFit fit = fitCriticalVelocity(kSpeeds, lawFills(kSpeeds, 0.3, kN));
    EXPECT_EQ(fit.status, CriticalVelocityFitStatus::OnePointAboveVc) << fit.message;
    EXPECT_FALSE(fit.ok());
    EXPECT_TRUE(std::isnan(fit.vc));
    EXPECT_TRUE(std::isnan(fit.n));
    EXPECT_EQ(fit.pointsAboveVc, 1);
    EXPECT_EQ(fit.vcLower, 0.2);
    EXPECT_EQ(fit.vcUpper, 0.4);
    // The bound holds for the true law: 0.2 ≤ 0.3 < 0.4 and n = 1.3 ≥ nLower.
    EXPECT_GT(fit.nLower, 0.0);
    EXPECT_LE(fit.nLower, kN);
    EXPECT_NEAR(fit.nLower, std::log(criticalVelocityLaw(0.4, 0.3, kN)) / std::log(0.2 / 0.4),
                1e-12);
    EXPECT_NE(fit.message.find("fewer than 2 points above v_c"), std::string::npos) << fit.message;
    // Same with the slow points noisy around δ = 1.
    std::vector<double> fill = lawFills(kSpeeds, 0.3, kN);
    fill[0] *= 1.01;
    fill[1] *= 0.995;
    fill[3] *= 1.008;
    const CriticalVelocityFit noisy = fitCriticalVelocity(kSpeeds, fill);
    EXPECT_EQ(noisy.status, CriticalVelocityFitStatus::OnePointAboveVc) << noisy.message;
    fmt::print("one above: {}\n", noisy.message);
}

TEST(CriticalVelocityFit, FullDieJustBelowVcPinsVcToThatSpeed) {
    // δ > 1 at 0.1 m/s with the faster points on a power law through v_c = 0.09: S has a convex
    // kink at 0.1 and the optimum sits there; the fit must say so.
    const std::vector<double> speeds = {0.02, 0.05, 0.1, 0.2, 0.4};
    std::vector<double> fill = lawFills(speeds, 0.09, kN);
    fill[2] = 1.03;
    const CriticalVelocityFit fit = fitCriticalVelocity(speeds, fill);
    const double sse = fit.residualRms * fit.residualRms * static_cast<double>(speeds.size());
    EXPECT_LE(sse, bruteForceMinimum(speeds, fill) * (1.0 + 1e-9) + 1e-15) << fit.message;
    ASSERT_TRUE(fit.ok()) << fit.message;
    fmt::print("kink: {}\n", fit.message);
    EXPECT_TRUE(fit.vcAtDataSpeed) << fit.message;
    EXPECT_DOUBLE_EQ(fit.vc, 0.1);
    EXPECT_EQ(fit.pointsAboveVc, 2);
}

TEST(CriticalVelocityFit, ConstantPartialFillIsNotTheLaw) {
    // δ ≈ 0.9 at every speed (e.g. a wrong bulk density in δ): the power law's best approach is
    // v_c → 0 with n → 0, a flat line. That must not come out as v_c ≈ 0.
    const std::vector<double> fill = {0.91, 0.89, 0.905, 0.893, 0.902};
    const CriticalVelocityFit fit = fitCriticalVelocity(kSpeeds, fill);
    EXPECT_EQ(fit.status, CriticalVelocityFitStatus::NotTheLaw) << fit.message;
    EXPECT_FALSE(fit.ok());
    EXPECT_TRUE(std::isnan(fit.vc));
    EXPECT_NE(fit.message.find("do not show the critical-velocity law"), std::string::npos)
        << fit.message;
    fmt::print("flat: {}\n", fit.message);
    // Exactly constant: S_flat = 0 and the fit would run off to v_c → 0 with n → 0.
    const CriticalVelocityFit exact = fitCriticalVelocity(kSpeeds, std::vector<double>(5, 0.9));
    EXPECT_EQ(exact.status, CriticalVelocityFitStatus::NotTheLaw) << exact.message;
    EXPECT_TRUE(std::isnan(exact.vc));
    fmt::print("flat, exact: {}\n", exact.message);
    // Rising with speed and below 1 everywhere.
    const CriticalVelocityFit rising = fitCriticalVelocity(kSpeeds, {0.8, 0.85, 0.9, 0.95, 0.97});
    EXPECT_EQ(rising.status, CriticalVelocityFitStatus::NotTheLaw) << rising.message;
    EXPECT_EQ(rising.pointsAboveVc, 0);
    fmt::print("rising: {}\n", rising.message);
}

void expectUsageError(const std::vector<double>& speed, const std::vector<double>& fill,
                      const std::string& fragment) {
    try {
        fitCriticalVelocity(speed, fill);
        ADD_FAILURE() << "no UsageError for '" << fragment << "'";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("fitCriticalVelocity"), std::string::npos);
        EXPECT_FALSE(e.hint().empty()) << e.what();
        EXPECT_EQ(e.exitCode(), 2);
    }
}

TEST(CriticalVelocityFit, InvalidInputThrowsUsageError) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    expectUsageError({0.1, 0.2, 0.3}, {1.0, 0.9}, "3 speeds but 2 fill ratios");
    expectUsageError({0.1, 0.2}, {1.0, 0.9}, "2 point(s)");
    expectUsageError({0.1, -0.2, 0.3}, {1.0, 0.9, 0.8}, "speed[1] = -0.2");
    expectUsageError({0.1, 0.0, 0.3}, {1.0, 0.9, 0.8}, "speed[1] = 0");
    expectUsageError({0.1, nan, 0.3}, {1.0, 0.9, 0.8}, "speed[1]");
    expectUsageError({0.1, 0.2, 0.3}, {1.0, 0.0, 0.8}, "fill[1] = 0");
    expectUsageError({0.1, 0.2, 0.3}, {1.0, 0.9, -0.8}, "fill[2] = -0.8");
    expectUsageError({0.1, 0.2, 0.3}, {1.0, 0.9, nan}, "fill[2]");
    expectUsageError({0.3, 0.2, 0.3, 0.4}, {1.0, 0.9, 0.8, 0.7}, "are both 0.3");
}

}  // namespace
}  // namespace sdfdem
