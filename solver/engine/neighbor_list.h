// Verlet neighbour list with a skin, built from a cell list, organised for deterministic
// parallel force accumulation.
//
// Particles are grouped into fixed blocks of consecutive slots (kBlockSize, independent of the
// thread count). A pair whose two particles lie in one block is "within" that block: the
// block's task applies its force to both particles directly. A pair spanning two blocks is
// "cross": its force is computed into a buffer (by the block of its lower slot) and applied
// afterwards by each block in ascending pair order. Every particle therefore sums its forces in
// one fixed order — within pairs, wall contacts, cross pairs, each ascending — whatever the
// number of threads, with no atomics. The particles are kept in k-d tree order
// (spatial_order.h), so blocks are compact in space and few pairs are cross.
//
// The list holds every pair closer than r_i + r_j + skin at build time; it stays valid until
// some particle has moved more than skin/2 (two approaching particles close at most 2 × that).
// Tangential springs live in the list and are carried over to the next list by particle ids.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "solver/engine/vec3.h"

namespace sdfdem {

constexpr std::uint32_t kBlockSize = 512;

/// A candidate pair: two slots, i < j. Its spring and contact flag live in parallel arrays,
/// so the distance test of the many pairs that do not touch reads 8 bytes, not 32.
struct PairContact {
    std::uint32_t i, j;
};

/// A contact keyed by the ids of its two particles (idLow < idHigh), for carrying history
/// across list rebuilds and checkpoints: the pair touched at the last force pass, and its
/// tangential spring is `spring`, as seen from particle idLow.
struct PairHistory {
    std::uint64_t idLow, idHigh;
    Vec3 spring;
};

class NeighborList {
  public:
    /// Builds the list for `positions` (slots as in the particle arrays).
    /// @param radius  per slot
    /// @param ids     per slot, to look up carried-over history
    /// @param skin    m
    /// @param history contacts to carry over, sorted by (idLow, idHigh): each pair found in it
    ///                starts touching, with its spring
    void build(const std::vector<Vec3>& positions, const std::vector<double>& radius,
               const std::vector<std::uint64_t>& ids, double skin,
               const std::vector<PairHistory>& history);

    /// The contacts of the current list that touched at the last force pass, sorted by ids.
    std::vector<PairHistory> history(const std::vector<std::uint64_t>& ids) const;

    std::uint32_t blockCount() const { return blocks_; }
    // Within pairs of block b: within[withinStart[b] .. withinStart[b+1]).
    std::vector<PairContact> within;
    std::vector<Vec3> withinSpring;            ///< tangential history ξ per within pair, m
    std::vector<std::uint8_t> withinTouching;  ///< 1 while the pair is in contact
    std::vector<std::uint32_t> withinStart;
    // Cross pairs whose lower slot is in block b: cross[crossStart[b] .. crossStart[b+1]).
    std::vector<PairContact> cross;
    std::vector<Vec3> crossSpring;
    std::vector<std::uint8_t> crossTouching;
    std::vector<std::uint32_t> crossStart;
    // Cross pairs touching block b, ascending: incidence[incidenceStart[b] .. [b+1]),
    // each entry 2·crossIndex + (0 if the block holds i, 1 if it holds j).
    std::vector<std::uint32_t> incidence;
    std::vector<std::uint32_t> incidenceStart;

  private:
    std::uint32_t blocks_ = 0;
};

/// Finds carried springs by the pair's ids. Ids are dense (0, 1, … in insertion order), so the
/// index holds, per lower id, where its springs start in the sorted history: a lookup scans
/// the few springs of one particle instead of a binary search through all of them (which
/// missed the cache at every step, for every pair of a rebuild).
class PairHistoryIndex {
  public:
    /// @param history sorted by (idLow, idHigh); must outlive the index
    explicit PairHistoryIndex(const std::vector<PairHistory>& history);
    /// The spring of the pair (a, b) as seen from the lower id, or null.
    const Vec3* find(std::uint64_t a, std::uint64_t b) const;

  private:
    const std::vector<PairHistory>& history_;
    std::vector<std::uint32_t> first_;  ///< springs of id k: history_[first_[k] .. first_[k+1])
};

}  // namespace sdfdem
