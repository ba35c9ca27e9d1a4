#include "solver/engine/block_exchange.h"

#include <cstring>

namespace sdfdem {

void BlockExchange::run(const RankGroup& ranks, const std::vector<BlockRange>& shares) {
    const int me = ranks.rank(), size = ranks.size();
    if (size == 1) return;
    // Every rank's bytes follow from its ranges, which every rank holds.
    counts_.assign(static_cast<std::size_t>(size), 0);
    for (int r = 0; r < size; ++r)
        for (const Field& f : fields_) {
            const Span s = f.slice(r, shares[static_cast<std::size_t>(r)]);
            counts_[static_cast<std::size_t>(r)] += (s.last - s.first) * f.elementSize;
        }
    const BlockRange own = shares[static_cast<std::size_t>(me)];
    mine_.clear();
    for (const Field& f : fields_) {
        const Span s = f.slice(me, own);
        mine_.insert(mine_.end(), f.data + s.first * f.elementSize,
                     f.data + s.last * f.elementSize);
    }
    ranks.allGather(mine_, all_, counts_);
    std::size_t at = 0;
    for (int r = 0; r < size; ++r) {
        if (r == me) {
            at += counts_[static_cast<std::size_t>(r)];
            continue;
        }
        const BlockRange theirs = shares[static_cast<std::size_t>(r)];
        for (const Field& f : fields_) {
            const Span s = f.slice(r, theirs);
            const std::size_t bytes = (s.last - s.first) * f.elementSize;
            if (bytes > 0) std::memcpy(f.data + s.first * f.elementSize, all_.data() + at, bytes);
            at += bytes;
        }
    }
}

}  // namespace sdfdem
