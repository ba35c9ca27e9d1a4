#include "solver/engine/rank_group.h"

#include "core/error.h"

namespace sdfdem {

namespace {

class SingleProcess final : public RankGroup {
  public:
    int rank() const override { return 0; }
    int size() const override { return 1; }
    int ranksOnThisNode() const override { return 1; }
    void allGather(const std::vector<char>& mine, std::vector<char>& all,
                   const std::vector<std::size_t>& counts) const override {
        SDFDEM_ASSERT(counts.size() == 1 && counts[0] == mine.size(),
                      "one process gathers its own bytes");
        all = mine;
    }
    std::uint32_t bitwiseOr(std::uint32_t mine) const override { return mine; }
    void startPeerExchange(const std::vector<PeerBytes>& out,
                           std::vector<PeerBytes>& in) const override {
        SDFDEM_ASSERT(out.empty() && in.empty(), "one process has no other rank to send to");
    }
    void finishPeerExchange() const override {}
    MachineCopy oneCopyPerMachine(const std::function<MachineCopy()>& make) const override {
        return make();  // the only rank: its own copy is the machine's
    }
};

}  // namespace

const RankGroup& singleProcess() {
    static const SingleProcess group;
    return group;
}

std::vector<BlockRange> rankShares(const std::vector<std::uint64_t>& weights, int ranks) {
    return rankShares(weights, std::vector<double>(static_cast<std::size_t>(ranks), 1.0));
}

std::vector<BlockRange> rankShares(const std::vector<std::uint64_t>& weights,
                                   const std::vector<double>& speeds) {
    const std::size_t blocks = weights.size(), p = speeds.size();
    std::vector<std::uint64_t> prefix(blocks + 1, 0);  // prefix[k]: the weight of blocks < k
    for (std::size_t b = 0; b < blocks; ++b) prefix[b + 1] = prefix[b] + weights[b];
    std::vector<long double> faster(p + 1, 0.0L);  // faster[r]: the speeds of ranks < r
    for (std::size_t r = 0; r < p; ++r) faster[r + 1] = faster[r] + speeds[r];
    const long double total = static_cast<long double>(prefix[blocks]);
    std::vector<BlockRange> shares(p);
    std::size_t cut = 0;
    for (std::size_t r = 0; r < p; ++r) {
        shares[r].first = static_cast<std::uint32_t>(cut);
        if (r + 1 == p) {
            cut = blocks;
        } else if (total == 0.0L) {
            cut = (r + 1) * blocks / p;  // no weights: equal block counts
        } else {
            // The boundary whose running sum is nearest to W (s_0 + … + s_r) / Σ s, not
            // before the last.
            const long double target = total * faster[r + 1] / faster[p];
            while (cut < blocks && static_cast<long double>(prefix[cut + 1]) <= target) ++cut;
            if (cut < blocks && static_cast<long double>(prefix[cut + 1]) - target <
                                    target - static_cast<long double>(prefix[cut]))
                ++cut;
        }
        shares[r].last = static_cast<std::uint32_t>(cut);
    }
    return shares;
}

}  // namespace sdfdem
