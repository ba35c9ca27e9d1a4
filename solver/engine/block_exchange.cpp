#include "solver/engine/block_exchange.h"

#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace sdfdem {

void BlockExchange::run(const RankGroup& ranks, const std::vector<BlockRange>& shares) {
    const int me = ranks.rank(), size = ranks.size();
    if (size == 1) return;
    const BlockRange own = shares[static_cast<std::size_t>(me)];
    mine_.clear();
    for (const Field& f : fields_) {
        const Span s = f.slice(own);
        mine_.insert(mine_.end(), f.data + s.first * f.elementSize,
                     f.data + s.last * f.elementSize);
    }
    std::vector<std::size_t> counts;
    ranks.allGather(mine_, all_, counts);
    const std::vector<char>& all = all_;
    std::size_t at = 0;
    for (int r = 0; r < size; ++r) {
        const BlockRange theirs = shares[static_cast<std::size_t>(r)];
        std::size_t expected = 0;
        for (const Field& f : fields_) {
            const Span s = f.slice(theirs);
            expected += (s.last - s.first) * f.elementSize;
        }
        if (expected != counts[static_cast<std::size_t>(r)])
            throw std::logic_error(fmt::format(
                "rank {} sent {} bytes for blocks [{}, {}), {} expected: "
                "the ranks' states differ",
                r, counts[static_cast<std::size_t>(r)], theirs.first, theirs.last, expected));
        if (r == me) {
            at += expected;
            continue;
        }
        for (const Field& f : fields_) {
            const Span s = f.slice(theirs);
            const std::size_t bytes = (s.last - s.first) * f.elementSize;
            if (bytes > 0) std::memcpy(f.data + s.first * f.elementSize, all.data() + at, bytes);
            at += bytes;
        }
    }
}

}  // namespace sdfdem
