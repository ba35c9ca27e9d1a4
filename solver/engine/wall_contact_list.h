// Candidate particle–wall contacts: the (particle, wall) pairs that may touch before the next
// neighbour-list rebuild, grouped by particle block like the pair list (neighbor_list.h), with
// their tangential springs.
//
// A particle is a candidate for a wall when φ < r + skin at build time. Particles outside the
// grid's bounding box (by more than r + skin) are skipped without a lookup, and so are those in
// the grid's inactive exterior, where φ is the background value ≥ the band ≥ r + skin. The
// rebuild test in Simulation adds the wall's own displacement to the particles'. Each candidate
// keeps the interpolant of the voxel cell it was last looked up in (wall_shape.h's WallCell),
// and a rebuild hands it on to the same particle and wall: most are still in their cell, and
// loading one anew (64 grid values, the crease test) cost more than the rest of the build.
#pragma once

#include <cstdint>
#include <vector>

#include "solver/engine/wall.h"

namespace sdfdem {

struct WallContact {
    std::uint32_t particle;  ///< slot
    std::uint16_t wall;
    /// 1 while the particle touches the wall (the force pass keeps it current): a JKR contact
    /// holds past δ = 0 only if it formed (contact_law.h).
    std::uint8_t touching;
    Vec3 spring;  ///< tangential history ξ, m
};

/// A contact that touched at the last force pass, carried across a rebuild by its particle's id.
struct WallHistory {
    std::uint64_t id;
    std::uint32_t wall;
    Vec3 spring;
};

class WallContactList {
  public:
    /// @param kinematics  each wall's pose at build time
    /// @param history     springs to carry over, sorted by (id, wall)
    void build(const std::vector<Vec3>& positions, const std::vector<double>& radius,
               const std::vector<std::uint64_t>& ids, double skin, const std::vector<Wall>& walls,
               const std::vector<WallKinematics>& kinematics,
               const std::vector<WallHistory>& history);

    std::vector<WallHistory> history(const std::vector<std::uint64_t>& ids) const;

    // Candidates of block b (neighbor_list.h's blocks): contacts[blockStart[b] .. [b+1]).
    std::vector<WallContact> contacts;
    /// Per contact, the cell its particle was last looked up in (wall_shape.h).
    std::vector<WallCell> cells;
    std::vector<std::uint32_t> blockStart;

  private:
    /// The index of the contact of particle `id` with `wall` in the list before this build,
    /// or ~0u.
    std::uint32_t previousContact(std::uint64_t id, std::uint32_t wall) const;

    /// Per contact, its particle's id (slots change at a reordering; ids do not).
    std::vector<std::uint64_t> contactIds_;
    /// (id, wall, contact index) of the list before the build in progress, sorted.
    struct Previous {
        std::uint64_t id;
        std::uint32_t wall, index;
    };
    std::vector<Previous> previous_;
};

}  // namespace sdfdem
