#include "solver/engine/halo_exchange.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"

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
    waits_.assign(pairs.blockCount(), 0);
    waiting_.clear();
    mirrored_.clear();
    const std::uint32_t self = static_cast<std::uint32_t>(me);
    for (std::uint32_t p = 0; p < pairs.cross.size(); ++p) {
        const std::uint32_t i = pairs.cross[p].i, j = pairs.cross[p].j;
        // The pair's owner is the rank of i's block (its lower slot); the other rank computes
        // it too. Each reads the other's particle: a ghost.
        const std::uint32_t owner = rankOfBlock[i / kBlockSize];
        const std::uint32_t other = rankOfBlock[j / kBlockSize];
        if (owner == other) continue;
        ghosts[owner].push_back(j);
        ghosts[other].push_back(i);
        if (owner == self) {
            Peer& q = peer(other);
            q.receiveSlots.push_back(j);
            q.sendSlots.push_back(i);
            waits_[i / kBlockSize] = 1;
        } else if (other == self) {
            Peer& q = peer(owner);
            q.receiveSlots.push_back(i);
            q.sendSlots.push_back(j);
            mirrored_.push_back(p);
        }
    }
    for (std::uint32_t b = 0; b < waits_.size(); ++b)
        if (waits_[b]) waiting_.push_back(b);
    ghostsPerRank_.assign(ranks, 0);
    haloBytesPerRank_.assign(ranks, 0);
    for (std::size_t r = 0; r < ranks; ++r) {
        sortUnique(ghosts[r]);
        ghostsPerRank_[r] = ghosts[r].size();
        haloBytesPerRank_[r] = ghosts[r].size() * sizeof(Kinematics);
    }
    // Peers in rank order: the messages are posted in the same order on every run. The
    // messages' memory is kept until the next cut.
    std::sort(peers_.begin(), peers_.end(),
              [](const Peer& a, const Peer& b) { return a.rank < b.rank; });
    out_.clear();
    in_.clear();
    for (Peer& q : peers_) {
        sortUnique(q.sendSlots);
        sortUnique(q.receiveSlots);
        out_.push_back({q.rank, std::vector<char>(q.sendSlots.size() * sizeof(Kinematics))});
        in_.push_back({q.rank, std::vector<char>(q.receiveSlots.size() * sizeof(Kinematics))});
    }
}

void HaloExchange::startKinematics(const RankGroup& ranks, const Vec3* x, const Vec3* v,
                                   const Vec3* w) {
    SDFDEM_ASSERT(!inFlight_, "one halo exchange at a time");
    for (std::size_t q = 0; q < peers_.size(); ++q) {
        char* to = out_[q].bytes.data();
        for (const std::uint32_t k : peers_[q].sendSlots) {
            const Kinematics item{x[k], v[k], w[k]};
            std::memcpy(to, &item, sizeof item);
            to += sizeof item;
        }
    }
    ranks.startPeerExchange(out_, in_);
    inFlight_ = true;
}

void HaloExchange::finishKinematics(const RankGroup& ranks, Vec3* x, Vec3* v, Vec3* w) {
    SDFDEM_ASSERT(inFlight_, "finishKinematics after startKinematics");
    ranks.finishPeerExchange();
    inFlight_ = false;
    for (std::size_t q = 0; q < peers_.size(); ++q) {
        const char* from = in_[q].bytes.data();
        for (const std::uint32_t k : peers_[q].receiveSlots) {
            Kinematics item;
            std::memcpy(static_cast<void*>(&item), from, sizeof item);  // Eigen copies as bytes
            from += sizeof item;
            x[k] = item.x;
            v[k] = item.v;
            w[k] = item.w;
        }
    }
}

}  // namespace sdfdem
