// The contact models beyond the linear spring–dashpot (contact_law.h) against analytic answers:
// a Hertz impact's duration and largest overlap, its restitution, coarse-grained Hertz parcels,
// the resting overlap of a cohesive (simplified JKR) contact, and limitForce under a gate that
// opens faster than the powder can follow. Plus the inputs each model refuses.
#include <cmath>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "core/error.h"
#include "solver/engine/contact_table.h"
#include "solver/engine/simulation.h"
#include "tests/solver_test_support.h"

namespace sdfdem {
namespace {

using test::baseScenario;
using test::collide;
using test::Impact;
using test::listInsertion;
using test::planeWall;

constexpr double kD = 1e-3;  // the spheres' diameter, m
constexpr double kR = 0.5 * kD;
const double kMass = 2500.0 * M_PI / 6.0 * kD * kD * kD;
constexpr double kGlassY = 5e7, kGlassNu = 0.25;  // a lowered modulus, as DEM studies use
constexpr double kSteelY = 2e11, kSteelNu = 0.3;  // the wall's

/// 1/Y* = (1 − ν₁²)/Y₁ + (1 − ν₂²)/Y₂.
double effectiveModulus(double y1, double nu1, double y2, double nu2) {
    return 1.0 / ((1.0 - nu1 * nu1) / y1 + (1.0 - nu2 * nu2) / y2);
}

// ---- Hertz theory (Johnson 1985, Contact Mechanics §11.4), independently of the solver -------

/// δ_max = (15 m* v² / (16 Y* √R*))^{2/5}
double hertzLargestOverlap(double mEff, double yEff, double rEff, double v) {
    return std::pow(15.0 * mEff * v * v / (16.0 * yEff * std::sqrt(rEff)), 0.4);
}

/// t_c = 2 δ_max / v ∫₀¹ dx / √(1 − x^{5/2}), the integral by the midpoint rule after the
/// substitution x = 1 − s², which takes the singularity at x = 1 away.
double hertzContactTime(double mEff, double yEff, double rEff, double v) {
    const int n = 200000;
    double integral = 0.0;
    for (int k = 0; k < n; ++k) {
        const double s = (k + 0.5) / n;
        const double x = 1.0 - s * s;
        integral += 2.0 * s / std::sqrt(1.0 - std::pow(x, 2.5)) / n;
    }
    return 2.0 * hertzLargestOverlap(mEff, yEff, rEff, v) / v * integral;
}

Scenario hertzScenario(double dt, double e) {
    Scenario s = baseScenario(dt, 1.0, 0.0);
    s.contact.model = ContactModel::Hertz;
    s.simulation.gravity = {0, 0, 0};
    s.materials[0].youngsModulus = kGlassY;
    s.materials[0].poissonRatio = kGlassNu;
    s.materials[1].youngsModulus = kSteelY;
    s.materials[1].poissonRatio = kSteelNu;
    for (MaterialSpec& m : s.materials) m.restitution = e;
    return s;
}

constexpr double kSpeed = 0.5;  // m/s

TEST(HertzImpact, AnElasticSphereOnAPlaneLastsAndSinksAsHertzTheorySays) {
    const double yEff = effectiveModulus(kGlassY, kGlassNu, kSteelY, kSteelNu);
    const double tc = hertzContactTime(kMass, yEff, kR, kSpeed);
    const Impact i = collide(hertzScenario(tc / 2000.0, 1.0), kD, kSpeed, true);
    EXPECT_NEAR(i.contactTime, tc, 0.01 * tc);
    const double deltaMax = hertzLargestOverlap(kMass, yEff, kR, kSpeed);
    EXPECT_NEAR(i.largestOverlap, deltaMax, 0.01 * deltaMax);
    EXPECT_NEAR(i.restitution, 1.0, 0.01);
}

TEST(HertzImpact, TwoElasticSpheresHeadOnLastAndOverlapAsHertzTheorySays) {
    const double yEff = effectiveModulus(kGlassY, kGlassNu, kGlassY, kGlassNu);
    const double mEff = 0.5 * kMass, rEff = 0.5 * kR;
    const double tc = hertzContactTime(mEff, yEff, rEff, kSpeed);
    const Impact i = collide(hertzScenario(tc / 2000.0, 1.0), kD, kSpeed, false);
    EXPECT_NEAR(i.contactTime, tc, 0.01 * tc);
    const double deltaMax = hertzLargestOverlap(mEff, yEff, rEff, kSpeed);
    EXPECT_NEAR(i.largestOverlap, deltaMax, 0.01 * deltaMax);
}

class HertzRestitution : public ::testing::TestWithParam<double> {};

// The restitution damping (Tsuji et al. 1992, as LIGGGHTS `hertz`) gives back the material's e,
// at two impact speeds a factor 4 apart: with η ∝ δ^{1/4} it does not depend on the speed.
TEST_P(HertzRestitution, ReboundIsTheMaterialsRestitutionAtAnySpeed) {
    const double e = GetParam();
    const double yEff = effectiveModulus(kGlassY, kGlassNu, kSteelY, kSteelNu);
    for (const double v : {0.25, 1.0}) {
        const double dt = hertzContactTime(kMass, yEff, kR, v) / 2000.0;
        const Impact onPlane = collide(hertzScenario(dt, e), kD, v, true);
        EXPECT_NEAR(onPlane.restitution, e, 0.01 * e) << "on the plane at " << v << " m/s";
        const Impact pair = collide(hertzScenario(dt, e), kD, v, false);
        EXPECT_NEAR(pair.restitution, e, 0.01 * e) << "head-on at " << v << " m/s";
    }
}

INSTANTIATE_TEST_SUITE_P(Hertz, HertzRestitution, ::testing::Values(0.5, 0.9));

// Parcels of ratio λ with the powder's Y and ν (docs/coarse_grain.md): the contact lasts λ times
// as long, the overlap per diameter and the restitution are the powder's.
TEST(HertzImpact, ParcelsKeepTheOverlapPerDiameterAndLastLambdaTimesAsLong) {
    const double lambda = 2.0, e = 0.7;
    const double yEff = effectiveModulus(kGlassY, kGlassNu, kSteelY, kSteelNu);
    const double tc = hertzContactTime(kMass, yEff, kR, kSpeed);
    const Impact powder = collide(hertzScenario(tc / 2000.0, e), kD, kSpeed, true);
    Scenario parcels = hertzScenario(tc / 2000.0, e);
    parcels.materials[0].coarseGrain = lambda;
    const Impact parcel = collide(parcels, lambda * kD, kSpeed, true);
    EXPECT_NEAR(parcel.contactTime, lambda * powder.contactTime,
                0.01 * lambda * powder.contactTime);
    EXPECT_NEAR(parcel.largestOverlap / (lambda * kD), powder.largestOverlap / kD,
                0.01 * powder.largestOverlap / kD);
    EXPECT_NEAR(parcel.restitution, powder.restitution, 0.01 * e);
}

// ---- cohesion ---------------------------------------------------------------------------------

/// The root of f on [lo, hi] by bisection (f(lo) < 0 < f(hi)).
double root(const std::function<double(double)>& f, double lo, double hi) {
    for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (f(mid) < 0.0 ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

constexpr double kCohesionDensity = 1e6;  // k_c, J/m³

Scenario cohesiveScenario(double endTime) {
    Scenario s = hertzScenario(2e-7, 0.3);
    s.simulation.endTime = endTime;
    s.contact.cohesion = CohesionModel::Sjkr;
    s.contact.cohesionEnergyDensity = kCohesionDensity;
    return s;
}

// A sphere on a plate under gravity, Hertz + simplified JKR: at rest where
//   4/3 Y* √r δ^{3/2} − k_c π δ (2r − δ) = m g,
// deeper than without cohesion (the contact area πa² = π δ (2r − δ) pulls it in).
TEST(Cohesion, ASphereOnAPlateRestsWhereHertzBalancesWeightAndAdhesion) {
    Scenario s = cohesiveScenario(0.01);
    s.simulation.gravity = {0, 0, -9.81};
    const double yEff = effectiveModulus(kGlassY, kGlassNu, kSteelY, kSteelNu);
    s.walls = {planeWall("plate", {0, 0, 0}, {0, 0, 1})};
    s.insertions = {listInsertion({{0, 0, kR}}, kD)};
    Simulation sim(s);
    sim.initialize();
    while (sim.time() < s.simulation.endTime) sim.step();
    auto net = [&](double d) {
        return 4.0 / 3.0 * yEff * std::sqrt(kR) * std::pow(d, 1.5) -
               kCohesionDensity * M_PI * d * (2.0 * kR - d) - kMass * 9.81;
    };
    const double expected = root(net, 1e-12, 1e-5);
    const double withoutCohesion =
        std::pow(kMass * 9.81 / (4.0 / 3.0 * yEff * std::sqrt(kR)), 2.0 / 3.0);
    ASSERT_GT(expected, 10.0 * withoutCohesion);
    const double overlap = kR - sim.particles().position[0].z();
    EXPECT_NEAR(overlap, expected, 0.005 * expected);
    EXPECT_LT(sim.particles().velocity[0].norm(), 1e-6);
}

// Two spheres touching in free space pull each other in until Hertz balances the adhesion of
// the overlap circle, a² = r δ − δ²/4 for equal spheres: 4/3 Y* √R* δ^{3/2} = k_c π a².
TEST(Cohesion, TwoSpheresInFreeSpaceStickAtTheOverlapWhereHertzBalancesAdhesion) {
    Scenario s = cohesiveScenario(0.01);
    s.insertions = {listInsertion({{0, 0, 0}}, kD), listInsertion({{0, 0, kD * (1.0 - 1e-6)}}, kD)};
    s.insertions[1].name = "second";
    Simulation sim(s);
    sim.initialize();
    while (sim.time() < s.simulation.endTime) sim.step();
    const double yEff = effectiveModulus(kGlassY, kGlassNu, kGlassY, kGlassNu);
    auto net = [&](double d) {
        return 4.0 / 3.0 * yEff * std::sqrt(0.5 * kR) * std::pow(d, 1.5) -
               kCohesionDensity * M_PI * (kR * d - 0.25 * d * d);
    };
    const double expected = root(net, 1e-12, 1e-4);
    const auto& x = sim.particles().position;
    const double overlap = kD - (x[1] - x[0]).norm();
    EXPECT_NEAR(overlap, expected, 0.005 * expected);
    // Adhesion acts only while they overlap: no force pulls them from afar.
    EXPECT_NEAR((x[1] + x[0]).z(), kD * (1.0 - 1e-6), 1e-12);
}

// ---- limitForce -------------------------------------------------------------------------------

/// A sphere resting on a gate plane (linear law), the gate drawn down at 500 m/s at t = 2 ms:
/// the sphere's fall speed 1 ms later, against free fall from the opening.
double speedAfterTheGateOpens(bool limitForce) {
    const double k = 1e3;
    Scenario s = baseScenario(1e-6, 0.003, k);
    s.materials[0].restitution = 0.5;
    s.materials[1].restitution = 0.5;
    WallSpec gate = planeWall("gate", {0, 0, 0}, {0, 0, 1});
    gate.limitForce = limitForce;
    gate.motion.type = MotionSpec::Type::Keyframes;
    gate.motion.times = {0.0, 0.002, 0.0021};
    gate.motion.positions = {{0, 0, 0}, {0, 0, 0}, {0, 0, -0.05}};
    s.walls = {gate};
    s.insertions = {listInsertion({{0, 0, kR - kMass * 9.81 / k}}, kD)};
    Simulation sim(s);
    sim.initialize();
    while (sim.time() < s.simulation.endTime - 0.5e-6) sim.step();
    return -sim.particles().velocity[0].z();
}

TEST(LimitForce, AGateDrawnAwayFasterThanThePowderFallsDoesNotPullIt) {
    const double freeFall = 9.81 * 0.001;  // fallen 1 ms since the gate left
    EXPECT_NEAR(speedAfterTheGateOpens(true), freeFall, 0.02 * freeFall);
    // Without the clip the receding dashpot pulls the sphere down with it.
    EXPECT_GT(speedAfterTheGateOpens(false), 10.0 * freeFall);
}

// Clipping changes the restitution of the linear law: the contact ends when F_n reaches zero,
// k δ + η δ' = 0, before δ = 0. With δ(t) = (v/ω) e^{−γt} sin ωt (γ = η/2m, ω² = k/m − γ²) that
// is at tan ωt* = −2γω / (ω² − γ²), and the sphere leaves with |δ'(t*)|:
//   e_clipped = e^{−γt*} |ω cos ωt* − γ sin ωt*| / ω   (0.550 for e = 0.5).
TEST(LimitForce, TheClippedLinearLawReboundsWithTheSpeedItHasWhenTheForceReachesZero) {
    const double k = 1e4, e = 0.5, v = 0.5;
    const double l = std::log(e);
    const double eta = -2.0 * l * std::sqrt(kMass * k) / std::sqrt(M_PI * M_PI + l * l);
    const double gamma = eta / (2.0 * kMass), omega = std::sqrt(k / kMass - gamma * gamma);
    const double t =
        (M_PI - std::atan(2.0 * gamma * omega / (omega * omega - gamma * gamma))) / omega;
    const double expected = std::exp(-gamma * t) *
                            std::abs(omega * std::cos(omega * t) - gamma * std::sin(omega * t)) /
                            omega;
    Scenario s = baseScenario(M_PI / omega / 2000.0, 1.0, k);
    s.simulation.gravity = {0, 0, 0};
    for (MaterialSpec& m : s.materials) m.restitution = e;
    s.contact.limitForce = true;
    const Impact clipped = collide(s, kD, v, true);
    EXPECT_NEAR(clipped.restitution, expected, 0.002 * expected);
    EXPECT_GT(clipped.restitution, e + 0.04);
    s.contact.limitForce = false;
    EXPECT_NEAR(collide(s, kD, v, true).restitution, e, 0.002 * e);
}

// ---- inputs each model refuses ------------------------------------------------------------------

std::string errorOf(const Scenario& s) {
    try {
        ContactTable table(s);
    } catch (const UsageError& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(ContactInputs, AHertzPairNeedsTheYoungsModulusOfBothMaterials) {
    Scenario s = hertzScenario(1e-7, 0.5);
    s.materials[1].youngsModulus = 0.0;
    s.materials[1].where = "die.toml:14 [[material]] 'steel'";
    s.contact.whereModel = "die.toml:9 [contact] key model";
    EXPECT_EQ(errorOf(s).rfind("die.toml:14 [[material]] 'steel': required key 'youngs_modulus' is "
                               "missing: the pair 'glass'/'steel' uses the Hertz law "
                               "(die.toml:9 [contact] key model)",
                               0),
              0u)
        << errorOf(s);
}

TEST(ContactInputs, ALinearPairInAHertzScenarioNeedsTheNormalStiffness) {
    Scenario s = hertzScenario(1e-7, 0.5);
    PairSpec p;
    p.materialA = "glass";
    p.materialB = "steel";
    p.model = ContactModel::Linear;
    p.where = "die.toml:30 [[pair]] ['glass', 'steel']";
    s.pairs = {p};
    s.contact.where = "die.toml:8 [contact]";
    EXPECT_NE(errorOf(s).find("die.toml:8 [contact]: required key 'normal_stiffness' is missing: "
                              "the pair 'glass'/'steel' uses the linear law (die.toml:30 [[pair]]"),
              std::string::npos)
        << errorOf(s);
    s.contact.normalStiffness = 1e3;
    EXPECT_EQ(errorOf(s), "(no error)");
    EXPECT_FALSE(ContactTable(s).law(0, 1).hertz());
    EXPECT_TRUE(ContactTable(s).law(0, 0).hertz());
}

TEST(ContactInputs, CohesionOnAPairWithoutACohesionModelIsRefused) {
    Scenario s = hertzScenario(1e-7, 0.5);
    PairSpec p;
    p.materialA = "steel";
    p.materialB = "glass";
    p.cohesionEnergyDensity = 1e5;
    p.where = "die.toml:30 [[pair]] ['steel', 'glass']";
    s.pairs = {p};
    EXPECT_NE(errorOf(s).find("die.toml:30 [[pair]] ['steel', 'glass']: key "
                              "'cohesion_energy_density': the pair has no cohesion"),
              std::string::npos)
        << errorOf(s);
    s.pairs[0].cohesion = CohesionModel::Sjkr;
    EXPECT_EQ(errorOf(s), "(no error)");
    EXPECT_EQ(ContactTable(s).law(1, 0).cohesion, 1e5);
    EXPECT_FALSE(ContactTable(s).law(0, 0).features & kCohesion);
}

}  // namespace
}  // namespace sdfdem
