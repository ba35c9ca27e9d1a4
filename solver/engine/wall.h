// A wall of the run: its shape in its own frame, its prescribed motion, its material.
#pragma once

#include <string>
#include <vector>

#include "solver/engine/contact_law.h"

#include "solver/engine/wall_motion.h"
#include "solver/engine/wall_shape.h"

namespace sdfdem {

struct Wall {
    std::string name;
    WallShape shape;
    WallMotion motion;
    std::uint32_t material = 0;
    /// The law of a particle of material m against this wall, laws[m]: the contact table's
    /// (m, material) with the wall's own limit_force applied.
    std::vector<PairLaw> laws;
    /// The largest distance any point of the wall's bounding box moves between two poses, for
    /// the neighbour-list rebuild test (0 for a plane, whose contact list holds every particle
    /// while it moves).
    double displacementBetween(const WallKinematics& a, const WallKinematics& b) const;
};

}  // namespace sdfdem
