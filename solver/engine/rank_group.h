// The processes one run is shared between (MPI ranks), as the engine sees them: which blocks
// of particles are a rank's, and the collective operations a step needs. The engine knows
// no MPI: a run without it uses singleProcess(), a run under mpirun an MPI group
// (solver/parallel/mpi_rank_group.h).
//
// How a run is shared: every rank holds the whole state and makes the same rebuilds, insertions
// and cuts; between two rebuilds each rank advances only its own contiguous range of blocks
// (the ranges are cut anew at every rebuild, by the blocks' contact counts and the ranks'
// measured speeds, and between rebuilds when the ranks' busy times drift apart:
// rank_balance.h). Its force pass reads its ghosts, the other ranks' particles in a cross pair
// with its own, which their ranks send it after every drift (halo_exchange.h, point to point
// between the ranks whose blocks touch, while it computes what needs no ghost); a pair across
// two ranks is computed by both, each for its own particle. Only the blocks' statistics go to
// every rank. The whole state is gathered (block_exchange.h) at a rebuild, at such a cut and
// whenever something looks at all of it (an output, a die-fill check): Simulation::shareState.
// A block computes exactly what it computes in one process, so the result is bit-identical for
// any number of ranks and threads. Every rank holds every particle; the wall grids, the largest
// part of a die fill's memory, are held once per machine (oneCopyPerMachine).
//
// Example:
//   const RankGroup& ranks = singleProcess();
//   BlockRange mine = rankShares(blockWeights, ranks.size())[ranks.rank()];
//   for (std::uint32_t b = mine.first; b < mine.last; ++b) blockForces(b);
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

namespace sdfdem {

/// Bytes that the ranks of one machine read from one copy in its memory (a wall's NanoVDB
/// grid), with a few facts about them that each rank keeps a copy of.
struct MachineCopy {
    std::vector<char> facts;           ///< small; every rank gets its own copy
    const void* data = nullptr;        ///< the bulk: one copy per machine, read-only
    std::size_t size = 0;              ///< bytes at `data`
    std::shared_ptr<const void> keep;  ///< holds `data` alive while any copy of this exists
};

/// Bytes to or from one other rank (RankGroup::exchangeWithPeers).
struct PeerBytes {
    int rank = 0;
    std::vector<char> bytes;
};

/// What one rank's step collectives (allGather, bitwiseOr, the peer exchanges) have done since
/// the group began.
struct RankTraffic {
    std::uint64_t collectives = 0;    ///< calls
    std::uint64_t bytesSent = 0;      ///< this rank's own bytes, counted once per call
    std::uint64_t bytesReceived = 0;  ///< the other ranks' bytes it received
    /// Of bytesReceived, those of the peer exchanges (the halo, point to point).
    std::uint64_t peerBytesReceived = 0;
    /// Seconds inside them: moving the bytes, and waiting for the slowest rank to arrive (of a
    /// peer exchange, the time in its two halves, not the computing between).
    double seconds = 0.0;
};

class RankGroup {
  public:
    virtual ~RankGroup() = default;
    /// This process's rank, 0 … size() − 1; rank 0 writes the run's files.
    virtual int rank() const = 0;
    virtual int size() const = 0;
    /// The ranks on this machine (this one included): they share its memory, and each holds
    /// the whole run.
    virtual int ranksOnThisNode() const = 0;
    /// Collective: every rank passes its bytes; every rank gets all of them, rank 0's first.
    /// Every rank knows how many bytes each sends (they derive it from the same state), so
    /// only the bytes travel: one MPI_Allgatherv.
    /// @param mine    this rank's bytes: counts[rank()] of them
    /// @param all     resized to the total and filled (kept between calls: its memory is reused)
    /// @param counts  the number of bytes from each rank, the same on every rank
    /// @throws std::logic_error when mine is not counts[rank()] bytes long (an internal error)
    virtual void allGather(const std::vector<char>& mine, std::vector<char>& all,
                           const std::vector<std::size_t>& counts) const = 0;
    /// Collective: the bitwise "or" of every rank's `mine`, on every rank (several yes/no
    /// questions a step must agree on, in one collective).
    virtual std::uint32_t bitwiseOr(std::uint32_t mine) const = 0;
    /// Collective: true on every rank when `mine` is true on any of them.
    bool anyOf(bool mine) const { return bitwiseOr(mine ? 1u : 0u) != 0; }
    /// Collective among the ranks that send each other bytes, in two halves so that the caller
    /// can compute while the bytes travel: startPeerExchange posts the messages and returns at
    /// once; finishPeerExchange waits until each message of `out` has gone to its rank and each
    /// message of `in` is filled from its rank. Between the two, neither `out` nor `in` may be
    /// touched, and no other peer exchange started. Both sides know every size in advance (they
    /// derive them from the same lists), so only the bytes travel; a rank that has no message
    /// to or from another does not wait for it. In one process both are empty.
    /// @param out  this rank's messages, at most one per other rank
    /// @param in   the messages it expects, each `bytes` already of the size its sender sends
    virtual void startPeerExchange(const std::vector<PeerBytes>& out,
                                   std::vector<PeerBytes>& in) const = 0;
    virtual void finishPeerExchange() const = 0;
    /// Both halves at once.
    void exchangeWithPeers(const std::vector<PeerBytes>& out, std::vector<PeerBytes>& in) const {
        startPeerExchange(out, in);
        finishPeerExchange();
    }
    /// Collective among the ranks of this machine: its first rank calls `make`; the bytes it
    /// returns are copied once into memory that every rank of the machine maps, and make's
    /// own copy is released. Every rank gets the same facts and bytes, 64-byte aligned or
    /// better. When `make` throws, every rank of the machine throws an error of the same
    /// class (core/error.h) with the same message and hint.
    ///
    /// Example:
    ///     MachineCopy grid = ranks.oneCopyPerMachine([&] { return packWallGrid(load()); });
    virtual MachineCopy oneCopyPerMachine(const std::function<MachineCopy()>& make) const = 0;
    /// This rank's traffic so far; none in one process.
    virtual RankTraffic traffic() const { return {}; }
};

/// The group of one process alone: rank 0 of 1, whose collectives return its own data.
const RankGroup& singleProcess();

/// Blocks [first, last).
struct BlockRange {
    std::uint32_t first = 0, last = 0;
};

/// The blocks of each of `ranks` ranks: contiguous ranges in rank order that cover every
/// block, cut where the running sum of `weights` comes nearest to r W / P (W their total), so
/// that the ranks' sums differ from W / P by at most a block's weight. Contiguous ranges of the
/// k-d tree order (spatial_order.h) are compact regions, as the threads' shares are.
///
/// @param weights  one per block: what its force pass costs, in any unit (Simulation uses its
///                 particles, pair candidates and wall contact candidates)
/// @param ranks    ≥ 1
/// @return shares  shares[r] is rank r's range; empty ranges where there are fewer blocks
///
/// Example:
///     rankShares({1, 1, 1, 1, 1, 1, 1}, 3)   // [0, 2), [2, 5), [5, 7)
std::vector<BlockRange> rankShares(const std::vector<std::uint64_t>& weights, int ranks);

/// The blocks of ranks that work at different speeds: as above, but rank r's share of the
/// weight is s_r / Σ s (cut where the running sum comes nearest to W (s_0 + … + s_r) / Σ s), so
/// that the ranks' busy times W_r / s_r are even (rank_balance.h). Equal speeds cut as above.
///
/// @param speeds  one per rank, > 0, in any unit
///
/// Example:
///     rankShares({1, 1, 1, 1, 1, 1, 1, 1}, {1.0, 3.0})   // [0, 2), [2, 8)
std::vector<BlockRange> rankShares(const std::vector<std::uint64_t>& weights,
                                   const std::vector<double>& speeds);

}  // namespace sdfdem
