// The solver's vector type: a 3-vector of doubles in metres (positions), m/s (velocities),
// newtons (forces). One declaration, so that every module means the same type.
#pragma once

#include <Eigen/Core>

namespace sdfdem {

using Vec3 = Eigen::Vector3d;

}  // namespace sdfdem
