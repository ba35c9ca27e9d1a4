// What the ranks of a run send each other at every step between two rebuilds: the state of
// the particles another rank's force pass reads (its ghosts).
//
// Each rank integrates only the particles of its own blocks (rankShares). A cross pair (its
// two particles in different blocks, neighbor_list.h) is owned by the block of its lower slot,
// whose force pass computes it and sums its statistics. Where the pair's two particles are on
// different ranks, both ranks compute it: the owner for its particle i, the other rank for its
// particle j (a *mirrored* pair there), from the same values of both particles and the same
// spring, so both get the force one process computes, bit for bit, and no force travels. So a
// rank's ghosts are the other ranks' particles in a cross pair with one of its own, and their
// positions, velocities and angular velocities come from their ranks after every drift, in one
// exchange. It is split in two (startKinematics, finishKinematics) so that the force pass of
// everything that reads no ghost runs while the messages travel. Both sides derive every list
// from the same neighbour list and cut, so each message's size is known to both and no index
// travels.
//
// Example:
//   HaloExchange halo;
//   halo.build(pairs, shares, ranks.rank());     // at each cut
//   halo.startKinematics(ranks, x, v, w);        // after each drift
//   ... forces of the blocks for which waitsForGhosts(b) is false ...
//   halo.finishKinematics(ranks, x, v, w);       // the ghosts' state is in x, v, w
//   ... the cross pairs of the others, and the mirroredPairs() ...
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/engine/neighbor_list.h"
#include "solver/engine/rank_group.h"
#include "solver/engine/vec3.h"

namespace sdfdem {

/// A cross pair's force buffer entry, as its owning block computes it: the force on i (−force
/// on j) and the torques on i and j.
struct CrossForce {
    Vec3 force, torqueI, torqueJ;
};

class HaloExchange {
  public:
    /// The lists of a new cut.
    /// @param pairs   the neighbour lists of the rebuild
    /// @param shares  every rank's blocks (rankShares), the same on every rank
    /// @param me      this rank
    void build(const NeighborList& pairs, const std::vector<BlockRange>& shares, int me);

    /// Collective, first half: sends x, v and ω of this rank's particles to the ranks whose
    /// ghosts they are, and posts the receipt of its own ghosts'. x, v and ω of this rank's
    /// particles must not change until finishKinematics (they are copied now, but read as the
    /// step's), nor its ghosts' be read.
    void startKinematics(const RankGroup& ranks, const Vec3* x, const Vec3* v, const Vec3* w);
    /// Collective, second half: waits for the ghosts' x, v and ω and writes them.
    void finishKinematics(const RankGroup& ranks, Vec3* x, Vec3* v, Vec3* w);
    /// Between startKinematics and finishKinematics.
    bool inFlight() const { return inFlight_; }

    /// Whether block b (this rank's) has a cross pair with a ghost, so that its cross pairs
    /// wait for finishKinematics.
    bool waitsForGhosts(std::uint32_t b) const { return b < waits_.size() && waits_[b]; }
    /// This rank's blocks that wait for their ghosts, ascending.
    const std::vector<std::uint32_t>& blocksWaitingForGhosts() const { return waiting_; }
    /// The cross pairs another rank owns that this rank computes too, for its particle j:
    /// indices into pairs.cross, ascending.
    const std::vector<std::uint32_t>& mirroredPairs() const { return mirrored_; }

    /// Ghosts per rank for this cut, every rank's (the same on every rank).
    const std::vector<std::size_t>& ghostsPerRank() const { return ghostsPerRank_; }
    /// The bytes a step's exchange brings to each rank for this cut (its ghosts' x, v and ω),
    /// every rank's.
    const std::vector<std::size_t>& haloBytesPerRank() const { return haloBytesPerRank_; }

  private:
    struct Peer {
        int rank = 0;
        std::vector<std::uint32_t> sendSlots, receiveSlots;  ///< ascending
    };
    std::vector<Peer> peers_;
    std::vector<std::size_t> ghostsPerRank_, haloBytesPerRank_;
    std::vector<char> waits_;
    std::vector<std::uint32_t> waiting_, mirrored_;
    std::vector<PeerBytes> out_, in_;
    bool inFlight_ = false;
};

}  // namespace sdfdem
