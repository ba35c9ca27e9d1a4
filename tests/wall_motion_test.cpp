// Prescribed wall motion against hand-computed answers: where a wall is and how fast its points
// move at given times, for keyframes (linear between them, held outside), translation at a
// velocity during a window, and rotation about an axis through a centre (angle ω t, point
// velocity ω × (p − c)).
#include <gtest/gtest.h>

#include <cmath>

#include "solver/engine/wall_motion.h"

namespace sdfdem {
namespace {

constexpr double kTol = 1e-14;  // a few roundings of numbers of order 1

void expectNear(const Vec3& got, const Vec3& want, const char* what) {
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(got[i], want[i], kTol) << what << " [" << i << "]";
}

PoseSpec at(const Vec3Spec& position) {
    PoseSpec p;
    p.position = position;
    return p;
}

/// Offsets (0, 0, 0) at 0.1 s, (0.02, 0, −0.01) at 0.3 s, (0.02, 0.04, −0.01) at 0.7 s.
MotionSpec keyframes() {
    MotionSpec m;
    m.type = MotionSpec::Type::Keyframes;
    m.times = {0.1, 0.3, 0.7};
    m.positions = {{0.0, 0.0, 0.0}, {0.02, 0.0, -0.01}, {0.02, 0.04, -0.01}};
    return m;
}

TEST(WallMotion, FixedWallStaysAtItsPose) {
    const WallMotion motion(at({1.0, 2.0, 3.0}), MotionSpec{});
    EXPECT_TRUE(motion.isFixed());
    for (double t : {0.0, 1.0, 100.0}) {
        const WallKinematics k = motion.at(t);
        expectNear(k.pose.translation, Vec3(1.0, 2.0, 3.0), "translation");
        expectNear(k.velocityAt(Vec3(5.0, 0.0, 0.0)), Vec3::Zero(), "velocity");
    }
}

TEST(WallMotion, KeyframesInterpolateLinearlyWithTheSegmentsVelocity) {
    const WallMotion motion(at({1.0, 2.0, 3.0}), keyframes());
    EXPECT_FALSE(motion.isFixed());
    // t = 0.2 s: half way through the first segment.
    WallKinematics k = motion.at(0.2);
    expectNear(k.pose.translation, Vec3(1.01, 2.0, 2.995), "translation at 0.2 s");
    // (0.02, 0, −0.01) m over 0.2 s
    expectNear(k.velocity, Vec3(0.1, 0.0, -0.05), "velocity at 0.2 s");
    expectNear(k.angularVelocity, Vec3::Zero(), "angular velocity at 0.2 s");
    // Every point of a translating wall moves at the same velocity.
    expectNear(k.velocityAt(Vec3(-3.0, 7.0, 0.5)), Vec3(0.1, 0.0, -0.05), "point velocity");
    // t = 0.6 s: three quarters through the second, (0, 0.04, 0) m over 0.4 s.
    k = motion.at(0.6);
    expectNear(k.pose.translation, Vec3(1.02, 2.03, 2.99), "translation at 0.6 s");
    expectNear(k.velocity, Vec3(0.0, 0.1, 0.0), "velocity at 0.6 s");
}

TEST(WallMotion, AKeyframeIsReachedExactlyAndStartsTheNextSegment) {
    const WallKinematics k = WallMotion(at({1.0, 2.0, 3.0}), keyframes()).at(0.3);
    expectNear(k.pose.translation, Vec3(1.02, 2.0, 2.99), "translation at 0.3 s");
    expectNear(k.velocity, Vec3(0.0, 0.1, 0.0), "velocity at 0.3 s");
}

TEST(WallMotion, KeyframesHoldTheFirstOffsetBeforeAndTheLastAfter) {
    const WallMotion motion(at({1.0, 2.0, 3.0}), keyframes());
    for (double t : {0.0, 0.05, 0.1}) {
        const WallKinematics k = motion.at(t);
        expectNear(k.pose.translation, Vec3(1.0, 2.0, 3.0), "translation before");
        expectNear(k.velocity, Vec3::Zero(), "velocity before");
    }
    for (double t : {0.7, 0.8, 10.0}) {
        const WallKinematics k = motion.at(t);
        expectNear(k.pose.translation, Vec3(1.02, 2.04, 2.99), "translation after");
        expectNear(k.velocity, Vec3::Zero(), "velocity after");
    }
}

TEST(WallMotion, KeyframeOffsetsAreInTheWorldAfterTheInitialRotation) {
    // Initial pose: 90° about z, then moved to (1, 2, 3). The wall point (1, 0, 0) starts at
    // (1, 3, 3); the offset (0.01, 0, −0.005) at 0.2 s moves it in world axes.
    PoseSpec pose = at({1.0, 2.0, 3.0});
    pose.rotationAxis = {0.0, 0.0, 1.0};
    pose.rotationAngleDeg = 90.0;
    const WallKinematics k = WallMotion(pose, keyframes()).at(0.2);
    expectNear(k.pose.toWorld(Vec3(1.0, 0.0, 0.0)), Vec3(1.01, 3.0, 2.995), "wall point");
    expectNear(k.pose.toWall(Vec3(1.01, 3.0, 2.995)), Vec3(1.0, 0.0, 0.0), "back");
}

TEST(WallMotion, VelocityMotionMovesOnlyDuringItsWindow) {
    MotionSpec m;
    m.type = MotionSpec::Type::Velocity;
    m.velocity = {0.5, 0.0, -0.25};
    m.start = 0.2;
    m.stop = 0.6;
    const WallMotion motion(at({0.0, 0.0, 1.0}), m);
    // before: at rest at the initial pose; during: v (t − start); after: v (stop − start).
    expectNear(motion.at(0.1).pose.translation, Vec3(0.0, 0.0, 1.0), "before");
    expectNear(motion.at(0.1).velocity, Vec3::Zero(), "velocity before");
    expectNear(motion.at(0.5).pose.translation, Vec3(0.15, 0.0, 0.925), "during");
    expectNear(motion.at(0.5).velocity, Vec3(0.5, 0.0, -0.25), "velocity during");
    expectNear(motion.at(2.0).pose.translation, Vec3(0.2, 0.0, 0.9), "after");
    expectNear(motion.at(2.0).velocity, Vec3::Zero(), "velocity after");
}

/// ω = 2 rad/s about z (given with length 2) through c = (0.1, 0, 0), during [0.5, 1.5] s.
MotionSpec rotationAboutZ() {
    MotionSpec m;
    m.type = MotionSpec::Type::Rotation;
    m.axis = {0.0, 0.0, 2.0};
    m.center = {0.1, 0.0, 0.0};
    m.angularVelocity = 2.0;
    m.start = 0.5;
    m.stop = 1.5;
    return m;
}

TEST(WallMotion, RotationTurnsByOmegaTimesTheTimeAboutItsCentre) {
    // The wall's origin starts at (0.3, 0, 0.05), 0.2 m from the axis. At t = 1 s it has
    // turned by θ = ω (t − start) = 1 rad: c + 0.2 (cos θ, sin θ, 0) + (0, 0, 0.05).
    const WallMotion motion(at({0.3, 0.0, 0.05}), rotationAboutZ());
    const WallKinematics k = motion.at(1.0);
    const Vec3 p = k.pose.toWorld(Vec3::Zero());
    expectNear(p, Vec3(0.1 + 0.2 * std::cos(1.0), 0.2 * std::sin(1.0), 0.05), "origin");
    // The wall's own x axis has turned by θ too.
    expectNear(k.pose.rotation * Vec3::UnitX(), Vec3(std::cos(1.0), std::sin(1.0), 0.0), "x axis");
    // v = ω × (p − c) = 2 ẑ × 0.2 (cos θ, sin θ, 0) = 0.4 (−sin θ, cos θ, 0); |v| = ω r.
    const Vec3 v = k.velocityAt(p);
    expectNear(v, Vec3(-0.4 * std::sin(1.0), 0.4 * std::cos(1.0), 0.0), "velocity");
    EXPECT_NEAR(v.norm(), 2.0 * 0.2, kTol);
    // A point on the axis does not move.
    expectNear(k.velocityAt(Vec3(0.1, 0.0, 7.0)), Vec3::Zero(), "on the axis");
}

TEST(WallMotion, RotationRestsBeforeStartAndKeepsItsFinalAngleAfterStop) {
    const WallMotion motion(at({0.3, 0.0, 0.05}), rotationAboutZ());
    WallKinematics k = motion.at(0.2);
    expectNear(k.pose.toWorld(Vec3::Zero()), Vec3(0.3, 0.0, 0.05), "before start");
    expectNear(k.angularVelocity, Vec3::Zero(), "angular velocity before start");
    // At start the motion begins (angle 0, already turning) ...
    k = motion.at(0.5);
    expectNear(k.pose.toWorld(Vec3::Zero()), Vec3(0.3, 0.0, 0.05), "at start");
    expectNear(k.angularVelocity, Vec3(0.0, 0.0, 2.0), "angular velocity at start");
    // ... and from stop on it holds θ = ω (stop − start) = 2 rad, at rest.
    for (double t : {1.5, 3.0}) {
        k = motion.at(t);
        expectNear(k.pose.toWorld(Vec3::Zero()),
                   Vec3(0.1 + 0.2 * std::cos(2.0), 0.2 * std::sin(2.0), 0.05), "after stop");
        expectNear(k.angularVelocity, Vec3::Zero(), "angular velocity after stop");
        expectNear(k.velocityAt(Vec3(0.3, 0.0, 0.05)), Vec3::Zero(), "velocity after stop");
    }
}

/// Rodrigues: v rotated by θ about the unit axis a, v cos θ + (a × v) sin θ + a (a·v)(1 − cos θ).
Vec3 rodrigues(const Vec3& v, const Vec3& a, double theta) {
    return v * std::cos(theta) + a.cross(v) * std::sin(theta) +
           a * a.dot(v) * (1.0 - std::cos(theta));
}

TEST(WallMotion, RotationAboutATiltedAxisComposesWithTheInitialPose) {
    // Initial pose: 90° about x, then at (0, 0, 0.1); motion: ω = −3 rad/s about (1, 1, 1)
    // through c = (0.05, 0, 0), from t = 0. At t = 0.25 s, θ = −0.75 rad.
    PoseSpec pose = at({0.0, 0.0, 0.1});
    pose.rotationAxis = {1.0, 0.0, 0.0};
    pose.rotationAngleDeg = 90.0;
    MotionSpec m;
    m.type = MotionSpec::Type::Rotation;
    m.axis = {1.0, 1.0, 1.0};
    m.center = {0.05, 0.0, 0.0};
    m.angularVelocity = -3.0;
    const WallKinematics k = WallMotion(pose, m).at(0.25);

    const Vec3 a = Vec3(1.0, 1.0, 1.0) / std::sqrt(3.0), c(0.05, 0.0, 0.0);
    const Vec3 wallPoint(0.0, 0.02, 0.0);
    const Vec3 initial(0.0, 0.0, 0.12);  // 90° about x takes (0, 0.02, 0) to (0, 0, 0.02)
    const Vec3 want = c + rodrigues(initial - c, a, -0.75);
    expectNear(k.pose.toWorld(wallPoint), want, "point");
    expectNear(k.velocityAt(want), -3.0 * a.cross(want - c), "velocity ω × (p − c)");
}

TEST(WallMotion, RotationFromAxisAngleTakesDegreesAndAnyAxisLength) {
    const Mat3 r = rotationFromAxisAngle({0.0, 0.0, 5.0}, 90.0);
    expectNear(r * Vec3::UnitX(), Vec3::UnitY(), "x → y");
    expectNear(r * Vec3::UnitZ(), Vec3::UnitZ(), "z stays");
    const Mat3 half = rotationFromAxisAngle({1.0, 0.0, 0.0}, 180.0);
    expectNear(half * Vec3::UnitY(), -Vec3::UnitY(), "y → −y");
}

}  // namespace
}  // namespace sdfdem
