// The coarse-grain model (docs/coarse_grain.md): a material's ratio λ in the scenario, the
// parcels' diameters, the scaled contact law, and parcels colliding as the derivation says:
// the powder's restitution, a contact λ times as long, the same overlap per diameter.
#include <cmath>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "core/error.h"
#include "solver/engine/contact_table.h"
#include "solver/engine/simulation.h"
#include "solver/engine/time_step_check.h"
#include "solver/scenario/coarse_grain.h"
#include "tests/solver_test_support.h"

namespace sdfdem {
namespace {

using test::baseScenario;
using test::collide;
using test::Impact;
using test::listInsertion;
using test::planeWall;

constexpr double kD = 0.2e-3;  // the powder's diameter, m
constexpr double kK = 100.0;   // the powder's normal stiffness, N/m
const double kMass = 2500.0 * M_PI / 6.0 * kD * kD * kD;

// ---- the damped linear oscillator, independently of the solver ------------------------------

struct Oscillator {
    double gamma, omega;  // δ(t) = (v/ω) e^(−γt) sin(ωt)
};

Oscillator oscillator(double k, double m, double e) {
    const double l = std::log(e);
    const double eta = -2.0 * l * std::sqrt(m * k) / std::sqrt(M_PI * M_PI + l * l);
    const double gamma = eta / (2.0 * m);
    return {gamma, std::sqrt(k / m - gamma * gamma)};
}

double contactTime(double k, double m, double e) {
    return M_PI / oscillator(k, m, e).omega;
}

// The largest overlap of an impact at normal speed v: at tan(ωt) = ω/γ.
double largestOverlap(double k, double m, double e, double v) {
    const Oscillator o = oscillator(k, m, e);
    const double t = std::atan2(o.omega, o.gamma) / o.omega;
    return v / o.omega * std::exp(-o.gamma * t) * std::sin(o.omega * t);
}

// ---- two parcels head-on, and a parcel on a plane ---------------------------------------------

// Parcels of ratio λ of the powder above (no gravity, friction irrelevant head-on), meeting at
// relative speed v; or one parcel thrown at a plane at v.
Impact collideParcels(double lambda, double e, double v, bool onPlane) {
    const double mEff =
        onPlane ? lambda * lambda * lambda * kMass : 0.5 * lambda * lambda * lambda * kMass;
    const double dt = contactTime(lambda * kK, mEff, e) / 2000.0;
    Scenario s = baseScenario(dt, 1.0, kK);
    s.simulation.gravity = {0, 0, 0};
    for (MaterialSpec& m : s.materials) m.restitution = e;
    s.materials[0].coarseGrain = lambda;  // glass: the powder
    return collide(s, lambda * kD, v, onPlane);
}

struct Case {
    double lambda, e;
    bool onPlane;
};

class ParcelImpact : public ::testing::TestWithParam<Case> {};

// The derivation: k' = λ k and η from e give the powder's restitution, t_c' = λ t_c, and the
// same largest overlap per diameter, δ'/d' = δ/d.
TEST_P(ParcelImpact, HasThePowdersRestitutionAContactLambdaTimesAsLongAndTheSameOverlapRatio) {
    const auto [lambda, e, onPlane] = GetParam();
    const double v = 0.3;
    const double m = onPlane ? kMass : 0.5 * kMass;  // the powder's particles
    const Impact parcel = collideParcels(lambda, e, v, onPlane);
    EXPECT_NEAR(parcel.restitution, e, 0.01 * e);
    const double tc = lambda * contactTime(kK, m, e);
    EXPECT_NEAR(parcel.contactTime, tc, 0.01 * tc);
    const double ratio = largestOverlap(kK, m, e, v) / kD;
    EXPECT_NEAR(parcel.largestOverlap / (lambda * kD), ratio, 0.01 * ratio);
}

INSTANTIATE_TEST_SUITE_P(CoarseGrain, ParcelImpact,
                         ::testing::Values(Case{1.0, 0.5, false}, Case{2.0, 0.5, false},
                                           Case{3.5, 0.9, false}, Case{2.0, 0.9, true},
                                           Case{3.5, 0.5, true}));

// ---- the contact table and the time-step check ------------------------------------------------

TEST(CoarseGrainContact, StiffnessScalesWithLambdaAndAbsoluteDampingWithItsSquare) {
    Scenario s = baseScenario(1e-7, 1.0, kK);
    const ContactTable plain(s);
    s.materials[0].coarseGrain = 3.0;
    const ContactTable coarse(s);
    for (std::uint32_t b = 0; b < 2; ++b) {  // glass–glass and glass–steel
        EXPECT_DOUBLE_EQ(coarse.law(0, b).kn, 3.0 * plain.law(0, b).kn);
        EXPECT_DOUBLE_EQ(coarse.law(0, b).kt, 3.0 * plain.law(0, b).kt);
        EXPECT_EQ(coarse.law(0, b).beta, plain.law(0, b).beta);
        EXPECT_EQ(coarse.law(0, b).mu, plain.law(0, b).mu);
    }
    // steel–steel: walls are not coarse-grained.
    EXPECT_EQ(coarse.law(1, 1).kn, plain.law(1, 1).kn);

    s.contact.absoluteDamping = true;
    s.contact.normalDamping = 1e-3;
    s.contact.tangentialDamping = 2e-3;
    const ContactTable absolute(s);
    EXPECT_DOUBLE_EQ(absolute.law(0, 1).etaN, 9.0 * 1e-3);
    EXPECT_DOUBLE_EQ(absolute.law(0, 1).etaT, 9.0 * 2e-3);
}

TEST(CoarseGrainContact, TheTimeStepIsCheckedAgainstTheParcelsContact) {
    Scenario s = baseScenario(1e-7, 1.0, kK);
    s.insertions = {listInsertion({{0, 0, 0.01}}, kD)};
    const double tc = checkTimeStep(s, ContactTable(s), nullptr).contactTime;
    s.materials[0].coarseGrain = 2.0;
    s.insertions = {listInsertion({{0, 0, 0.01}}, 2.0 * kD)};
    const TimeStepReport parcels = checkTimeStep(s, ContactTable(s), nullptr);
    EXPECT_NEAR(parcels.contactTime, 2.0 * tc, 1e-12 * tc);
    EXPECT_NE(parcels.pair.find("glass parcel of 0.4 mm"), std::string::npos) << parcels.pair;
    // A step the powder's contact refuses passes with the parcels'.
    s.simulation.timeStep = 0.3 * tc;
    EXPECT_NO_THROW(checkTimeStep(s, ContactTable(s), nullptr));
}

// ---- the scenario ----------------------------------------------------------------------------

const std::string kPowder = R"([simulation]
time_step = 1e-6
end_time = 0.01

[domain]
min = [-0.01, -0.01, -0.005]
max = [0.01, 0.01, 0.02]

[contact]
normal_stiffness = 100.0

[[material]]
name = "iron"
density = 7000.0
coarse_grain = 2.5

[[material]]
name = "steel"
density = 7800.0

[[wall]]
name = "floor"
plane = { normal = [0, 0, 1] }
material = "steel"

[[insertion]]
material = "iron"
diameter = { distribution = "normal", mean = 100e-6, std = 20e-6, min = 50e-6, max = 150e-6 }
pattern = "list"
positions = [[0, 0, 0.005]]
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
}

std::string errorOf(const std::string& text) {
    try {
        parseScenario(text, "powder.toml");
    } catch (const UsageError& e) {
        EXPECT_EQ(e.exitCode(), 2);
        EXPECT_FALSE(e.hint().empty());
        return e.what();
    }
    ADD_FAILURE() << "no error";
    return {};
}

TEST(CoarseGrainScenario, TheFileGivesThePowderAndTheSolverGetsParcels) {
    const Scenario s = parseScenario(kPowder, "powder.toml");
    EXPECT_EQ(s.materials[0].coarseGrain, 2.5);
    EXPECT_EQ(s.materials[0].whereCoarseGrain,
              "powder.toml:15 [[material]] 'iron' key coarse_grain");
    EXPECT_EQ(s.materials[1].coarseGrain, 1.0);
    const InsertionSpec& ins = s.insertions[0];
    ASSERT_TRUE(ins.originalDiameter.has_value());
    EXPECT_EQ(ins.originalDiameter->mean, 100e-6);
    EXPECT_EQ(ins.originalDiameter->max, 150e-6);
    EXPECT_DOUBLE_EQ(ins.diameter.mean, 250e-6);
    EXPECT_DOUBLE_EQ(ins.diameter.std, 50e-6);
    EXPECT_DOUBLE_EQ(ins.diameter.min, 125e-6);
    EXPECT_DOUBLE_EQ(ins.diameter.max, 375e-6);
    // λ = 1 leaves the diameters exactly as written.
    const Scenario one = parseScenario(replaced(kPowder, "coarse_grain = 2.5", ""), "p.toml");
    EXPECT_EQ(one.insertions[0].diameter.mean, 100e-6);
    EXPECT_EQ(one.insertions[0].diameter.std, 20e-6);
}

TEST(CoarseGrainScenario, ARatioBelowOneIsRefusedAtItsLine) {
    EXPECT_NE(errorOf(replaced(kPowder, "coarse_grain = 2.5", "coarse_grain = 0.5"))
                  .find("powder.toml:15: [[material]] 'iron' key 'coarse_grain': must be >= 1"),
              std::string::npos);
    EXPECT_NE(errorOf(replaced(kPowder, "coarse_grain = 2.5", "coarse_grain = -2"))
                  .find("key 'coarse_grain'"),
              std::string::npos);
}

TEST(CoarseGrainScenario, TwoPowdersOfDifferentRatiosAreRefused) {
    const std::string two = replaced(kPowder, "[[wall]]", R"([[material]]
name = "lactose"
density = 1500.0
coarse_grain = 3

[[wall]])") + R"(
[[insertion]]
name = "second"
material = "lactose"
diameter = 100e-6
pattern = "list"
positions = [[0, 0, 0.008]]
)";
    const std::string message = errorOf(two);
    EXPECT_NE(message.find("powder.toml:24 [[material]] 'lactose' key coarse_grain: coarse_grain "
                           "= 3 differs from material 'iron' (coarse_grain = 2.5"),
              std::string::npos)
        << message;
}

TEST(CoarseGrainScenario, ARatioOnAMaterialOnlyWallsUseIsRefused) {
    const std::string message =
        errorOf(replaced(kPowder, "density = 7800.0", "density = 7800.0\ncoarse_grain = 2.5"));
    EXPECT_NE(message.find("coarse_grain = 2.5 on material 'steel', which no [[insertion]] uses"),
              std::string::npos)
        << message;
}

TEST(CoarseGrainScenario, ALatticeSpacingMustHoldTheParcels) {
    const std::string lattice =
        replaced(replaced(kPowder, "pattern = \"list\"\npositions = [[0, 0, 0.005]]",
                          "pattern = \"lattice\"\nregion = { min = [0, 0, 0], max = [0.004, "
                          "0.004, 0.004] }\nspacing = 200e-6"),
                 "{ distribution = \"normal\", mean = 100e-6, std = 20e-6, min = 50e-6, max = "
                 "150e-6 }",
                 "100e-6");
    EXPECT_NE(errorOf(lattice).find("key 'spacing': must be >= the largest parcel diameter "
                                    "(0.00025 m)"),
              std::string::npos)
        << errorOf(lattice);
}

// ---- a coarse-grained run keeps the solver's promises -----------------------------------------

// tests/data/determinism.toml with its powder coarse-grained by λ = 1.15: the same 300 draws
// of the distribution, as parcels 1.15 times as large, and the contact table scaled.
Scenario coarseGrainedDeterminismScenario() {
    Scenario s = loadScenarioFile(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
    constexpr double kLambda = 1.15;
    for (MaterialSpec& m : s.materials)
        if (m.name == "glass") m.coarseGrain = kLambda;
    for (InsertionSpec& ins : s.insertions) {
        ins.originalDiameter = ins.diameter;
        ins.diameter = parcelDiameters(ins.diameter, kLambda);
    }
    return s;
}

std::uint64_t stepsToEnd(const Scenario& s) {
    return static_cast<std::uint64_t>(std::llround(s.simulation.endTime / s.simulation.timeStep));
}

// Bit-identical for 1, 2 and 3 threads, and a run restored from its state at mid-run (in the
// pour's settling, with contacts and their tangential histories) ends where the straight one
// does. The parcels differ from the particles: the hash is not λ = 1's.
TEST(CoarseGrainRun, ParcelsAreBitIdenticalAcrossThreadsAndARestart) {
    Scenario s = coarseGrainedDeterminismScenario();
    const std::uint64_t steps = stepsToEnd(s);
    std::string straight;
    SimulationState half;
    for (int threads : {2, 1, 3}) {
        s.simulation.threads = threads;
        Simulation sim(s);
        sim.initialize();
        while (sim.stepCount() < steps) {
            sim.step();
            if (threads == 2 && sim.stepCount() == steps / 2) half = sim.state();
        }
        EXPECT_EQ(sim.insertedCount(), 300u);
        if (threads == 2) straight = sim.stateHash();
        EXPECT_EQ(sim.stateHash(), straight) << threads << " threads";
    }
    Simulation plain(loadScenarioFile(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml"));
    plain.initialize();
    while (plain.stepCount() < steps) plain.step();
    EXPECT_NE(plain.stateHash(), straight) << "the parcels ended where λ = 1's particles do";

    s.simulation.threads = 2;
    Simulation restarted(s);
    restarted.restore(half);
    while (restarted.stepCount() < steps) restarted.step();
    EXPECT_EQ(restarted.stateHash(), straight);
}

}  // namespace
}  // namespace sdfdem
