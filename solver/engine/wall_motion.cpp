#include "solver/engine/wall_motion.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace sdfdem {

namespace {

Vec3 toVec(const Vec3Spec& v) {
    return Vec3(v[0], v[1], v[2]);
}

/// Time spent moving by `time` in a window [start, stop].
double activeDuration(double time, double start, double stop) {
    return std::clamp(time, start, stop) - start;
}

bool inWindow(double time, double start, double stop) {
    return time >= start && time < stop;
}

}  // namespace

Mat3 rotationFromAxisAngle(const Vec3Spec& axis, double angleDeg) {
    const Vec3 a = toVec(axis);
    SDFDEM_ASSERT(a.norm() > 0.0, "rotation axes are checked non-zero by the scenario parser");
    return Eigen::AngleAxisd(angleDeg * M_PI / 180.0, a.normalized()).toRotationMatrix();
}

WallMotion::WallMotion(const PoseSpec& initial, const MotionSpec& motion) : spec_(motion) {
    initial_.rotation = rotationFromAxisAngle(initial.rotationAxis, initial.rotationAngleDeg);
    initial_.translation = toVec(initial.position);
}

WallKinematics WallMotion::at(double time) const {
    WallKinematics k;
    k.pose = initial_;
    switch (spec_.type) {
        case MotionSpec::Type::Fixed:
            break;
        case MotionSpec::Type::Velocity: {
            const Vec3 v = toVec(spec_.velocity);
            k.pose.translation += v * activeDuration(time, spec_.start, spec_.stop);
            if (inWindow(time, spec_.start, spec_.stop)) k.velocity = v;
            break;
        }
        case MotionSpec::Type::Keyframes: {
            const auto& t = spec_.times;
            const auto& d = spec_.positions;
            SDFDEM_ASSERT(t.size() >= 2 && t.size() == d.size(), "keyframes are checked on load");
            Vec3 offset;
            if (time <= t.front()) {
                offset = toVec(d.front());
            } else if (time >= t.back()) {
                offset = toVec(d.back());
            } else {
                const std::size_t k1 = std::upper_bound(t.begin(), t.end(), time) - t.begin();
                const std::size_t k0 = k1 - 1;
                const double w = (time - t[k0]) / (t[k1] - t[k0]);
                offset = (1.0 - w) * toVec(d[k0]) + w * toVec(d[k1]);
                k.velocity = (toVec(d[k1]) - toVec(d[k0])) / (t[k1] - t[k0]);
            }
            k.pose.translation += offset;
            break;
        }
        case MotionSpec::Type::Rotation: {
            const Vec3 axis = toVec(spec_.axis).normalized();
            const Vec3 c = toVec(spec_.center);
            const double angle =
                spec_.angularVelocity * activeDuration(time, spec_.start, spec_.stop);
            const Mat3 r = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
            // x → c + R (x − c) applied after the initial pose.
            k.pose.rotation = r * initial_.rotation;
            k.pose.translation = c + r * (initial_.translation - c);
            k.pivot = c;
            if (inWindow(time, spec_.start, spec_.stop))
                k.angularVelocity = spec_.angularVelocity * axis;
            break;
        }
    }
    return k;
}

}  // namespace sdfdem
