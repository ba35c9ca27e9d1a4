#include "solver/engine/wall.h"

#include <algorithm>

namespace sdfdem {

double Wall::displacementBetween(const WallKinematics& a, const WallKinematics& b) const {
    if (a.pose == b.pose) return 0.0;
    // A moving plane keeps every particle in its contact list (WallContactList::build), so no
    // motion of it can bring a contact the lists lack: it never asks for a rebuild.
    if (shape.isPlane()) return 0.0;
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
