// Shares what each rank computed for its own blocks with every other rank, in one collective.
//
// A field is an array with a known slice per block range (a block's particles, its pairs, its
// wall contacts, its statistics). Every rank packs the slices of its own range, in the order
// the fields were added; after the collective it unpacks every other rank's slices in the same
// order, from the ranks' ranges every rank holds (rankShares), so no index travels.
//
// A per-rank field has the same number of elements for every rank, at the rank's index (what
// a rank found over its blocks as a whole).
//
// Example:
//   BlockExchange x;
//   x.add(force.data(), [&](BlockRange r) { return particleSpan(r); });
//   x.add(stats.data(), [](BlockRange r) { return Span{r.first, r.last}; });
//   x.addPerRank(found.data(), 2);   // elements [2r, 2r + 2) are rank r's
//   x.run(ranks, shares);   // every rank now holds every block's forces and statistics
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include "solver/engine/rank_group.h"

namespace sdfdem {

/// Elements [first, last) of an array.
struct Span {
    std::size_t first = 0, last = 0;
};

class BlockExchange {
  public:
    /// Adds an array whose elements are copied as bytes (numbers, Eigen vectors, plain structs).
    /// @param data   the array, as long as run() uses it
    /// @param slice  the elements that belong to a block range
    template <typename T>
    void add(T* data, std::function<Span(BlockRange)> slice) {
        fields_.push_back({reinterpret_cast<char*>(data), sizeof(T),
                           [slice = std::move(slice)](int, BlockRange r) { return slice(r); }});
    }
    /// Adds an array of `perRank` elements for each rank, rank r's at [r · perRank, …).
    template <typename T>
    void addPerRank(T* data, std::size_t perRank) {
        fields_.push_back(
            {reinterpret_cast<char*>(data), sizeof(T), [perRank](int rank, BlockRange) {
                 const std::size_t first = static_cast<std::size_t>(rank) * perRank;
                 return Span{first, first + perRank};
             }});
    }

    /// Forgets the fields (their arrays may have moved); keeps the buffers' memory for the next
    /// exchange.
    void clearFields() { fields_.clear(); }

    /// Collective: packs this rank's slices of every field, gathers all ranks', and writes the
    /// other ranks' slices into the arrays. Each rank's size follows from its ranges, so only
    /// the bytes travel; a rank whose slices have another size (the ranks' states differ: a
    /// bug, never the user's input) makes the gather fail, an internal error (exit 3).
    /// @param shares  every rank's blocks (rankShares), the same on every rank
    void run(const RankGroup& ranks, const std::vector<BlockRange>& shares);

  private:
    struct Field {
        char* data;
        std::size_t elementSize;
        std::function<Span(int, BlockRange)> slice;  ///< a rank's elements
    };
    std::vector<Field> fields_;
    std::vector<char> mine_, all_;
    std::vector<std::size_t> counts_;
};

}  // namespace sdfdem
