// Insertion's diameter distributions against their analytic moments: many diameters drawn
// through placeInsertion (pattern "list": one draw per position), their sample mean and
// variance compared with the closed-form mean and variance of the distribution the scenario
// asks for, truncation included.
//
// Tolerances are sampling errors, not guesses: the sample mean of N draws has the standard
// error σ/√N, the sample variance √((μ₄ − σ⁴)/N) (μ₄ the fourth central moment), both
// computed from the analytic moments; each comparison allows 5 standard errors (a correct
// sampler fails one with probability 6·10⁻⁷). The seed is fixed, so the draws, and the test's
// verdict, are the same on every run.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/stop_signal.h"
#include "solver/engine/insertion.h"

namespace sdfdem {
namespace {

constexpr std::size_t kDraws = 200000;
constexpr double kStandardErrors = 5.0;

/// The first four moments of a distribution: mean, variance, fourth central moment.
struct Moments {
    double mean = 0.0, variance = 0.0, fourth = 0.0;
};

/// Central moments from the raw moments m1 … m4 (mk = E[X^k]).
Moments fromRaw(double m1, double m2, double m3, double m4) {
    Moments m;
    m.mean = m1;
    m.variance = m2 - m1 * m1;
    m.fourth = m4 - 4.0 * m1 * m3 + 6.0 * m1 * m1 * m2 - 3.0 * m1 * m1 * m1 * m1;
    return m;
}

/// `kDraws` diameters of `diameter` as insertion draws them.
std::vector<double> drawDiameters(const DiameterSpec& diameter) {
    InsertionSpec spec;
    spec.pattern = InsertionSpec::Pattern::List;
    spec.positions.assign(kDraws, Vec3Spec{0.0, 0.0, 0.0});
    spec.diameter = diameter;
    spec.where = "insertion_test";
    const std::vector<NewParticle> particles =
        placeInsertion(spec, /*seed=*/2024, /*index=*/0, /*density=*/2500.0, {});
    std::vector<double> d;
    for (const NewParticle& p : particles) d.push_back(2.0 * p.radius);
    return d;
}

/// Sample mean and (unbiased) variance, two-pass.
Moments sampleMoments(const std::vector<double>& x) {
    Moments m;
    for (double v : x) m.mean += v;
    m.mean /= static_cast<double>(x.size());
    for (double v : x) m.variance += (v - m.mean) * (v - m.mean);
    m.variance /= static_cast<double>(x.size() - 1);
    return m;
}

/// The sample's mean and variance within kStandardErrors of the analytic ones.
void expectMoments(const std::vector<double>& sample, const Moments& want) {
    ASSERT_EQ(sample.size(), kDraws);
    const Moments got = sampleMoments(sample);
    const double n = static_cast<double>(kDraws);
    const double meanError = std::sqrt(want.variance / n);
    const double varianceError = std::sqrt((want.fourth - want.variance * want.variance) / n);
    EXPECT_NEAR(got.mean, want.mean, kStandardErrors * meanError);
    EXPECT_NEAR(got.variance, want.variance, kStandardErrors * varianceError);
}

double standardNormalDensity(double z) {
    return std::exp(-0.5 * z * z) / std::sqrt(2.0 * M_PI);
}
double standardNormalCdf(double z) {
    return 0.5 * std::erfc(-z / std::sqrt(2.0));
}

/// Moments of N(μ, σ²) truncated to [lo, hi]. The raw moments of the standard normal
/// truncated to [a, b], Z = Φ(b) − Φ(a), follow the recurrence
///   E[X^k] = (k − 1) E[X^(k−2)] + (a^(k−1) φ(a) − b^(k−1) φ(b)) / Z,
/// so E[X] = (φ(a) − φ(b))/Z and Var X = 1 + (a φ(a) − b φ(b))/Z − E[X]²; D = μ + σ X.
Moments truncatedNormal(double mu, double sigma, double lo, double hi) {
    const double a = (lo - mu) / sigma, b = (hi - mu) / sigma;
    const double z = standardNormalCdf(b) - standardNormalCdf(a);
    const double pa = standardNormalDensity(a), pb = standardNormalDensity(b);
    // z^(k−1) φ(z) → 0 at an infinite bound.
    const auto edge = [](double x, double density, int power) {
        return std::isfinite(x) ? std::pow(x, power) * density : 0.0;
    };
    double raw[5] = {1.0, 0.0, 0.0, 0.0, 0.0};
    for (int k = 1; k <= 4; ++k) {
        const double boundary = (edge(a, pa, k - 1) - edge(b, pb, k - 1)) / z;
        raw[k] = (k >= 2 ? (k - 1) * raw[k - 2] : 0.0) + boundary;
    }
    const Moments x = fromRaw(raw[1], raw[2], raw[3], raw[4]);
    return {mu + sigma * x.mean, sigma * sigma * x.variance,
            sigma * sigma * sigma * sigma * x.fourth};
}

/// Moments of exp(N(m, s²)) truncated to [lo, hi] (lo = 0, hi = ∞: none):
///   E[D^k] = exp(k m + k² s²/2) (Φ(β − k s) − Φ(α − k s)) / (Φ(β) − Φ(α)),
/// α = (ln lo − m)/s, β = (ln hi − m)/s.
Moments truncatedLogNormal(double m, double s, double lo, double hi) {
    const double alpha = lo > 0.0 ? (std::log(lo) - m) / s : -INFINITY;
    const double beta = std::isfinite(hi) ? (std::log(hi) - m) / s : INFINITY;
    const double z = standardNormalCdf(beta) - standardNormalCdf(alpha);
    double raw[5];
    for (int k = 1; k <= 4; ++k) {
        raw[k] = std::exp(k * m + 0.5 * k * k * s * s) *
                 (standardNormalCdf(beta - k * s) - standardNormalCdf(alpha - k * s)) / z;
    }
    return fromRaw(raw[1], raw[2], raw[3], raw[4]);
}

/// ln D's parameters (m, s) for a log-normal D of the given mean and standard deviation:
/// s² = ln(1 + σ²/μ²), m = ln μ − s²/2 (so that E[D] = μ, Var D = σ²).
std::pair<double, double> logParameters(double mean, double std) {
    const double s2 = std::log(1.0 + std * std / (mean * mean));
    return {std::log(mean) - 0.5 * s2, std::sqrt(s2)};
}

DiameterSpec distribution(DiameterSpec::Distribution kind, double mean, double std,
                          double min = 0.0, double max = 0.0) {
    DiameterSpec d;
    d.distribution = kind;
    d.mean = mean;
    d.std = std;
    d.min = min;
    d.max = max;
    d.where = "insertion_test: diameter";
    return d;
}

TEST(InsertionDiameters, FixedIsExact) {
    DiameterSpec d;
    d.value = 1.25e-3;
    for (double x : drawDiameters(d)) ASSERT_EQ(x, 1.25e-3);
}

TEST(InsertionDiameters, UniformHasMeanMidpointAndVarianceWidthSquaredOverTwelve) {
    DiameterSpec d;
    d.distribution = DiameterSpec::Distribution::Uniform;
    d.min = 0.8e-3;
    d.max = 1.4e-3;
    const std::vector<double> x = drawDiameters(d);
    for (double v : x) ASSERT_TRUE(v >= d.min && v < d.max) << v;
    const double w = d.max - d.min;
    // Uniform on [a, b]: mean (a + b)/2, variance w²/12, fourth central moment w⁴/80.
    expectMoments(x, {0.5 * (d.min + d.max), w * w / 12.0, w * w * w * w / 80.0});
}

TEST(InsertionDiameters, NormalHasTheGivenMeanAndVariance) {
    const double mu = 1e-3, sigma = 1e-4;  // 10 σ above zero: the positivity cut never acts
    const std::vector<double> x =
        drawDiameters(distribution(DiameterSpec::Distribution::Normal, mu, sigma));
    // Normal: fourth central moment 3σ⁴.
    expectMoments(x, {mu, sigma * sigma, 3.0 * std::pow(sigma, 4)});
}

TEST(InsertionDiameters, TruncatedNormalHasTheTruncatedMoments) {
    // Cut at −0.5 σ and +2.5 σ: the mean moves up by 0.488 σ and the variance drops to
    // 0.441 σ², hundreds of standard errors away from the untruncated values.
    const double mu = 1e-3, sigma = 2e-4, lo = 0.9e-3, hi = 1.5e-3;
    const std::vector<double> x =
        drawDiameters(distribution(DiameterSpec::Distribution::Normal, mu, sigma, lo, hi));
    for (double v : x) ASSERT_TRUE(v >= lo && v <= hi) << v;
    const Moments want = truncatedNormal(mu, sigma, lo, hi);
    // The closed form against a numerical integration of the truncated density.
    EXPECT_NEAR(want.mean, mu + 0.488195 * sigma, 1e-5 * sigma);
    EXPECT_NEAR(want.variance, 0.440830 * sigma * sigma, 1e-5 * sigma * sigma);
    expectMoments(x, want);
}

TEST(InsertionDiameters, LogNormalHasTheGivenMeanAndVariance) {
    const double mean = 1e-3, std = 3e-4;
    const std::vector<double> x =
        drawDiameters(distribution(DiameterSpec::Distribution::LogNormal, mean, std));
    for (double v : x) ASSERT_GT(v, 0.0);
    const auto [m, s] = logParameters(mean, std);
    const Moments want = truncatedLogNormal(m, s, 0.0, INFINITY);
    EXPECT_NEAR(want.mean, mean, 1e-12 * mean);  // the parameters reproduce the mean …
    EXPECT_NEAR(want.variance, std * std, 1e-9 * std * std);  // … and the variance asked for
    expectMoments(x, want);

    // ln D is normal with mean m and standard deviation s.
    std::vector<double> logs(x.size());
    std::transform(x.begin(), x.end(), logs.begin(), [](double v) { return std::log(v); });
    expectMoments(logs, {m, s * s, 3.0 * std::pow(s, 4)});
}

TEST(InsertionDiameters, TruncatedLogNormalHasTheTruncatedMoments) {
    const double mean = 1e-3, std = 3e-4, lo = 0.8e-3, hi = 1.6e-3;
    const std::vector<double> x =
        drawDiameters(distribution(DiameterSpec::Distribution::LogNormal, mean, std, lo, hi));
    for (double v : x) ASSERT_TRUE(v >= lo && v <= hi) << v;
    const auto [m, s] = logParameters(mean, std);
    const Moments want = truncatedLogNormal(m, s, lo, hi);
    // The closed form against a numerical integration of the truncated density.
    EXPECT_NEAR(want.mean, 1.079582e-3, 1e-9);
    EXPECT_NEAR(want.variance, 3.85854e-8, 1e-13);
    expectMoments(x, want);
}

TEST(InsertionDiameters, OneSidedTruncationCutsOnlyThatSide) {
    // min alone (max = 0: no upper bound).
    const double mu = 1e-3, sigma = 2e-4, lo = 1.1e-3;
    const std::vector<double> x =
        drawDiameters(distribution(DiameterSpec::Distribution::Normal, mu, sigma, lo, 0.0));
    for (double v : x) ASSERT_GE(v, lo);
    const Moments want = truncatedNormal(mu, sigma, lo, INFINITY);
    EXPECT_NEAR(want.mean, mu + 1.141078 * sigma, 1e-5 * sigma);  // numerical integration
    EXPECT_NEAR(want.variance, 0.268480 * sigma * sigma, 1e-5 * sigma * sigma);
    expectMoments(x, want);
}

/// A random insertion of spheres of diameter d in the cube [0, side]³.
InsertionSpec randomInCube(double d, double side) {
    InsertionSpec in;
    in.where = "insertion_test";
    in.pattern = InsertionSpec::Pattern::Random;
    in.diameter.value = d;
    in.regionMin = {0.0, 0.0, 0.0};
    in.regionMax = {side, side, side};
    return in;
}

// A random insertion that cannot fit is refused before anything is drawn: its least volume
// (count spheres of the smallest diameter, or the mass's solid) against 0.38 of the region.
TEST(RandomInsertionFits, RefusedJustAboveTheRandomPackingLimitAndKeptJustBelow) {
    InsertionSpec in = randomInCube(1e-3, 0.01);  // 1e-6 m³
    const double sphere = M_PI / 6.0 * 1e-9;
    const double limit = kRandomPackingLimit * 1e-6 / sphere;  // 725.7 spheres
    in.count = static_cast<std::uint64_t>(std::floor(limit));
    EXPECT_NO_THROW(checkRandomInsertionFits(in, 2500.0));
    in.count += 1;
    EXPECT_THROW(checkRandomInsertionFits(in, 2500.0), UsageError);
    // By mass: 0.38 of the region in solid glass is 0.95 g.
    in.count = 0;
    in.mass = 0.99 * kRandomPackingLimit * 1e-6 * 2500.0;
    EXPECT_NO_THROW(checkRandomInsertionFits(in, 2500.0));
    in.mass = 1.01 * kRandomPackingLimit * 1e-6 * 2500.0;
    try {
        checkRandomInsertionFits(in, 2500.0);
        ADD_FAILURE() << "a mass above the limit was accepted";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("fills at least 0.384 of the region"),
                  std::string::npos)
            << e.what();
        EXPECT_NE(e.hint().find("at most about 725 spheres"), std::string::npos) << e.hint();
    }
    // A lattice places what fits and skips the rest: not refused.
    in.pattern = InsertionSpec::Pattern::Lattice;
    EXPECT_NO_THROW(checkRandomInsertionFits(in, 2500.0));
}

// A stop signal ends a long insertion at its next thousandth sphere (in a child process, as the
// signal's record is the process's).
TEST(RandomInsertionStop, AStopSignalEndsTheInsertion) {
    InsertionSpec in = randomInCube(1e-4, 0.1);
    in.count = 10'000'000;  // fits (0.005 of the region), and would take minutes
    EXPECT_EXIT(
        {
            installStopSignalHandlers();
            std::raise(SIGINT);
            try {
                placeInsertion(in, 1, 0, 2500.0, InsertionObstacles{});
            } catch (const Interrupted&) {
                std::exit(stopSignal() == SIGINT ? 0 : 2);
            }
            std::exit(1);
        },
        ::testing::ExitedWithCode(0), "");
}

}  // namespace
}  // namespace sdfdem
