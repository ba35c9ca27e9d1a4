// The batched pair force (solver/engine/pair_force_batch.h) against the scalar law it batches:
// evaluateContact() of contact_law.h with the pair geometry (normal, overlap, lever arms,
// relative velocity at the contact point, the overlap circle's area) written out here one pair
// at a time. Every lane must give the scalar contact's force, torques and spring to the last
// bit, for any mix of lanes: sticking and sliding, fresh and carried springs, absolute and
// restitution damping, rolling resistance, Hertz–Mindlin, limitForce, cohesion and JKR (also
// past δ = 0), laws
// differing between lanes, and partial batches.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "solver/engine/pair_force_batch.h"

namespace sdfdem {
namespace {

struct Body {
    Vec3 x, v, w;
    double r, invMass;
};

struct Expected {
    Vec3 force, torqueI, torqueJ, spring;
    double overlap, overlapRatio;
};

/// One pair, scalar: the pair force as simulation.cpp evaluated it before batching.
Expected scalarPair(const Body& a, const Body& b, const PairLaw& law, Vec3 spring, double dt) {
    const Vec3 d = a.x - b.x;
    const double reach = a.r + b.r;
    const double dist = std::sqrt(d.squaredNorm());
    const Vec3 n = d * (1.0 / dist);
    const double overlap = reach - dist;
    const double ai = a.r - 0.5 * overlap, aj = b.r - 0.5 * overlap;
    const Vec3 vRel = a.v - b.v - (ai * a.w + aj * b.w).cross(n);
    const double mEff = 1.0 / (a.invMass + b.invMass);
    const double rEff = a.r * b.r / reach;
    const double dist2 = d.squaredNorm();
    const double areaOverPi =
        overlap * (dist + a.r - b.r) * (dist - a.r + b.r) * (dist + reach) / (4.0 * dist2);
    const ContactForce cf =
        evaluateContact(law, mEff, n, overlap, vRel, a.w - b.w, rEff, areaOverPi, dt, spring);
    const Vec3 nxft = n.cross(cf.tangential);
    return {cf.force, -ai * nxft + cf.rollTorque,  -aj * nxft - cf.rollTorque, spring,
            overlap,  overlap / std::min(a.r, b.r)};
}

PairLaw makeLaw(bool absolute, double muRoll, double kt, double e = 0.5) {
    PairLaw law;
    law.kn = 8000.0;
    law.kt = kt;
    law.absoluteDamping = absolute;
    law.etaN = 0.01;
    law.etaT = 0.008;
    law.beta = dampingRatioFactor(e);
    law.betaSqrtKn = law.beta * std::sqrt(law.kn);
    law.betaSqrtKt = law.beta * std::sqrt(law.kt);
    law.mu = 0.3;
    law.muRoll = muRoll;
    return law;
}

/// Hertz–Mindlin between soft glass-like beads (Y* 3·10⁷ Pa, G* 1.2·10⁷ Pa), with the
/// `extra` features.
PairLaw makeHertzLaw(double e, std::uint8_t extra, double muRoll = 0.0) {
    PairLaw law;
    law.features = kHertz | extra;
    law.youngEff = 3e7;
    law.shearEff = 1.2e7;
    law.hertzKn = 4.0 / 3.0 * law.youngEff;
    law.hertzKt = 8.0 * law.shearEff;
    law.beta = dampingRatioFactor(e);
    law.hertzEtaN = std::sqrt(5.0 / 6.0) * law.beta * std::sqrt(2.0 * law.youngEff);
    law.hertzEtaT = std::sqrt(5.0 / 6.0) * law.beta * std::sqrt(8.0 * law.shearEff);
    law.mu = 0.3;
    law.muRoll = muRoll;
    if (extra & kCohesion) law.cohesion = 3e5;
    if (extra & kJkr) {  // W = 0.05 J/m² (contact_table.cpp's setJkr)
        law.workOfAdhesion = 0.05;
        law.jkrIndent = std::sqrt(2.0 * M_PI * 0.05 / law.youngEff);
        law.jkrAdhesion = std::sqrt(8.0 * M_PI * 0.05 * law.youngEff);
        law.jkrBreak = 0.75 * std::cbrt(M_PI * M_PI * 0.05 * 0.05 / (law.youngEff * law.youngEff));
    }
    return law;
}

class PairForceBatchTest : public ::testing::Test {
  protected:
    /// Random touching pairs of glass-like beads (r 0.4–0.6 mm, overlap up to 2 %), with
    /// velocities and spins that make some contacts stick and others slide, and springs that
    /// are zero, in the tangent plane, tilted out of it or long enough to slide.
    void makePairs(int count, unsigned seed) {
        std::mt19937_64 rng(seed);
        std::uniform_real_distribution<double> u(-1.0, 1.0), radius(4e-4, 6e-4), unit(0.0, 1.0);
        for (int k = 0; k < count; ++k) {
            Body a, b;
            a.r = radius(rng);
            b.r = radius(rng);
            const Vec3 dir = Vec3(u(rng), u(rng), u(rng)).normalized();
            const double overlap = 0.02 * std::min(a.r, b.r) * unit(rng);
            a.x = Vec3(u(rng), u(rng), u(rng)) * 1e-2;
            b.x = a.x - dir * (a.r + b.r - overlap);
            a.v = Vec3(u(rng), u(rng), u(rng)) * 0.2;
            b.v = Vec3(u(rng), u(rng), u(rng)) * 0.2;
            a.w = Vec3(u(rng), u(rng), u(rng)) * 300.0;
            b.w = Vec3(u(rng), u(rng), u(rng)) * 300.0;
            a.invMass = 1.0 / (2500.0 * 4.0 / 3.0 * M_PI * a.r * a.r * a.r);
            b.invMass = 1.0 / (2500.0 * 4.0 / 3.0 * M_PI * b.r * b.r * b.r);
            Vec3 spring = Vec3::Zero();
            switch (k % 4) {
                case 0:
                    break;  // fresh
                case 1:
                    spring = dir.unitOrthogonal() * 1e-7;
                    break;  // sticks
                case 2:
                    spring = Vec3(u(rng), u(rng), u(rng)) * 1e-6;
                    break;  // tilted
                case 3:
                    spring = dir.unitOrthogonal() * 1e-4;
                    break;  // slides
            }
            bodiesI.push_back(a);
            bodiesJ.push_back(b);
            springs.push_back(spring);
        }
    }

    /// Runs the pairs through the batch in groups of `lanes` (≤ kPairLanes), law(k) per pair,
    /// and compares every result with the scalar pair.
    template <typename LawOf>
    void expectBatchEqualsScalar(int lanes, const LawOf& lawOf) {
        const double dt = 2e-6;
        int sliding = 0;
        for (std::size_t first = 0; first < bodiesI.size(); first += lanes) {
            const int count =
                static_cast<int>(std::min<std::size_t>(lanes, bodiesI.size() - first));
            PairBatch batch;
            for (int l = 0; l < count; ++l) {
                const Body &a = bodiesI[first + l], &b = bodiesJ[first + l];
                batch.set(l, a.x - b.x, a.r, b.r, a.v - b.v, a.w, b.w, springs[first + l],
                          a.invMass, b.invMass, &lawOf(first + l));
            }
            batch.padFrom(count);
            PairBatchResult out;
            pairForceBatch(batch, dt, out);
            for (int l = 0; l < count; ++l) {
                const std::size_t k = first + l;
                const PairLaw& law = lawOf(k);
                const Expected e = scalarPair(bodiesI[k], bodiesJ[k], law, springs[k], dt);
                SCOPED_TRACE(testing::Message() << "pair " << k << " lane " << l);
                EXPECT_EQ(out.fx[l], e.force.x());
                EXPECT_EQ(out.fy[l], e.force.y());
                EXPECT_EQ(out.fz[l], e.force.z());
                EXPECT_EQ(out.tix[l], e.torqueI.x());
                EXPECT_EQ(out.tiy[l], e.torqueI.y());
                EXPECT_EQ(out.tiz[l], e.torqueI.z());
                EXPECT_EQ(out.tjx[l], e.torqueJ.x());
                EXPECT_EQ(out.tjy[l], e.torqueJ.y());
                EXPECT_EQ(out.tjz[l], e.torqueJ.z());
                EXPECT_EQ(out.sx[l], e.spring.x());
                EXPECT_EQ(out.sy[l], e.spring.y());
                EXPECT_EQ(out.sz[l], e.spring.z());
                EXPECT_EQ(out.overlap[l], e.overlap);
                EXPECT_EQ(out.overlapRatio[l], e.overlapRatio);
                const Vec3 ft = e.force - e.force.dot((bodiesI[k].x - bodiesJ[k].x).normalized()) *
                                              (bodiesI[k].x - bodiesJ[k].x).normalized();
                const double fn = std::abs(e.force.dot((bodiesI[k].x - bodiesJ[k].x).normalized()));
                if (ft.norm() > (1.0 - 1e-9) * law.mu * fn) ++sliding;
            }
        }
        // The pairs really cover both regimes of the Coulomb law.
        EXPECT_GT(sliding, 0);
        EXPECT_LT(sliding, static_cast<int>(bodiesI.size()));
    }

    std::vector<Body> bodiesI, bodiesJ;
    std::vector<Vec3> springs;
};

TEST_F(PairForceBatchTest, AbsoluteDampingFullBatchesMatchTheScalarLawBitForBit) {
    makePairs(400, 1);
    const PairLaw law = makeLaw(true, 0.0, 8000.0);
    expectBatchEqualsScalar(kPairLanes, [&](std::size_t) -> const PairLaw& { return law; });
}

TEST_F(PairForceBatchTest, RestitutionDampingAndRollingResistanceMatchTheScalarLaw) {
    makePairs(400, 2);
    const PairLaw law = makeLaw(false, 0.05, 6000.0, 0.7);
    expectBatchEqualsScalar(kPairLanes, [&](std::size_t) -> const PairLaw& { return law; });
}

TEST_F(PairForceBatchTest, LanesWithDifferentLawsMatchTheScalarLawOfEach) {
    // Mixed damping kinds, rolling only on some, and a law without tangential spring (k_t = 0:
    // the spring is not reset when sliding) side by side in one batch.
    makePairs(401, 3);
    const PairLaw laws[] = {makeLaw(true, 0.0, 8000.0), makeLaw(false, 0.1, 8000.0, 0.3),
                            makeLaw(false, 0.0, 0.0, 0.9)};
    expectBatchEqualsScalar(kPairLanes,
                            [&](std::size_t k) -> const PairLaw& { return laws[(k * 7) % 3]; });
}

TEST_F(PairForceBatchTest, PartialBatchesMatchTheScalarLaw) {
    makePairs(90, 4);
    const PairLaw law = makeLaw(false, 0.0, 8000.0);
    for (int lanes = 1; lanes < kPairLanes; ++lanes)
        expectBatchEqualsScalar(lanes, [&](std::size_t) -> const PairLaw& { return law; });
}

TEST_F(PairForceBatchTest, HertzMindlinFullBatchesMatchTheScalarLaw) {
    makePairs(400, 5);
    const PairLaw law = makeHertzLaw(0.6, 0, 0.05);
    expectBatchEqualsScalar(kPairLanes, [&](std::size_t) -> const PairLaw& { return law; });
}

TEST_F(PairForceBatchTest, LinearHertzLimitForceAndCohesionLanesMixedMatchTheScalarLawOfEach) {
    makePairs(403, 6);
    PairLaw linearLimited = makeLaw(false, 0.0, 8000.0, 0.4);
    linearLimited.features = kLimitForce;
    PairLaw linearCohesive = makeLaw(true, 0.02, 8000.0);
    linearCohesive.features = kCohesion;
    linearCohesive.cohesion = 3e5;
    const PairLaw laws[] = {makeLaw(false, 0.0, 8000.0),
                            makeHertzLaw(0.5, kLimitForce),
                            makeHertzLaw(0.9, kCohesion, 0.1),
                            makeHertzLaw(0.3, kLimitForce | kCohesion),
                            linearLimited,
                            linearCohesive};
    expectBatchEqualsScalar(kPairLanes,
                            [&](std::size_t k) -> const PairLaw& { return laws[(k * 5) % 6]; });
    for (int lanes = 1; lanes < kPairLanes; ++lanes)
        expectBatchEqualsScalar(lanes,
                                [&](std::size_t k) -> const PairLaw& { return laws[(k * 7) % 6]; });
}

TEST_F(PairForceBatchTest, JkrLanesTouchingAndPastTouchingMatchTheScalarLawAmongOthers) {
    makePairs(402, 7);
    const PairLaw laws[] = {makeHertzLaw(0.5, kJkr), makeLaw(false, 0.0, 8000.0),
                            makeHertzLaw(0.9, kJkr | kLimitForce, 0.1), makeHertzLaw(0.6, 0)};
    // Every other JKR pair apart by up to 0.9 δ_c: a contact that holds past δ = 0.
    for (std::size_t k = 0; k < bodiesI.size(); ++k) {
        const PairLaw& law = laws[(k * 3) % 4];
        if (!(law.features & kJkr) || k % 2) continue;
        const Body& a = bodiesI[k];
        Body& b = bodiesJ[k];
        const double rEff = a.r * b.r / (a.r + b.r);
        const double gap = 0.9 * law.jkrBreak * std::cbrt(rEff) * ((k % 7) / 6.0);
        b.x = a.x - (a.x - b.x).normalized() * (a.r + b.r + gap);
    }
    expectBatchEqualsScalar(kPairLanes,
                            [&](std::size_t k) -> const PairLaw& { return laws[(k * 3) % 4]; });
    expectBatchEqualsScalar(3, [&](std::size_t k) -> const PairLaw& { return laws[(k * 3) % 4]; });
}

TEST_F(PairForceBatchTest, LimitForceLeavesNoPullAndCohesionPullsByTheOverlapArea) {
    // Independent of evaluateContact: two beads parting head-on along x, faster than their
    // spring pushes, so the dashpot pulls (F_n < 0) unless limitForce clips it.
    const double r = 5e-4, overlap = 1e-6, vn = 0.5;
    Body a{Vec3(2 * r - overlap, 0, 0), Vec3(0.5 * vn, 0, 0), Vec3::Zero(), r, 1.0 / 1.3e-6};
    Body b{Vec3::Zero(), Vec3(-0.5 * vn, 0, 0), Vec3::Zero(), r, 1.0 / 1.3e-6};
    auto normalForce = [&](const PairLaw& law) {
        PairBatch batch;
        batch.set(0, a.x - b.x, a.r, b.r, a.v - b.v, a.w, b.w, Vec3::Zero(), a.invMass, b.invMass,
                  &law);
        batch.padFrom(1);
        PairBatchResult out;
        pairForceBatch(batch, 1e-7, out);
        return out.fx[0];
    };
    const PairLaw plain = makeHertzLaw(0.3, 0);
    const double rEff = 0.5 * r, root = std::sqrt(rEff * overlap), mEff = 0.65e-6;
    const double hertz =
        plain.hertzKn * root * overlap - plain.hertzEtaN * std::sqrt(mEff * root) * vn;
    ASSERT_LT(hertz, 0.0);
    EXPECT_NEAR(normalForce(plain), hertz, 1e-9 * std::abs(hertz));
    EXPECT_EQ(normalForce(makeHertzLaw(0.3, kLimitForce)), 0.0);
    // Equal spheres at distance d = 2r − δ: the overlap circle has a² = δ (d + 2r) / 4 / d² · d²
    // = r δ − δ²/4, so F_coh = −k_c π (r δ − δ²/4).
    const PairLaw sticky = makeHertzLaw(0.3, kLimitForce | kCohesion);
    const double area = M_PI * (r * overlap - 0.25 * overlap * overlap);
    EXPECT_NEAR(normalForce(sticky), -sticky.cohesion * area, 1e-9 * sticky.cohesion * area);
}

TEST_F(PairForceBatchTest, AHeadOnContactGivesTheAnalyticNormalForce) {
    // Independent of evaluateContact: two beads approaching head-on along x, no spin, no spring.
    // F = (k_n δ − η_n v_n) n on i, n = +x; no tangential force, no torque.
    Body a{Vec3(0.99e-3, 0, 0), Vec3(-0.1, 0, 0), Vec3::Zero(), 5e-4, 1.0 / 1.3e-6};
    Body b{Vec3::Zero(), Vec3(0.05, 0, 0), Vec3::Zero(), 5e-4, 1.0 / 1.3e-6};
    const PairLaw law = makeLaw(true, 0.0, 8000.0);
    PairBatch batch;
    batch.set(0, a.x - b.x, a.r, b.r, a.v - b.v, a.w, b.w, Vec3::Zero(), a.invMass, b.invMass,
              &law);
    batch.padFrom(1);
    PairBatchResult out;
    pairForceBatch(batch, 1e-6, out);
    const double overlap = 1e-3 - 0.99e-3, vn = -0.15;
    EXPECT_NEAR(out.overlap[0], overlap, 1e-18);
    EXPECT_NEAR(out.fx[0], law.kn * overlap - law.etaN * vn, 1e-12);
    EXPECT_EQ(out.fy[0], 0.0);
    EXPECT_EQ(out.fz[0], 0.0);
    EXPECT_EQ(out.tiy[0], 0.0);
    EXPECT_EQ(out.tjz[0], 0.0);
    EXPECT_NEAR(out.overlapRatio[0], overlap / 5e-4, 1e-12);
}

}  // namespace
}  // namespace sdfdem
