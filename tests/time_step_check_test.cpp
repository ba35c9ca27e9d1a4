// The time-step check's thresholds: a step just above t_c/5 is refused, one just below it only
// warned about, one just above t_c/20 warned about, one just below it passes. The contact time
// is computed here independently of the solver, from the spring–dashpot oscillator
//   m* δ'' + η δ' + k δ = 0,  t_c = π / √(k/m* − (η/2m*)²),
// which for restitution damping (η = β √(m* k), β = −2 ln e / √(π² + ln² e)) simplifies to
//   t_c = √(m*/k) √(π² + ln² e),   and for e = 1 to t_c = π √(m*/k).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "solver/engine/contact_table.h"
#include "solver/engine/time_step_check.h"

namespace sdfdem {
namespace {

constexpr double kGlassDensity = 2500.0;   // kg/m³
constexpr double kStiffness = 1000.0;      // N/m
constexpr double kJustBelow = 1.0 - 1e-9;  // far above the rounding of t_c, far below a step
constexpr double kJustAbove = 1.0 + 1e-9;

double sphereMassOf(double diameter, double density) {
    return density * M_PI / 6.0 * diameter * diameter * diameter;
}

/// Glass spheres of diameter d (one list insertion), material restitution e, and a steel
/// material for walls; no walls yet.
Scenario scenario(double d, double restitution) {
    Scenario s;
    s.simulation.whereTimeStep = "check.toml:3 [simulation] time_step";
    s.contact.normalStiffness = kStiffness;
    s.materials = {{"glass", kGlassDensity, restitution, 0.5, 0.0, "check.toml:8", 1.0, ""},
                   {"steel", 7800.0, restitution, 0.5, 0.0, "check.toml:12", 1.0, ""}};
    InsertionSpec in;
    in.material = "glass";
    in.pattern = InsertionSpec::Pattern::List;
    in.positions = {{0.0, 0.0, 0.0}};
    in.diameter.value = d;
    in.where = "check.toml:20 [[insertion]] #1";
    s.insertions = {in};
    return s;
}

/// What checkTimeStep does with Δt: throws (refuse), warns, or neither (pass).
enum class Verdict { Refuse, Warn, Pass };

Verdict verdictFor(Scenario s, double dt, TimeStepReport* report = nullptr) {
    s.simulation.timeStep = dt;
    std::vector<std::string> warnings;
    try {
        const TimeStepReport r =
            checkTimeStep(s, ContactTable(s), [&](const std::string& w) { warnings.push_back(w); });
        if (report) *report = r;
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("check.toml:3 [simulation] time_step"),
                  std::string::npos)
            << e.what();
        return Verdict::Refuse;
    }
    if (warnings.empty()) return Verdict::Pass;
    EXPECT_EQ(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("t_c/20"), std::string::npos) << warnings[0];
    return Verdict::Warn;
}

/// Just below and just above t_c/5 and t_c/20.
void expectThresholds(const Scenario& s, double tc) {
    EXPECT_EQ(verdictFor(s, kJustAbove * tc / 5.0), Verdict::Refuse);
    EXPECT_EQ(verdictFor(s, kJustBelow * tc / 5.0), Verdict::Warn);
    EXPECT_EQ(verdictFor(s, kJustAbove * tc / 20.0), Verdict::Warn);
    EXPECT_EQ(verdictFor(s, kJustBelow * tc / 20.0), Verdict::Pass);
}

TEST(TimeStepCheck, UndampedPairOfEqualSpheres) {
    // e = 1: no damping; two equal spheres, m* = m/2.
    const double d = 1e-3;
    const double mEff = 0.5 * sphereMassOf(d, kGlassDensity);
    const double tc = M_PI * std::sqrt(mEff / kStiffness);
    const Scenario s = scenario(d, 1.0);
    expectThresholds(s, tc);

    TimeStepReport report;
    ASSERT_EQ(verdictFor(s, tc / 50.0, &report), Verdict::Pass);
    EXPECT_NEAR(report.contactTime, tc, 1e-12 * tc);
    EXPECT_EQ(report.smallestDiameter, d);
    EXPECT_NE(report.pair.find("against glass"), std::string::npos) << report.pair;
}

TEST(TimeStepCheck, RestitutionDampingLengthensTheContact) {
    const double d = 0.6e-3, e = 0.3;
    const double mEff = 0.5 * sphereMassOf(d, kGlassDensity);
    const double tc =
        std::sqrt(mEff / kStiffness) * std::sqrt(M_PI * M_PI + std::log(e) * std::log(e));
    expectThresholds(scenario(d, e), tc);
}

TEST(TimeStepCheck, TheSmallestDiameterOfADistributionCounts) {
    // A normal distribution truncated at min = 0.7 mm: the check takes the smallest sphere.
    Scenario s = scenario(1e-3, 1.0);
    DiameterSpec& dist = s.insertions[0].diameter;
    dist.distribution = DiameterSpec::Distribution::Normal;
    dist.mean = 1e-3;
    dist.std = 1e-4;
    dist.min = 0.7e-3;
    dist.max = 1.2e-3;
    const double tc = M_PI * std::sqrt(0.5 * sphereMassOf(0.7e-3, kGlassDensity) / kStiffness);
    expectThresholds(s, tc);
}

TEST(TimeStepCheck, AWallContactCountsWhenItIsTheShortest) {
    // Absolute damping η: overdamped between two spheres (k/m* < (η/2m*)², no contact time),
    // underdamped against a wall, where m* = m (the wall does not move):
    //   t_c = π / √(k/m − (η/2m)²).
    const double d = 1e-3;
    const double m = sphereMassOf(d, kGlassDensity);
    const double eta = 1.5 * std::sqrt(m * kStiffness);  // 2√(m* k) < η < 2√(m k) for m* = m/2
    Scenario s = scenario(d, 1.0);
    s.contact.absoluteDamping = true;
    s.contact.normalDamping = eta;
    s.contact.tangentialDamping = eta;
    WallSpec floor;
    floor.name = "floor";
    floor.kind = WallSpec::Kind::Plane;
    floor.material = "steel";
    floor.where = "check.toml:30 [[wall]] 'floor'";
    s.walls = {floor};
    const double tc = M_PI / std::sqrt(kStiffness / m - std::pow(eta / (2.0 * m), 2));
    expectThresholds(s, tc);

    TimeStepReport report;
    ASSERT_EQ(verdictFor(s, tc / 50.0, &report), Verdict::Pass);
    EXPECT_NEAR(report.contactTime, tc, 1e-12 * tc);
    EXPECT_NE(report.pair.find("against wall 'floor'"), std::string::npos) << report.pair;
}

TEST(TimeStepCheck, WithoutParticlesAnyStepPasses) {
    Scenario s = scenario(1e-3, 1.0);
    s.insertions.clear();
    TimeStepReport report;
    EXPECT_EQ(verdictFor(s, 1.0, &report), Verdict::Pass);
    EXPECT_EQ(report.contactTime, std::numeric_limits<double>::infinity());
}

TEST(TimeStepCheck, ContactDurationIsInfiniteWhenOverdamped) {
    PairLaw law;
    law.kn = kStiffness;
    law.absoluteDamping = true;
    const double mEff = 1e-6;
    law.etaN = 2.0 * std::sqrt(mEff * kStiffness) * kJustAbove;  // just past critical damping
    EXPECT_EQ(contactDuration(law, mEff), std::numeric_limits<double>::infinity());
    law.etaN = 0.0;
    EXPECT_NEAR(contactDuration(law, mEff), M_PI * std::sqrt(mEff / kStiffness),
                1e-14 * M_PI * std::sqrt(mEff / kStiffness));
}

}  // namespace
}  // namespace sdfdem
