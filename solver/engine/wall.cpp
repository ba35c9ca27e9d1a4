#include "solver/engine/wall.h"

#include <algorithm>
#include <limits>

namespace sdfdem {

double Wall::displacementBetween(const WallKinematics& a, const WallKinematics& b) const {
    if (a.pose == b.pose) return 0.0;
    if (shape.isPlane()) return std::numeric_limits<double>::infinity();
    // A rigid motion's displacement is affine in the point, so its largest norm over a box is
    // at one of the corners (the norm of an affine map is convex).
    double d = 0.0;
    const Vec3& lo = shape.boundsMin();
    const Vec3& hi = shape.boundsMax();
    for (int c = 0; c < 8; ++c) {
        const Vec3 p((c & 1) ? hi.x() : lo.x(), (c & 2) ? hi.y() : lo.y(),
                     (c & 4) ? hi.z() : lo.z());
        d = std::max(d, (a.pose.toWorld(p) - b.pose.toWorld(p)).norm());
    }
    return d;
}

}  // namespace sdfdem
