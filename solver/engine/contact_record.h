// The touching contacts of one force evaluation, one entry per contact, as the force pass
// computed them: what [output] contacts = true writes into every snapshot (docs/output.md).
//
// Example:
//   if (const std::optional<ContactList> c = sim.contacts())
//       for (const PairContactRecord& p : c->pairs) chain.push_back(p.force.dot(p.normal));
#pragma once

#include <cstdint>
#include <vector>

#include "solver/engine/vec3.h"

namespace sdfdem {

/// A touching pair of particles (a JKR contact past δ = 0 included).
struct PairContactRecord {
    std::uint32_t i, j;  ///< slots: the rows of the particle arrays of the same snapshot
    Vec3 force;          ///< N, on i by j (j gets −force)
    Vec3 normal;         ///< unit, from j to i
    double overlap;      ///< m: r_i + r_j − |x_i − x_j|, negative past δ = 0
};

/// A touching contact of a particle and a wall.
struct WallContactRecord {
    std::uint32_t particle;  ///< slot
    std::uint32_t wall;      ///< index in [[wall]] order
    Vec3 force;              ///< N, on the particle (the wall gets −force)
    Vec3 point;              ///< the contact point, m: x − (r − δ/2) n
    Vec3 normal;             ///< unit, out of the wall towards the particle
    double overlap;          ///< m: r − φ
};

struct ContactList {
    std::vector<PairContactRecord> pairs;
    std::vector<WallContactRecord> walls;
};

}  // namespace sdfdem
