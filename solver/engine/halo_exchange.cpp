#include "solver/engine/halo_exchange.h"

#include <algorithm>
#include <cstring>

namespace sdfdem {

namespace {

void sortUnique(std::vector<std::uint32_t>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
}

/// A ghost's x, v and ω, as they travel.
struct Kinematics {
    Vec3 x, v, w;
};

/// A cross pair's entry and touching flag, as they travel.
struct CrossEntry {
    CrossForce force;
    std::uint8_t touching;
};

}  // namespace

void HaloExchange::build(const NeighborList& pairs, const std::vector<BlockRange>& shares, int me) {
    const std::size_t ranks = shares.size();
    std::vector<std::uint32_t> rankOfBlock(pairs.blockCount(), 0);
    for (std::size_t r = 0; r < ranks; ++r)
        for (std::uint32_t b = shares[r].first; b < shares[r].last; ++b)
            rankOfBlock[b] = static_cast<std::uint32_t>(r);
    std::vector<int> peerOf(ranks, -1);
    peers_.clear();
    const auto peer = [&](std::uint32_t r) -> Peer& {
        if (peerOf[r] < 0) {
            peerOf[r] = static_cast<int>(peers_.size());
            peers_.emplace_back();
            peers_.back().rank = static_cast<int>(r);
        }
        return peers_[static_cast<std::size_t>(peerOf[r])];
    };
    std::vector<std::vector<std::uint32_t>> ghosts(ranks);
    std::vector<std::size_t> entries(ranks, 0);
    const std::uint32_t self = static_cast<std::uint32_t>(me);
    for (std::uint32_t p = 0; p < pairs.cross.size(); ++p) {
        const std::uint32_t i = pairs.cross[p].i, j = pairs.cross[p].j;
        // The pair's owner is the rank of i's block (its lower slot); j is its ghost there.
        const std::uint32_t owner = rankOfBlock[i / kBlockSize];
        const std::uint32_t other = rankOfBlock[j / kBlockSize];
        if (owner == other) continue;
        ghosts[owner].push_back(j);
        ++entries[other];
        if (owner == self) {
            Peer& q = peer(other);
            q.receiveSlots.push_back(j);
            q.sendPairs.push_back(p);
        } else if (other == self) {
            Peer& q = peer(owner);
            q.sendSlots.push_back(j);
            q.receivePairs.push_back(p);
        }
    }
    ghostsPerRank_.assign(ranks, 0);
    haloBytesPerRank_.assign(ranks, 0);
    for (std::size_t r = 0; r < ranks; ++r) {
        sortUnique(ghosts[r]);
        ghostsPerRank_[r] = ghosts[r].size();
        haloBytesPerRank_[r] =
            ghosts[r].size() * sizeof(Kinematics) + entries[r] * sizeof(CrossEntry);
    }
    for (Peer& q : peers_) {
        sortUnique(q.sendSlots);
        sortUnique(q.receiveSlots);
    }
    // Peers in rank order: the messages are posted in the same order on every run.
    std::sort(peers_.begin(), peers_.end(),
              [](const Peer& a, const Peer& b) { return a.rank < b.rank; });
}

void HaloExchange::prepare(std::size_t bytesPerItem, bool pairs) {
    // The messages' memory is kept from step to step: resize() of the same size is free.
    std::size_t outs = 0, ins = 0;
    const auto message = [](std::vector<PeerBytes>& list, std::size_t& count, int rank,
                            std::size_t bytes) {
        if (count == list.size()) list.emplace_back();
        list[count].rank = rank;
        list[count++].bytes.resize(bytes);
    };
    for (const Peer& q : peers_) {
        const std::size_t send = (pairs ? q.sendPairs : q.sendSlots).size();
        const std::size_t receive = (pairs ? q.receivePairs : q.receiveSlots).size();
        if (send > 0) message(out_, outs, q.rank, send * bytesPerItem);
        if (receive > 0) message(in_, ins, q.rank, receive * bytesPerItem);
    }
    out_.resize(outs);
    in_.resize(ins);
}

template <typename Item, typename Pack, typename Unpack>
void HaloExchange::exchange(const RankGroup& ranks, bool pairs, const Pack& pack,
                            const Unpack& unpack) {
    prepare(sizeof(Item), pairs);
    std::size_t o = 0;
    for (const Peer& q : peers_) {
        const std::vector<std::uint32_t>& send = pairs ? q.sendPairs : q.sendSlots;
        if (send.empty()) continue;
        char* to = out_[o++].bytes.data();
        for (const std::uint32_t k : send) {
            const Item item = pack(k);
            std::memcpy(to, &item, sizeof item);
            to += sizeof item;
        }
    }
    ranks.exchangeWithPeers(out_, in_);
    std::size_t i = 0;
    for (const Peer& q : peers_) {
        const std::vector<std::uint32_t>& receive = pairs ? q.receivePairs : q.receiveSlots;
        if (receive.empty()) continue;
        const char* from = in_[i++].bytes.data();
        for (const std::uint32_t k : receive) {
            Item item;
            std::memcpy(static_cast<void*>(&item), from, sizeof item);  // Eigen copies as bytes
            from += sizeof item;
            unpack(k, item);
        }
    }
}

void HaloExchange::shareKinematics(const RankGroup& ranks, Vec3* x, Vec3* v, Vec3* w) {
    exchange<Kinematics>(
        ranks, false,
        [&](std::uint32_t k) {
            return Kinematics{x[k], v[k], w[k]};
        },
        [&](std::uint32_t k, const Kinematics& s) {
            x[k] = s.x;
            v[k] = s.v;
            w[k] = s.w;
        });
}

void HaloExchange::shareCrossForces(const RankGroup& ranks, CrossForce* entries,
                                    std::uint8_t* touching) {
    exchange<CrossEntry>(
        ranks, true,
        [&](std::uint32_t p) {
            return CrossEntry{entries[p], touching[p]};
        },
        [&](std::uint32_t p, const CrossEntry& e) {
            entries[p] = e.force;
            touching[p] = e.touching;
        });
}

}  // namespace sdfdem
