// The contact record ([output] contacts = true, Simulation::contacts()): it changes no bit of
// the run, it is the same for any thread count, its forces add up to each particle's contact
// force and each wall's load, and on a column at rest each contact carries the weight above it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>

#include "solver/engine/simulation.h"
#include "solver/scenario/scenario.h"
#include "tests/solver_test_support.h"

namespace sdfdem {
namespace {

/// tests/data/determinism.toml (a bed of 300 spheres in a box of planes, pushed by a moving
/// wall: pairs within and across blocks, five walls) to its end.
std::unique_ptr<Simulation> runDeterminismScenario(bool record, int threads) {
    Scenario s = loadScenarioFile(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
    s.output.contacts = record;
    s.simulation.threads = threads;
    auto sim = std::make_unique<Simulation>(s);
    sim->initialize();
    const auto steps =
        static_cast<std::uint64_t>(std::llround(s.simulation.endTime / s.simulation.timeStep));
    while (sim->stepCount() < steps) sim->step();
    return sim;
}

TEST(ContactRecord, RecordingChangesNoBitAndIsTheSameForAnyThreadCount) {
    const auto plain = runDeterminismScenario(false, 2);
    EXPECT_FALSE(plain->contacts().has_value());
    const auto one = runDeterminismScenario(true, 1);
    const auto two = runDeterminismScenario(true, 2);
    EXPECT_EQ(one->stateHash(), plain->stateHash());
    EXPECT_EQ(two->stateHash(), plain->stateHash());
    const ContactList a = one->contacts().value(), b = two->contacts().value();
    ASSERT_EQ(a.pairs.size(), b.pairs.size());
    ASSERT_EQ(a.walls.size(), b.walls.size());
    EXPECT_GT(a.pairs.size(), 300u);
    EXPECT_GT(a.walls.size(), 0u);
    for (std::size_t k = 0; k < a.pairs.size(); ++k) {
        EXPECT_EQ(a.pairs[k].i, b.pairs[k].i);
        EXPECT_EQ(a.pairs[k].j, b.pairs[k].j);
        EXPECT_EQ(a.pairs[k].force, b.pairs[k].force) << "pair " << k;
        EXPECT_EQ(a.pairs[k].overlap, b.pairs[k].overlap) << "pair " << k;
    }
    for (std::size_t k = 0; k < a.walls.size(); ++k) {
        EXPECT_EQ(a.walls[k].force, b.walls[k].force) << "wall contact " << k;
        EXPECT_EQ(a.walls[k].point, b.walls[k].point) << "wall contact " << k;
    }
}

// Newton's third law from the other side: a particle's record entries (+F as i, −F as j, and
// its wall contacts) sum to the contact force the force pass gave it, and each wall's entries
// to minus its load; the entries per particle are its coordination number.
TEST(ContactRecord, ForcesAddUpToEachParticlesContactForceAndEachWallsLoad) {
    const auto sim = runDeterminismScenario(true, 2);
    const ContactList list = sim->contacts().value();
    const Simulation::ContactState state = sim->contactState();
    const std::size_t n = sim->particles().size();
    std::vector<Vec3> sum(n, Vec3::Zero());
    std::vector<std::uint32_t> count(n, 0u);
    double largest = 0.0;
    for (const PairContactRecord& p : list.pairs) {
        sum[p.i] += p.force;
        sum[p.j] -= p.force;
        ++count[p.i], ++count[p.j];
        largest = std::max(largest, p.force.norm());
        EXPECT_NEAR(p.normal.norm(), 1.0, 1e-12);
        // The normal points from j to i and the overlap is the gap's deficit.
        const Vec3 d = sim->particles().position[p.i] - sim->particles().position[p.j];
        EXPECT_NEAR(p.normal.dot(d), d.norm(), 1e-15);
        EXPECT_NEAR(p.overlap,
                    sim->particles().radius[p.i] + sim->particles().radius[p.j] - d.norm(), 1e-15);
    }
    std::vector<Vec3> wallSum(sim->walls().size(), Vec3::Zero());
    for (const WallContactRecord& w : list.walls) {
        sum[w.particle] += w.force;
        ++count[w.particle];
        wallSum[w.wall] -= w.force;
        EXPECT_GT(w.overlap, 0.0);
    }
    for (std::size_t k = 0; k < n; ++k) {
        EXPECT_LT((sum[k] - state.force[k]).norm(), 1e-12 * largest) << "particle " << k;
        EXPECT_EQ(count[k], state.coordination[k]) << "particle " << k;
    }
    for (std::size_t w = 0; w < wallSum.size(); ++w)
        EXPECT_LT((wallSum[w] - sim->statistics().wallLoads[w].force).norm(), 1e-12 * largest * n)
            << sim->walls()[w].name;
}

// Ten spheres stacked on a plate (a grid wall) and left to rest: the contact under sphere k
// carries the weight of the 10 − k spheres above it, F_n = (10 − k) m g, with the overlap
// F_n / k_n of the linear law; the plate's contact carries all ten, at the middle of its
// overlap on the plate's top face z = 0.
TEST(ContactRecord, AColumnAtRestCarriesTheWeightAboveEachContact) {
    const double d = 1e-3, r = 0.5 * d, k = 1e3;
    const double m = 2500.0 * M_PI / 6.0 * d * d * d, weight = m * 9.81;
    Scenario s = test::baseScenario(4e-6, 0.2, k);
    for (MaterialSpec& material : s.materials) material.restitution = 0.5;  // at rest by 0.2 s
    s.walls = {test::gridWall("plate", test::plateGrid())};
    std::vector<Vec3Spec> column;
    for (int q = 0; q < 10; ++q) column.push_back({0.0, 0.0, r + q * d});
    s.insertions = {test::listInsertion(column, d)};
    s.output.contacts = true;
    Simulation sim(s);
    sim.initialize();
    while (sim.time() < 0.2) sim.step();
    const ContactList list = sim.contacts().value();
    ASSERT_EQ(list.pairs.size(), 9u);
    ASSERT_EQ(list.walls.size(), 1u);
    const Particles& P = sim.particles();
    for (const PairContactRecord& p : list.pairs) {
        // The lower sphere of the pair is the k-th from the bottom.
        const double zLow = std::min(P.position[p.i].z(), P.position[p.j].z());
        const int below = static_cast<int>(std::lround((zLow - r) / d));
        const double want = (10 - (below + 1)) * weight;
        const double normalForce = p.force.dot(p.normal);
        EXPECT_NEAR(normalForce, want, 0.01 * want) << "contact above sphere " << below;
        EXPECT_NEAR(p.overlap, normalForce / k, 0.01 * normalForce / k);
        EXPECT_NEAR(std::abs(p.normal.z()), 1.0, 1e-9);
    }
    const WallContactRecord& floor = list.walls[0];
    EXPECT_EQ(floor.wall, 0u);
    EXPECT_NEAR(floor.force.z(), 10.0 * weight, 0.01 * 10.0 * weight);
    EXPECT_NEAR(floor.overlap, floor.force.z() / k, 0.01 * floor.force.z() / k);
    EXPECT_NEAR(floor.normal.z(), 1.0, 1e-6);
    EXPECT_NEAR(floor.point.z(), -0.5 * floor.overlap, 1e-3 * floor.overlap);
}

// A restored state holds no contact forces: there is no record until the next step.
TEST(ContactRecord, ARestoredStateHasNoRecordUntilItsFirstStep) {
    const auto sim = runDeterminismScenario(true, 2);
    Scenario s = loadScenarioFile(SDFDEM_SOURCE_DIR "/tests/data/determinism.toml");
    s.output.contacts = true;
    Simulation again(s);
    again.restore(sim->state());
    EXPECT_FALSE(again.contacts().has_value());
    again.step();
    EXPECT_TRUE(again.contacts().has_value());
}

}  // namespace
}  // namespace sdfdem
