// What the ranks of a run send each other at every step between two rebuilds: the state of
// the particles another rank's force pass reads (its ghosts), and the forces of the pairs one
// rank computes for another's particles.
//
// Each rank integrates only the particles of its own blocks (rankShares). Its force pass reads,
// besides them, the particles at the far end of the cross pairs its blocks own (a cross pair
// is owned by the block of its lower slot, neighbor_list.h): those of other ranks are its
// ghosts, and their positions, velocities and angular velocities come from their ranks after
// every drift. The pair's force goes the other way: its entry (force and both torques, and
// whether it touches) goes to the rank of the pair's other particle, which adds it to that
// particle in ascending pair order as in one process. Both sides derive every list from the
// same neighbour list and cut, so each message's size is known to both and no index travels.
//
// Example:
//   HaloExchange halo;
//   halo.build(pairs, shares, ranks.rank());                  // at each rebuild
//   halo.shareKinematics(ranks, x, v, w);                     // after each drift
//   halo.shareCrossForces(ranks, crossForces, crossTouching); // after each force pass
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

    /// Collective: writes the other ranks' current x, v and ω into this rank's ghosts, and
    /// sends its own particles' to the ranks whose ghosts they are.
    void shareKinematics(const RankGroup& ranks, Vec3* x, Vec3* v, Vec3* w);

    /// Collective: writes the entries and touching flags of the cross pairs that other ranks
    /// own and that reach this rank's particles, and sends this rank's to theirs.
    void shareCrossForces(const RankGroup& ranks, CrossForce* entries, std::uint8_t* touching);

    /// Ghosts per rank for this cut, every rank's (the same on every rank).
    const std::vector<std::size_t>& ghostsPerRank() const { return ghostsPerRank_; }
    /// The bytes a step's two exchanges bring to each rank for this cut (its ghosts' x, v, ω
    /// and the entries of the pairs other ranks compute for its particles), every rank's.
    const std::vector<std::size_t>& haloBytesPerRank() const { return haloBytesPerRank_; }

  private:
    struct Peer {
        int rank = 0;
        std::vector<std::uint32_t> sendSlots, receiveSlots;  ///< ascending
        std::vector<std::uint32_t> sendPairs, receivePairs;  ///< cross pair indices, ascending
    };
    std::vector<Peer> peers_;
    std::vector<std::size_t> ghostsPerRank_, haloBytesPerRank_;
    std::vector<PeerBytes> out_, in_;
    /// Sizes out_ and in_ for messages of `bytesPerItem` per slot (pairs = false) or per pair.
    void prepare(std::size_t bytesPerItem, bool pairs);
    /// Sends pack(k) for each slot (or pair) k another rank reads, and gives unpack(k, item)
    /// each one this rank receives.
    template <typename Item, typename Pack, typename Unpack>
    void exchange(const RankGroup& ranks, bool pairs, const Pack& pack, const Unpack& unpack);
};

}  // namespace sdfdem
