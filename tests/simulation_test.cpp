// The solver against analytic answers (docs/solver.md, "Validation"): restitution and contact
// time, static overlap under load, rolling and sliding on an incline, energy and momentum
// conservation, SDF wall against analytic plane, walls in motion. Every SDF wall here is a grid
// that mesh2sdf made from a mesh, as users make them.
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <gtest/gtest.h>

#include "solver/engine/contact_law.h"
#include "solver/engine/particles.h"
#include "solver/engine/simulation.h"
#include "tests/solver_test_support.h"

namespace sdfdem {
namespace {

using test::baseScenario;
using test::boxCavityGrid;
using test::gridWall;
using test::listInsertion;
using test::planeWall;
using test::plateGrid;

constexpr double kD = 1e-3;  // particle diameter, m
constexpr double kR = 0.5 * kD;
const double kMass = 2500.0 * M_PI / 6.0 * kD * kD * kD;

/// Independent of the solver's own helper: t_c of the damped linear oscillator.
double expectedContactTime(double k, double m, double e) {
    const double l = std::log(e);
    const double eta = -2.0 * l * std::sqrt(m * k) / std::sqrt(M_PI * M_PI + l * l);
    return M_PI / std::sqrt(k / m - std::pow(eta / (2.0 * m), 2));
}

struct Bounce {
    double impactSpeed = 0, reboundSpeed = 0, contactTime = 0;
};

/// A sphere thrown at the floor (no gravity) at `speed`; the normal speeds before and after
/// and the time the wall contact lasted.
Bounce bounceOn(const WallSpec& floor, double e, double speed) {
    const double k = 1e4;
    const double dt = expectedContactTime(k, kMass, e) / 400.0;
    Scenario s = baseScenario(dt, 1.0, k);
    s.simulation.gravity = {0, 0, 0};
    s.materials[0].restitution = e;
    s.materials[1].restitution = e;
    s.walls = {floor};
    s.insertions = {listInsertion({{0.0, 0.0, kR + 2e-5}}, kD, {0.0, 0.0, -speed})};
    Simulation sim(s);
    sim.initialize();
    Bounce b;
    b.impactSpeed = speed;
    double start = -1.0;
    for (int n = 0; n < 100000; ++n) {
        const bool before = sim.statistics().wallContacts > 0;
        sim.step();
        const bool now = sim.statistics().wallContacts > 0;
        if (!before && now) start = sim.time() - 0.5 * dt;
        if (before && !now) {
            b.contactTime = sim.time() - 0.5 * dt - start;
            b.reboundSpeed = sim.particles().velocity[0].z();
            break;
        }
    }
    return b;
}

class DropOnPlate : public ::testing::TestWithParam<double> {};

TEST_P(DropOnPlate, ReboundIsRestitutionAndContactLastsTc) {
    const double e = GetParam();
    const Bounce b = bounceOn(gridWall("plate", plateGrid()), e, 0.5);
    EXPECT_NEAR(b.reboundSpeed / b.impactSpeed, e, 0.01 * e);
    const double tc = expectedContactTime(1e4, kMass, e);
    EXPECT_NEAR(b.contactTime, tc, 0.02 * tc);
}

INSTANTIATE_TEST_SUITE_P(Restitution, DropOnPlate, ::testing::Values(0.5, 0.9));

/// Settles spheres of the list on the plate under gravity and returns the simulation.
std::unique_ptr<Simulation> settle(std::vector<Vec3Spec> positions, double endTime) {
    const double k = 1e3;
    Scenario s = baseScenario(expectedContactTime(k, 0.5 * kMass, 0.5) / 50.0, endTime, k);
    s.materials[0].restitution = 0.5;
    s.materials[1].restitution = 0.5;
    s.walls = {gridWall("plate", plateGrid())};
    s.insertions = {listInsertion(positions, kD)};
    auto sim = std::make_unique<Simulation>(s);
    sim->initialize();
    while (sim->time() < endTime) sim->step();
    return sim;
}

TEST(RestOnPlate, OverlapIsWeightOverStiffness) {
    auto sim = settle({{0.0, 0.0, kR}}, 0.05);
    const double overlap = kR - sim->particles().position[0].z();
    const double expected = kMass * 9.81 / 1e3;
    EXPECT_NEAR(overlap, expected, 0.01 * expected);
}

TEST(RestOnPlate, ColumnOfTenLoadsTheBottomContactWithTenWeights) {
    std::vector<Vec3Spec> column;
    for (int k = 0; k < 10; ++k) column.push_back({0.0, 0.0, kR + k * kD});
    auto sim = settle(column, 0.2);
    double lowest = 1.0;
    for (const Vec3& x : sim->particles().position) lowest = std::min(lowest, x.z());
    const double overlap = kR - lowest;
    const double expected = 10.0 * kMass * 9.81 / 1e3;
    EXPECT_NEAR(overlap, expected, 0.01 * expected);
    // Each contact above carries the weight of the spheres on it: δ_k = (10 − k) m g / k_n.
    std::vector<double> z;
    for (const Vec3& x : sim->particles().position) z.push_back(x.z());
    std::sort(z.begin(), z.end());
    for (int k = 1; k < 10; ++k) {
        const double pairOverlap = kD - (z[k] - z[k - 1]);
        const double want = (10 - k) * kMass * 9.81 / 1e3;
        EXPECT_NEAR(pairOverlap, want, 0.01 * want) << "contact " << k;
    }
}

// The plate carries the weight of what rests on it: F = −N m g ẑ on the plate, and about its
// origin the moment Σ (x_k × F_k) = (−m g Σ y_k, m g Σ x_k, 0) of the spheres' weights, a
// column of two among them.
TEST(RestOnPlate, ThePlatesLoadIsTheWeightAndTheMomentOfWhatRestsOnIt) {
    const std::vector<Vec3Spec> spheres = {
        {0.004, 0.0, kR}, {-0.002, 0.003, kR}, {0.001, -0.005, kR}, {0.001, -0.005, kR + kD}};
    auto sim = settle(spheres, 0.1);
    ASSERT_EQ(sim->statistics().wallLoads.size(), 1u);
    const WallLoad& load = sim->statistics().wallLoads[0];
    const double weight = kMass * 9.81;
    EXPECT_NEAR(load.force.z(), -4.0 * weight, 1e-6 * weight);
    EXPECT_NEAR(load.force.x(), 0.0, 1e-6 * weight);
    EXPECT_NEAR(load.force.y(), 0.0, 1e-6 * weight);
    double sumX = 0.0, sumY = 0.0;
    for (const Vec3& x : sim->particles().position) sumX += x.x(), sumY += x.y();
    const double lever = 1e-6 * weight * 0.01;
    EXPECT_NEAR(load.torque.x(), -weight * sumY, lever);
    EXPECT_NEAR(load.torque.y(), weight * sumX, lever);
    EXPECT_NEAR(load.torque.z(), 0.0, lever);
    // At rest each sphere's contacts carry its weight; the column's lower sphere has two
    // contacts (the plate and the sphere on it), every other sphere one.
    const Simulation::ContactState contacts = sim->contactState();
    std::vector<std::uint32_t> coordination = contacts.coordination;
    std::sort(coordination.begin(), coordination.end());
    EXPECT_EQ(coordination, (std::vector<std::uint32_t>{1, 1, 1, 2}));
    for (const Vec3& f : contacts.force)
        EXPECT_NEAR((f - Vec3(0, 0, weight)).norm(), 0.0, 1e-6 * weight);
}

/// Acceleration along the slope of a sphere released on the plate tilted by θ about y.
double slopeAcceleration(double thetaDeg, double mu) {
    const double k = 1e4;
    Scenario s = baseScenario(expectedContactTime(k, kMass, 0.5) / 50.0, 0.08, k);
    for (auto& m : s.materials) {
        m.restitution = 0.5;
        m.friction = mu;
    }
    WallSpec plate = gridWall("incline", plateGrid());
    plate.pose.rotationAxis = {0, 1, 0};
    plate.pose.rotationAngleDeg = thetaDeg;
    s.walls = {plate};
    // Rotating about +y by θ turns the plate's normal (0,0,1) into (sin θ, 0, cos θ): the slope
    // descends towards +x.
    const double t = thetaDeg * M_PI / 180.0;
    const Vec3 normal(std::sin(t), 0.0, std::cos(t));
    const Vec3 downhill(std::cos(t), 0.0, -std::sin(t));
    const double weightOverlap = kMass * 9.81 * std::cos(t) / k;
    const Vec3 start = (kR - weightOverlap) * normal - 0.02 * downhill;
    s.insertions = {listInsertion({{start.x(), start.y(), start.z()}}, kD)};
    Simulation sim(s);
    sim.initialize();
    double v1 = 0, t1 = 0;
    while (sim.time() < 0.08) {
        sim.step();
        if (t1 == 0 && sim.time() >= 0.02) {
            t1 = sim.time();
            v1 = sim.particles().velocity[0].dot(downhill);
        }
    }
    const double v2 = sim.particles().velocity[0].dot(downhill);
    return (v2 - v1) / (sim.time() - t1);
}

TEST(Incline, RollsWithoutSlipBelowTheCriticalFriction) {
    const double theta = 20.0, mu = 0.3;
    ASSERT_LT(std::tan(theta * M_PI / 180), 3.5 * mu);
    const double expected = 5.0 / 7.0 * 9.81 * std::sin(theta * M_PI / 180);
    EXPECT_NEAR(slopeAcceleration(theta, mu), expected, 0.01 * expected);
}

TEST(Incline, SlipsAboveIt) {
    const double theta = 20.0, mu = 0.05;
    ASSERT_GT(std::tan(theta * M_PI / 180), 3.5 * mu);
    const double t = theta * M_PI / 180;
    const double expected = 9.81 * (std::sin(t) - mu * std::cos(t));
    EXPECT_NEAR(slopeAcceleration(theta, mu), expected, 0.01 * expected);
}

/// Total energy: kinetic plus the elastic energy ½ k δ² of every particle and wall contact,
/// computed here from positions (not from the solver's forces).
double totalEnergy(const Simulation& sim, double k) {
    const Particles& p = sim.particles();
    double e = p.kineticEnergy();
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (std::size_t j = i + 1; j < p.size(); ++j) {
            const double overlap =
                p.radius[i] + p.radius[j] - (p.position[i] - p.position[j]).norm();
            if (overlap > 0) e += 0.5 * k * overlap * overlap;
        }
        for (std::size_t w = 0; w < sim.walls().size(); ++w) {
            WallSample s;
            const Vec3 q = sim.wallKinematics(w).pose.toWall(p.position[i]);
            if (sim.walls()[w].shape.sample(q, s) && s.phi < p.radius[i])
                e += 0.5 * k * std::pow(p.radius[i] - s.phi, 2);
        }
    }
    return e;
}

TEST(Energy, ElasticFrictionlessSpheresInAnSdfBoxConserveEnergy) {
    const double k = 1e3;
    Scenario s = baseScenario(expectedContactTime(k, 0.5 * kMass, 1.0) / 50.0, 1.0, k);
    s.simulation.gravity = {0, 0, 0};
    for (auto& m : s.materials) {
        m.restitution = 1.0;
        m.friction = 0.0;
    }
    s.walls = {gridWall("box", test::boxCavityGrid(20))};
    InsertionSpec ins;
    ins.name = "gas";
    ins.material = "glass";
    ins.diameter.value = kD;
    ins.regionMin = {0.001, 0.001, 0.001};
    ins.regionMax = {0.019, 0.019, 0.019};
    ins.count = 1000;
    ins.where = "test [[insertion]] 'gas'";
    s.insertions = {ins};
    Simulation sim(s);
    sim.initialize();
    // Random velocities, deterministic: 0.1 m/s in directions from a fixed sequence.
    Particles& p = const_cast<Particles&>(sim.particles());
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double a = 2.399963 * static_cast<double>(i);
        const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(p.size());
        const double r = std::sqrt(1.0 - z * z);
        p.velocity[i] = 0.1 * Vec3(r * std::cos(a), r * std::sin(a), z);
    }
    const double e0 = totalEnergy(sim, k);
    double worst = 0.0;
    for (int n = 1; n <= 100000; ++n) {
        sim.step();
        if (n % 10000 == 0) worst = std::max(worst, std::abs(totalEnergy(sim, k) - e0) / e0);
    }
    EXPECT_LT(worst, 0.005);
    EXPECT_EQ(sim.particles().size(), 1000u);
    EXPECT_EQ(sim.statistics().insideWalls, 0u);
    std::printf("energy drift over 1e5 steps: %.3g %%, %llu neighbour rebuilds\n", 100 * worst,
                static_cast<unsigned long long>(sim.rebuildCount()));
}

/// A 20 mm box cavity and a stream of 1 mm glass spheres into a 10 × 10 × 4 mm region near
/// its top, at 0.1 kg/s until `count` spheres' mass: random placement fits about 230 of them
/// into the region at once.
Scenario streamIntoBox(std::uint64_t count) {
    const double k = 1e3;
    Scenario s = baseScenario(expectedContactTime(k, 0.5 * kMass, 0.5) / 20.0, 1.0, k);
    for (auto& m : s.materials) m.restitution = 0.5;
    s.walls = {gridWall("box", test::boxCavityGrid(20))};
    InsertionSpec in;
    in.name = "pour";
    in.material = "glass";
    in.pattern = InsertionSpec::Pattern::Stream;
    in.diameter.value = kD;
    in.regionMin = {0.005, 0.005, 0.015};
    in.regionMax = {0.015, 0.015, 0.019};
    in.massRate = 0.1;
    in.totalMass = static_cast<double>(count) * kMass;
    in.where = "test [[insertion]] 'pour'";
    s.insertions = {in};
    return s;
}

// A stream pours four times what its region holds at once: each batch goes where the last one
// fell out. All of it arrives, nothing inside the walls, and the pour ends at its last batch.
TEST(StreamPour, PoursMoreThanTheRegionHoldsAtOnce) {
    Simulation sim(streamIntoBox(1000));
    sim.initialize();
    const double interval = std::sqrt(2.0 * 0.004 / 9.81);  // the fall time through 4 mm
    EXPECT_LT(sim.particles().size(), 400u);                // the first batch only
    while (sim.insertionsPending()) {
        sim.step();
        ASSERT_LT(sim.time(), 0.5) << sim.particles().size() << " poured";
    }
    EXPECT_GE(sim.particles().size(), 1000u);
    EXPECT_LE(sim.particles().size(), 1001u);  // the last batch passes the total by < 1
    const double last = sim.lastInsertionTime();
    EXPECT_NEAR(std::fmod(last + 0.25 * interval, interval), 0.25 * interval, 1e-12);
    EXPECT_GE(last, 1000 * kMass / 0.1 - interval);  // the rate's time for the total mass
    for (int n = 0; n < 2000; ++n) sim.step();
    EXPECT_EQ(sim.statistics().insideWalls, 0u);
}

// Stopped mid-pour and restored, a stream pours the batches the uninterrupted run pours.
TEST(StreamPour, ARestoreMidPourContinuesBitIdentically) {
    const Scenario s = streamIntoBox(600);
    Simulation a(s);
    a.initialize();
    while (a.particles().size() < 300) a.step();
    ASSERT_TRUE(a.insertionsPending());
    Simulation b(s);
    b.restore(a.state());
    while (a.insertionsPending()) {
        a.step();
        b.step();
        ASSERT_LT(a.time(), 0.5);
    }
    EXPECT_FALSE(b.insertionsPending());
    EXPECT_EQ(a.particles().size(), b.particles().size());
    EXPECT_EQ(a.stateHash(), b.stateHash());
}

// A state that stops being finite ends the run at that step, naming the particle, rather than
// stepping on with NaN (which compares false to every bound, so no check would ever fire).
TEST(NonFiniteState, ANaNVelocityStopsTheFirstStepNamingTheParticle) {
    Scenario s = baseScenario(expectedContactTime(1e4, kMass, 0.5) / 50.0, 1.0, 1e4);
    s.walls = {gridWall("plate", plateGrid())};
    const double nan = std::numeric_limits<double>::quiet_NaN();
    s.insertions = {listInsertion({{0, 0, kR + 1e-5}}, kD, {0.0, 0.0, 0.0}),
                    listInsertion({{0.003, 0, kR + 1e-5}}, kD, {nan, 0.0, 0.0})};
    Simulation sim(s);
    sim.initialize();
    const Particles& p = sim.particles();
    ASSERT_EQ(p.size(), 2u);
    const std::uint64_t bad = std::isnan(p.velocity[0].x()) ? p.id[0] : p.id[1];
    try {
        sim.step();
        FAIL() << "a NaN position after the step was not noticed";
    } catch (const NonFiniteState& e) {
        EXPECT_EQ(e.exitCode(), 1);
        const std::string what = e.what();
        EXPECT_NE(what.find("step 1 (t = "), std::string::npos) << what;
        EXPECT_NE(what.find(fmt::format("particle {} has the non-finite position (nan, ", bad)),
                  std::string::npos)
            << what;
        EXPECT_NE(std::string(e.hint()).find("time step"), std::string::npos);
    }
}

// Infinite is not finite either: a particle thrown at an infinite speed is at infinity after
// the step, which is an unstable run, not a particle lost through the domain's edge.
TEST(NonFiniteState, AnInfinitePositionIsNotALostParticle) {
    Scenario s = baseScenario(expectedContactTime(1e4, kMass, 0.5) / 50.0, 1.0, 1e4);
    s.walls = {gridWall("plate", plateGrid())};
    const double inf = std::numeric_limits<double>::infinity();
    s.insertions = {listInsertion({{0, 0, kR + 1e-3}}, kD, {0.0, 0.0, inf})};
    Simulation sim(s);
    sim.initialize();
    EXPECT_THROW(sim.step(), NonFiniteState);
    EXPECT_TRUE(sim.lost().empty());
}

/// A sphere moving straight down at 1 m/s without gravity, in the base domain with its floor
/// at `floor`; steps until it is gone or `maxSteps`, and returns the rebuilds and the losses.
struct Fall {
    std::vector<std::uint64_t> rebuildsAt;  ///< the rebuild count after each step (0: initial)
    std::vector<LostParticle> lost;
    std::uint64_t lastStep() const { return rebuildsAt.size() - 1; }
};
Fall fallThrough(double floor, std::uint64_t maxSteps) {
    Scenario s = baseScenario(1e-5, 1.0, 100.0);  // Δt = t_c/25
    s.simulation.gravity = {0, 0, 0};
    s.simulation.skin = 1e-4;
    s.domain.min[2] = floor;
    s.insertions = {listInsertion({{0, 0, 0}}, kD, {0, 0, -1.0})};  // 10 µm a step
    Simulation sim(s);
    sim.initialize();
    Fall f;
    f.rebuildsAt.push_back(sim.rebuildCount());
    while (sim.stepCount() < maxSteps && sim.particles().size() == 1) {
        sim.step();
        f.rebuildsAt.push_back(sim.rebuildCount());
    }
    f.lost = sim.lost();
    return f;
}

// A particle that leaves the domain is removed at the next neighbour-list rebuild that motion
// calls for, not at once (which made a silo rebuild at every step): the rebuilds are those of
// the same fall in a domain it does not leave, and it is removed no farther beyond the face
// than half the skin and one step's move.
TEST(Domain, AParticleThatLeavesIsRemovedAtTheNextRebuild) {
    const double floor = -0.01003;  // crossed at step 1004, between two rebuilds (every 6 steps)
    const Fall leaving = fallThrough(floor, 3000);
    ASSERT_EQ(leaving.lost.size(), 1u);
    const std::uint64_t gone = leaving.lastStep();
    ASSERT_LT(gone, 3000u);
    const Fall staying = fallThrough(-0.03, gone);
    ASSERT_EQ(staying.lastStep(), gone);
    EXPECT_EQ(staying.rebuildsAt[gone], leaving.rebuildsAt[gone]);
    EXPECT_EQ(staying.rebuildsAt[gone - 1] + 1, leaving.rebuildsAt[gone])
        << "the particle was removed at a step without a rebuild of its own";
    const LostParticle& p = leaving.lost[0];
    EXPECT_DOUBLE_EQ(p.time, static_cast<double>(gone) * 1e-5);
    EXPECT_LT(p.position.z(), floor);
    EXPECT_LE(floor - p.position.z(), 0.5e-4 + 1e-5 + 1e-12);  // half the skin + one step
    EXPECT_GT(gone, 1004u) << "removed at the step it left";
}

// One that creeps out, 1 nm a step against a skin of 0.1 mm, asks for no rebuild of its own
// for 50,000 steps; it is removed once the lists are 100 steps old.
TEST(Domain, AParticleThatCreepsOutIsRemovedWithinAHundredSteps) {
    Scenario s = baseScenario(1e-5, 1.0, 100.0);
    s.simulation.gravity = {0, 0, 0};
    s.simulation.skin = 1e-4;
    const double floor = s.domain.min[2];
    s.insertions = {listInsertion({{0, 0, floor + 5.5e-9}}, kD, {0, 0, -1e-4})};
    Simulation sim(s);
    sim.initialize();
    const std::uint64_t initialRebuilds = sim.rebuildCount();
    while (sim.stepCount() < 1000 && sim.particles().size() == 1) sim.step();
    ASSERT_EQ(sim.lost().size(), 1u);
    // Outside from step 6 on; the lists were built at step 0, so they are 100 steps old then.
    EXPECT_EQ(sim.stepCount(), 100u);
    EXPECT_EQ(sim.rebuildCount(), initialRebuilds + 1);
    EXPECT_LT(sim.lost()[0].position.z(), floor);
}

TEST(Reporting, OneParticleAtTheEndOfAStepIsWhatAllParticlesGive) {
    // particleAt() completes one particle's half-kick instead of all of them (a new largest
    // overlap can be reported every step); it must give the bits particles() gives.
    Scenario s = baseScenario(expectedContactTime(1e4, kMass, 0.5) / 50.0, 1.0, 1e4);
    s.walls = {gridWall("plate", plateGrid())};
    s.insertions = {
        listInsertion({{0, 0, kR + 1e-5}, {0.0004, 0, 2 * kR + 3e-4}}, kD, {0.01, 0, -0.2})};
    Simulation sim(s);
    sim.initialize();
    std::uint64_t contacts = 0;
    for (int n = 0; n < 300; ++n) {
        sim.step();
        contacts += sim.statistics().wallContacts + sim.statistics().pairContacts;
    }
    ASSERT_GT(contacts, 0u);
    std::vector<Simulation::ParticleAt> one;
    for (std::uint32_t k = 0; k < 2; ++k) one.push_back(sim.particleAt(k));
    const Particles& all = sim.particles();
    for (std::uint32_t k = 0; k < 2; ++k) {
        EXPECT_EQ(one[k].id, all.id[k]);
        EXPECT_EQ(one[k].position, all.position[k]);
        EXPECT_EQ(one[k].velocity, all.velocity[k]);
        EXPECT_EQ(sim.particleAt(k).velocity, all.velocity[k]);  // once completed, unchanged
    }
}

TEST(Reporting, OneParticleInAPackingOfManyBlocksIsWhatAllParticlesGive) {
    // 1,200 spheres, packed so that they touch, fill three blocks of the neighbour list: pairs
    // across blocks add their forces to the second block in the next pass over the particles,
    // and particleAt() must add them for its particle as that pass would.
    Scenario s = baseScenario(expectedContactTime(1e4, kMass, 0.5) / 50.0, 1.0, 1e4);
    s.walls = {gridWall("plate", plateGrid())};
    std::vector<Vec3Spec> positions;
    const double a = 0.995 * kD;  // closer than a diameter: every neighbour touches
    for (int k = 0; k < 10; ++k)
        for (int j = 0; j < 10; ++j)
            for (int i = 0; i < 12; ++i)
                positions.push_back({i * a + 1e-6 * (j % 3), j * a, kR + k * a});
    s.insertions = {listInsertion(positions, kD)};
    Simulation sim(s);
    sim.initialize();
    for (int n = 0; n < 20; ++n) sim.step();
    ASSERT_GT(sim.particles().size(), 2 * kBlockSize);
    ASSERT_GT(sim.statistics().pairContacts, 2000u);
    for (int n = 0; n < 3; ++n) sim.step();
    std::vector<Simulation::ParticleAt> one;
    for (std::uint32_t k = 0; k < positions.size(); ++k) one.push_back(sim.particleAt(k));
    const Particles& all = sim.particles();
    for (std::uint32_t k = 0; k < positions.size(); ++k) {
        ASSERT_EQ(one[k].id, all.id[k]);
        ASSERT_EQ(one[k].velocity, all.velocity[k]) << "slot " << k;
    }
}

TEST(Momentum, FrictionalBinaryCollisionConservesMomentumAndAngularMomentum) {
    const double k = 1e3;
    Scenario s = baseScenario(expectedContactTime(k, 0.5 * kMass, 0.7) / 100.0, 0.004, k);
    s.simulation.gravity = {0, 0, 0};
    s.materials[0].restitution = 0.7;
    s.materials[0].friction = 0.5;
    s.materials[0].rollingFriction = 0.1;
    // Two spheres of different size on an oblique course, one spinning.
    s.insertions = {listInsertion({{0.0, 0.0, 0.01}}, kD, {0.2, 0.03, 0.01}),
                    listInsertion({{0.002, 0.0003, 0.0101}}, 1.5 * kD, {-0.15, 0.0, 0.0})};
    s.insertions[1].name = "second";
    s.insertions[0].angularVelocity = {0.0, 50.0, 20.0};
    Simulation sim(s);
    sim.initialize();
    auto momentum = [&] {
        const Particles& p = sim.particles();
        Vec3 P = Vec3::Zero(), L = Vec3::Zero();
        for (std::size_t i = 0; i < p.size(); ++i) {
            P += p.mass[i] * p.velocity[i];
            L += p.mass[i] * p.position[i].cross(p.velocity[i]) +
                 p.angularVelocity[i] / p.invInertia[i];
        }
        return std::make_pair(P, L);
    };
    const auto [p0, l0] = momentum();
    bool touched = false;
    while (sim.time() < 0.004) {
        sim.step();
        touched = touched || sim.statistics().pairContacts > 0;
    }
    const auto [p1, l1] = momentum();
    ASSERT_TRUE(touched);
    EXPECT_LT((p1 - p0).norm(), 1e-13 * p0.norm());
    EXPECT_LT((l1 - l0).norm(), 1e-11 * l0.norm());
}

/// Runs one sphere for 8 ms with a grid wall and with the analytic planes it stands for, and
/// returns the largest distance between the two trajectories. For a drop on the plate: the
/// fall, one bounce (about 100 steps in contact) and 5 ms of flight after it. The grid stores φ
/// in float (relative error ~5e-8), which leaves a rebound velocity different by ~1e-7 m/s, so
/// in a long flight the distance grows by about 1e-10 m per millisecond.
double trajectoryDifference(const Vec3Spec& start, const Vec3Spec& velocity, const Vec3Spec& spin,
                            const WallSpec& gridWalls, const std::vector<WallSpec>& planes) {
    const double endTime = 0.008;
    const double k = 1e4;
    auto make = [&](const std::vector<WallSpec>& walls) {
        Scenario s = baseScenario(expectedContactTime(k, kMass, 0.9) / 50.0, endTime, k);
        s.walls = walls;
        s.insertions = {listInsertion({start}, kD, velocity)};
        s.insertions[0].angularVelocity = spin;
        auto sim = std::make_unique<Simulation>(s);
        sim->initialize();
        return sim;
    };
    auto grid = make({gridWalls});
    auto plane = make(planes);
    double worst = 0.0;
    std::uint64_t contacts = 0;
    while (grid->time() < endTime) {
        grid->step();
        plane->step();
        contacts += grid->statistics().wallContacts;
        worst = std::max(worst,
                         (grid->particles().position[0] - plane->particles().position[0]).norm());
    }
    EXPECT_GT(contacts, 40u);
    return worst;
}

double trajectoryDifference(double height, const Vec3Spec& velocity, const Vec3Spec& spin) {
    return trajectoryDifference({0.0, 0.0, height}, velocity, spin, gridWall("plate", plateGrid()),
                                {planeWall("plane", {0, 0, 0}, {0, 0, 1})});
}

TEST(SdfAgainstPlane, DropGivesTheSameTrajectory) {
    EXPECT_LT(trajectoryDifference(kR + 1e-3, {0, 0, -0.3}, {0, 0, 0}), 1e-9);
}

TEST(SdfAgainstPlane, AConcaveCornerOfOneGridActsAsItsThreeFaces) {
    // A sphere dropped into the corner of a box cavity (one grid, voxel 0.2 mm), drifting
    // towards both sides, bounces in the corner on the floor and the two sides at once, as on
    // three analytic planes: at the concave edges and the corner φ is the exact distance, not
    // the trilinear interpolant's shortfall there. Its centre, 2.5 voxels from each face, sits
    // mid-cell on the corner's diagonal, where that shortfall is largest (as in the lattice
    // benchmark).
    const WallSpec box = gridWall("box", boxCavityGrid(10, 0.2));
    const std::vector<WallSpec> planes = {planeWall("floor", {0, 0, 0}, {0, 0, 1}),
                                          planeWall("side x", {0, 0, 0}, {1, 0, 0}),
                                          planeWall("side y", {0, 0, 0}, {0, 1, 0})};
    EXPECT_LT(trajectoryDifference({kR + 1e-6, kR + 2e-6, kR + 1e-4}, {-0.01, -0.01, -0.1},
                                   {0, 0, 0}, box, planes),
              1e-9);
}

TEST(SdfAgainstPlane, SlideGivesTheSameTrajectory) {
    // Resting on the plate, thrown sideways with spin: it slides for 2v/(7μg) ≈ 19 ms.
    EXPECT_LT(trajectoryDifference(kR - kMass * 9.81 / 1e4, {0.2, 0.05, 0}, {30, -10, 5}), 1e-9);
}

TEST(MovingWall, ABeltCarriesASphereToTwoSeventhsOfItsSpeed) {
    // A plate that starts moving at V under a resting sphere: friction accelerates it and spins
    // it up until it rolls, v + ω r = V with m v = I ω / r → v = 2/7 V.
    const double k = 1e4, speed = 0.05, mu = 0.3;
    Scenario s = baseScenario(expectedContactTime(k, kMass, 0.5) / 50.0, 0.06, k);
    for (auto& m : s.materials) {
        m.restitution = 0.5;
        m.friction = mu;
    }
    WallSpec belt = gridWall("belt", plateGrid());
    belt.motion.type = MotionSpec::Type::Velocity;
    belt.motion.velocity = {speed, 0, 0};
    belt.motion.start = 0.01;
    s.walls = {belt};
    s.insertions = {listInsertion({{0.0, 0.0, kR - kMass * 9.81 / k}}, kD)};
    Simulation sim(s);
    sim.initialize();
    while (sim.time() < 0.06) sim.step();
    // Rolling is reached after t* = 2V/(7 μ g) = 4.9 ms; the run goes 50 ms past the start.
    EXPECT_NEAR(sim.particles().velocity[0].x(), 2.0 / 7.0 * speed, 0.01 * 2.0 / 7.0 * speed);
    // Friction at the bottom pushes +x, so the spin is about −y: ω_y r = −5/7 V.
    EXPECT_NEAR(sim.particles().angularVelocity[0].y() * kR, -5.0 / 7.0 * speed,
                0.01 * 5.0 / 7.0 * speed);
}

TEST(MovingWall, ReboundFromAnApproachingWallHasTheWallFrameRestitution) {
    // Wall moving up at V, sphere coming down at u: in the wall's frame it arrives at u + V and
    // leaves at e (u + V), so in the world it leaves at V + e (u + V).
    const double e = 0.8, u = 0.3, speed = 0.2;
    const double k = 1e4;
    const double dt = expectedContactTime(k, kMass, e) / 400.0;
    Scenario s = baseScenario(dt, 0.02, k);
    s.simulation.gravity = {0, 0, 0};
    s.materials[0].restitution = e;
    s.materials[1].restitution = e;
    WallSpec wall = gridWall("piston", plateGrid());
    wall.motion.type = MotionSpec::Type::Velocity;
    wall.motion.velocity = {0, 0, speed};
    s.walls = {wall};
    s.insertions = {listInsertion({{0.0, 0.0, kR + 2e-3}}, kD, {0, 0, -u})};
    Simulation sim(s);
    sim.initialize();
    bool contact = false;
    while (sim.time() < 0.02) {
        sim.step();
        if (sim.statistics().wallContacts > 0)
            contact = true;
        else if (contact)
            break;
    }
    ASSERT_TRUE(contact);
    const double expected = speed + e * (u + speed);
    EXPECT_NEAR(sim.particles().velocity[0].z(), expected, 0.01 * expected);
}

TEST(MovingWall, AnApproachingPlaneMeetsTheSphereWithoutRebuildingTheLists) {
    // A plane piston moving up at V towards a sphere at rest, 2 mm away (20 skins): every
    // particle is in a moving plane's contact list, so the lists need no rebuild while it
    // comes, and the sphere still leaves at V (1 + e).
    const double e = 0.8, speed = 0.2, k = 1e4;
    Scenario s = baseScenario(expectedContactTime(k, kMass, e) / 400.0, 0.02, k);
    s.simulation.gravity = {0, 0, 0};
    s.materials[0].restitution = e;
    s.materials[1].restitution = e;
    WallSpec piston = planeWall("piston", {0, 0, -kR - 2e-3}, {0, 0, 1});
    piston.motion.type = MotionSpec::Type::Velocity;
    piston.motion.velocity = {0, 0, speed};
    s.walls = {piston};
    s.insertions = {listInsertion({{0.0, 0.0, 0.0}}, kD)};
    Simulation sim(s);
    sim.initialize();
    const std::uint64_t rebuildsAtStart = sim.rebuildCount();
    while (sim.statistics().wallContacts == 0 && sim.time() < 0.02) sim.step();
    ASSERT_GT(sim.statistics().wallContacts, 0u);
    EXPECT_NEAR(sim.time(), 2e-3 / speed, 2.0 * sim.timeStep());  // it met the sphere in time
    EXPECT_EQ(sim.rebuildCount(), rebuildsAtStart);
    while (sim.statistics().wallContacts > 0 && sim.time() < 0.02) sim.step();
    const double expected = speed * (1.0 + e);
    EXPECT_NEAR(sim.particles().velocity[0].z(), expected, 0.01 * expected);
}

}  // namespace
}  // namespace sdfdem
