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

// ---- JKR (Johnson, Kendall & Roberts 1971), independently of the solver ----------------------
// In the contact radius a: F(a) = 4/3 Y* a³/R* − √(8πW Y* a³), δ(a) = a²/R* − √(2πW a/Y*).

constexpr double kWork = 0.1;  // W, J/m²

double jkrForce(double a, double w, double yEff, double rEff) {
    return 4.0 / 3.0 * yEff * a * a * a / rEff - std::sqrt(8.0 * M_PI * w * yEff * a * a * a);
}

double jkrOverlap(double a, double w, double yEff, double rEff) {
    return a * a / rEff - std::sqrt(2.0 * M_PI * w * a / yEff);
}

/// The energy a JKR contact takes in one approach and separation: the spheres touch at δ = 0
/// with no force before, and part at the break point a* = (c R*/4)^{2/3} (dδ/da = 0), so the
/// loop's area is −∫ F dδ from δ = 0 (a₀ = (c R*)^{2/3}, c = √(2πW/Y*)) down to the break,
/// integrated in a by the midpoint rule.
double jkrLoopEnergy(double w, double yEff, double rEff) {
    const double c = std::sqrt(2.0 * M_PI * w / yEff);
    const double aBreak = std::pow(0.25 * c * rEff, 2.0 / 3.0),
                 aTouch = std::pow(c * rEff, 2.0 / 3.0);
    const int n = 200000;
    const double h = (aTouch - aBreak) / n;
    double energy = 0.0;
    for (int k = 0; k < n; ++k) {
        const double a = aBreak + (k + 0.5) * h;
        const double dDeltaDa = 2.0 * a / rEff - 0.5 * c / std::sqrt(a);
        energy -= jkrForce(a, w, yEff, rEff) * dDeltaDa * h;
    }
    return energy;
}

Scenario jkrScenario(double e) {
    Scenario s = hertzScenario(1e-7, e);
    s.contact.cohesion = CohesionModel::Jkr;
    s.contact.workOfAdhesion = kWork;
    s.simulation.skin = 4e-7;  // rebuilds every few steps: contacts past δ = 0 must survive them
    return s;
}

// The law along the JKR curve (a sphere on a plane, no motion): the force at δ is the curve's
// at the a with δ(a) = δ; the contact formed at δ = 0 pulls with 8/9 F_c there, with F_c =
// 3/2 π W R* at most (the pull-off force), and with 5/9 F_c where it breaks, δ = −δ_c.
TEST(Jkr, TheForceFollowsTheJkrCurveAndPullsOffWithThreeHalvesPiWR) {
    const Scenario s = jkrScenario(1.0);
    const PairLaw& law = ContactTable(s).law(0, 1);
    ASSERT_TRUE(law.features & kJkr);
    const double yEff = effectiveModulus(kGlassY, kGlassNu, kSteelY, kSteelNu);
    const double pullOff = 1.5 * M_PI * kWork * kR;
    auto forceAt = [&](double overlap) {
        Vec3 spring = Vec3::Zero();
        return evaluateContact(law, kMass, Vec3::UnitZ(), overlap, Vec3::Zero(), Vec3::Zero(), kR,
                               0.0, 1e-7, spring)
            .normal;
    };
    const double a0 = std::pow(9.0 * M_PI * kWork * kR * kR / (2.0 * yEff), 1.0 / 3.0);
    for (double f : {0.35, 0.5, 0.63, 0.8, 1.0, 1.5, 3.0}) {
        const double a = f * a0;
        const double expected = jkrForce(a, kWork, yEff, kR);
        EXPECT_NEAR(forceAt(jkrOverlap(a, kWork, yEff, kR)), expected,
                    1e-9 * std::abs(expected) + 1e-15)
            << "a = " << f << " a0";
    }
    EXPECT_NEAR(forceAt(0.0), -8.0 / 9.0 * pullOff, 1e-9 * pullOff);
    const double breakGap = 0.75 * std::cbrt(M_PI * M_PI * kWork * kWork * kR / (yEff * yEff));
    EXPECT_TRUE(jkrHolds(law, kR, -0.999 * breakGap));
    EXPECT_FALSE(jkrHolds(law, kR, -1.001 * breakGap));
    EXPECT_NEAR(forceAt(-breakGap * (1.0 - 1e-9)), -5.0 / 9.0 * pullOff, 1e-3 * pullOff);
    double strongest = 0.0;
    for (int k = 0; k <= 20000; ++k)
        strongest = std::min(strongest, forceAt(-breakGap * k / 20000.0));
    EXPECT_NEAR(-strongest, pullOff, 0.01 * pullOff);
}

/// A head-on elastic (e = 1) JKR impact at speed v, on the plane z = 0 or of two spheres: the
/// normal speed once the contact has broken, and whether it did.
struct JkrImpact {
    double speedAfter = 0.0;
    bool parted = false;
};

/// A sphere of radius λR thrown at the plane z = 0 at speed v from 2 µm, or two meeting head-on.
Scenario jkrImpactScenario(double v, bool onPlane, double lambda) {
    Scenario s = jkrScenario(1.0);
    s.materials[0].coarseGrain = lambda;
    s.simulation.skin *= lambda;  // δ_c grows as λ
    const double d =
        2.0 * lambda * kR;  // the parcel's diameter (a scenario file gives the powder's)
    const double centre = 0.5 * d + 2e-6;
    if (onPlane) {
        s.walls = {planeWall("plane", {0, 0, 0}, {0, 0, 1})};
        s.insertions = {listInsertion({{0, 0, centre}}, d, {0, 0, -v})};
    } else {
        s.insertions = {listInsertion({{0, 0, -centre}}, d, {0, 0, 0.5 * v}),
                        listInsertion({{0, 0, centre}}, d, {0, 0, -0.5 * v})};
        s.insertions[1].name = "second";
    }
    return s;
}

/// The gap (−δ) and the normal speed of a jkrImpactScenario.
double gapOf(const Simulation& sim, bool onPlane) {
    const auto& x = sim.particles().position;
    const double r = sim.particles().radius[0];
    return onPlane ? x[0].z() - r : x[1].z() - x[0].z() - 2.0 * r;
}
double speedOf(const Simulation& sim, bool onPlane) {
    const auto& u = sim.particles().velocity;
    return onPlane ? u[0].z() : u[1].z() - u[0].z();
}

JkrImpact jkrImpact(double v, bool onPlane, double breakGap, double lambda = 1.0) {
    Simulation sim(jkrImpactScenario(v, onPlane, lambda));
    sim.initialize();
    JkrImpact out;
    for (int n = 0; n < 100000 && !out.parted; ++n) {
        sim.step();
        out.parted = gapOf(sim, onPlane) > 2.0 * breakGap && speedOf(sim, onPlane) > 0.0;
    }
    out.speedAfter = speedOf(sim, onPlane);
    return out;
}

// The hysteresis of JKR: on approach nothing acts until the spheres touch, on separation the
// contact pulls until it breaks past δ = 0. An elastic impact therefore loses the loop's energy
// ΔW (jkrLoopEnergy): above the sticking speed v_s = √(2 ΔW / m*) it leaves with
// √(v² − v_s²), below it stays.
TEST(Jkr, AnElasticImpactLosesTheEnergyOfTheJkrLoop) {
    for (const bool onPlane : {true, false}) {
        const double yEff = onPlane ? effectiveModulus(kGlassY, kGlassNu, kSteelY, kSteelNu)
                                    : effectiveModulus(kGlassY, kGlassNu, kGlassY, kGlassNu);
        const double rEff = onPlane ? kR : 0.5 * kR, mEff = onPlane ? kMass : 0.5 * kMass;
        const double sticking = std::sqrt(2.0 * jkrLoopEnergy(kWork, yEff, rEff) / mEff);
        const double breakGap =
            0.75 * std::cbrt(M_PI * M_PI * kWork * kWork * rEff / (yEff * yEff));
        const double v = 1.5 * sticking;
        const JkrImpact fast = jkrImpact(v, onPlane, breakGap);
        ASSERT_TRUE(fast.parted) << (onPlane ? "plane" : "pair");
        const double expected = std::sqrt(v * v - sticking * sticking);
        EXPECT_NEAR(fast.speedAfter, expected, 0.01 * expected) << (onPlane ? "plane" : "pair");
        EXPECT_FALSE(jkrImpact(0.9 * sticking, onPlane, breakGap).parted)
            << (onPlane ? "plane" : "pair");
    }
}

// A restart while a JKR contact holds past δ = 0 continues it: the contact is carried (a
// rebuild carries it the same way), not dropped for being apart.
TEST(Jkr, ARestartWhileTheContactHoldsPastTouchingContinuesAsIfUninterrupted) {
    for (const bool onPlane : {true, false}) {
        const Scenario s = jkrImpactScenario(0.01, onPlane, 1.0);
        Simulation sim(s);
        sim.initialize();
        bool touched = false;
        while (!(touched && gapOf(sim, onPlane) > 5e-8)) {
            sim.step();
            touched = touched || gapOf(sim, onPlane) < 0.0;
            ASSERT_LT(sim.stepCount(), 100000u);
        }
        const SimulationState past = sim.state();
        for (int n = 0; n < 3000; ++n) sim.step();
        Simulation restarted(s);
        restarted.restore(past);
        for (int n = 0; n < 3000; ++n) restarted.step();
        EXPECT_EQ(restarted.stateHash(), sim.stateHash()) << (onPlane ? "plane" : "pair");
        EXPECT_EQ(speedOf(restarted, onPlane), speedOf(sim, onPlane));
    }
}

// Parcels of ratio λ take W' = λ W (docs/coarse_grain.md): the loop's energy grows as λ³, as the
// parcel's mass, so a parcel leaves a plane with the speed the powder's particle leaves it with.
TEST(Jkr, ParcelsReboundWithThePowdersSpeed) {
    const double yEff = effectiveModulus(kGlassY, kGlassNu, kSteelY, kSteelNu);
    const double lambda = 2.0;
    const double sticking = std::sqrt(2.0 * jkrLoopEnergy(kWork, yEff, kR) / kMass);
    const double breakGap = [&](double r, double w) {
        return 0.75 * std::cbrt(M_PI * M_PI * w * w * r / (yEff * yEff));
    }(lambda * kR, lambda * kWork);
    EXPECT_NEAR(lambda * lambda * lambda * jkrLoopEnergy(kWork, yEff, kR),
                jkrLoopEnergy(lambda * kWork, yEff, lambda * kR),
                1e-6 * jkrLoopEnergy(lambda * kWork, yEff, lambda * kR));
    const JkrImpact parcel = jkrImpact(1.5 * sticking, true, breakGap, lambda);
    ASSERT_TRUE(parcel.parted);
    const double expected = std::sqrt(1.25) * sticking;
    EXPECT_NEAR(parcel.speedAfter, expected, 0.01 * expected);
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
                              "'cohesion_energy_density': the pair has no simplified-JKR cohesion"),
              std::string::npos)
        << errorOf(s);
    s.pairs[0].cohesion = CohesionModel::Sjkr;
    EXPECT_EQ(errorOf(s), "(no error)");
    EXPECT_EQ(ContactTable(s).law(1, 0).cohesion, 1e5);
    EXPECT_FALSE(ContactTable(s).law(0, 0).features & kCohesion);
}

TEST(ContactInputs, JkrNeedsAHertzPairAndAWorkOfAdhesion) {
    Scenario s = jkrScenario(0.5);
    PairSpec p;
    p.materialA = "glass";
    p.materialB = "steel";
    p.model = ContactModel::Linear;
    p.where = "die.toml:30 [[pair]] ['glass', 'steel']";
    s.contact.normalStiffness = 1e3;
    s.pairs = {p};
    EXPECT_NE(errorOf(s).find("die.toml:30 [[pair]] ['glass', 'steel']: cohesion = \"jkr\" on a "
                              "pair with the linear law"),
              std::string::npos)
        << errorOf(s);
    s.pairs.clear();
    s.contact.workOfAdhesion = 0.0;
    EXPECT_NE(errorOf(s).find("required key 'work_of_adhesion' is missing"), std::string::npos)
        << errorOf(s);
}

TEST(ContactInputs, AJkrContactThatBreaksBeyondTheSkinIsRefused) {
    Scenario s = jkrScenario(0.5);
    s.simulation.skin = 1e-7;  // the glass–glass contact of 1 mm beads breaks at 2.45e-7 m
    s.walls = {planeWall("plane", {0, 0, 0}, {0, 0, 1})};
    s.insertions = {listInsertion({{0, 0, kD}}, kD)};
    try {
        Simulation sim(s);
        ADD_FAILURE() << "no error";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find(
                      "the JKR contact of 'glass'/'glass' breaks at gaps up to 3.08e-07 m"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace sdfdem
