// Prescribed rigid motion of a wall: its pose and velocity field at any time.
//
// A wall's pose maps wall-frame points to the world, x = R x_wall + t. The motion M(t) is a
// rigid map applied after the initial pose P0: pose(t) = M(t) ∘ P0, with
//   fixed       M = identity
//   velocity    M = translation by v · clamp(t − start, 0, stop − start)
//   keyframes   M = translation by the piecewise-linear offset through (t_k, d_k), held outside
//   rotation    M = rotation by ω · clamp(t − start, 0, stop − start) about axis a through c
// The velocity of the wall's material point at world position p is V + Ω × (p − c).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "solver/engine/vec3.h"
#include "solver/scenario/scenario.h"

namespace sdfdem {

using Mat3 = Eigen::Matrix3d;

struct RigidPose {
    Mat3 rotation = Mat3::Identity();
    Vec3 translation = Vec3::Zero();

    Vec3 toWorld(const Vec3& wallPoint) const { return rotation * wallPoint + translation; }
    Vec3 toWall(const Vec3& worldPoint) const {
        return rotation.transpose() * (worldPoint - translation);
    }
    bool operator==(const RigidPose& o) const {
        return rotation == o.rotation && translation == o.translation;
    }
};

/// Pose and velocity field of a wall at one instant.
struct WallKinematics {
    RigidPose pose;
    Vec3 velocity = Vec3::Zero();         ///< V, m/s
    Vec3 angularVelocity = Vec3::Zero();  ///< Ω, rad/s
    Vec3 pivot = Vec3::Zero();            ///< c, world

    Vec3 velocityAt(const Vec3& worldPoint) const {
        return velocity + angularVelocity.cross(worldPoint - pivot);
    }
};

class WallMotion {
  public:
    WallMotion() = default;
    WallMotion(const PoseSpec& initial, const MotionSpec& motion);

    WallKinematics at(double time) const;
    bool isFixed() const { return spec_.type == MotionSpec::Type::Fixed; }

  private:
    RigidPose initial_;
    MotionSpec spec_;
};

/// R from an axis (any length > 0) and an angle in degrees.
Mat3 rotationFromAxisAngle(const Vec3Spec& axis, double angleDeg);

}  // namespace sdfdem
