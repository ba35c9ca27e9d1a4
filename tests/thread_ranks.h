// Ranks played by threads of one process, for tests of what the ranks of a run share
// (rank_group.h) without mpirun: every collective waits until every rank has called it.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "solver/engine/rank_group.h"

namespace sdfdem {

class ThreadRanks {
  public:
    explicit ThreadRanks(int size)
        : parts_(static_cast<std::size_t>(size)),
          mail_(static_cast<std::size_t>(size) * static_cast<std::size_t>(size)),
          bits_(static_cast<std::size_t>(size)) {}

    /// Returns once every rank has called it (as often as the others).
    void arriveAndWait() {
        std::unique_lock<std::mutex> lock(mutex_);
        const std::uint64_t generation = generation_;
        if (++arrived_ == parts_.size()) {
            arrived_ = 0;
            ++generation_;
            wake_.notify_all();
            return;
        }
        wake_.wait(lock, [&] { return generation_ != generation; });
    }

    class Rank final : public RankGroup {
      public:
        Rank(ThreadRanks& all, int rank) : all_(all), rank_(rank) {}
        int rank() const override { return rank_; }
        int size() const override { return static_cast<int>(all_.parts_.size()); }
        int ranksOnThisNode() const override { return size(); }
        /// A rank whose bytes are not the count the others expect throws std::logic_error.
        void allGather(const std::vector<char>& mine, std::vector<char>& out,
                       const std::vector<std::size_t>& counts) const override {
            all_.parts_[me()] = mine;
            all_.arriveAndWait();
            out.clear();
            std::string error;
            for (std::size_t r = 0; r < all_.parts_.size(); ++r) {
                const std::vector<char>& p = all_.parts_[r];
                if (r >= counts.size() || p.size() != counts[r])
                    error = "rank " + std::to_string(r) + " sent " + std::to_string(p.size()) +
                            " bytes to an allGather that expected another count";
                out.insert(out.end(), p.begin(), p.end());
            }
            all_.arriveAndWait();  // nobody overwrites a part another still reads
            if (!error.empty()) throw std::logic_error(error);
        }
        std::uint32_t bitwiseOr(std::uint32_t mine) const override {
            all_.bits_[me()] = mine;
            all_.arriveAndWait();
            std::uint32_t out = 0;
            for (const std::uint32_t b : all_.bits_) out |= b;
            all_.arriveAndWait();
            return out;
        }
        /// Every rank must call it (a collective here, unlike MPI's, where only peers wait).
        /// A message whose size is not the size its receiver expects throws std::logic_error.
        /// The fake exchanges everything in the second half: between the halves nothing has
        /// moved, as MPI allows.
        void startPeerExchange(const std::vector<PeerBytes>& out,
                               std::vector<PeerBytes>& in) const override {
            if (pendingOut_) throw std::logic_error("a peer exchange is already under way");
            pendingOut_ = &out;
            pendingIn_ = &in;
        }
        void finishPeerExchange() const override {
            if (!pendingOut_) throw std::logic_error("no peer exchange to finish");
            const std::vector<PeerBytes>& out = *pendingOut_;
            std::vector<PeerBytes>& in = *pendingIn_;
            pendingOut_ = nullptr;
            pendingIn_ = nullptr;
            const std::size_t p = all_.parts_.size();
            for (const PeerBytes& m : out) all_.mail_[me() * p + slot(m.rank)] = m.bytes;
            all_.arriveAndWait();
            std::string error;
            for (PeerBytes& m : in) {
                std::vector<char>& box = all_.mail_[slot(m.rank) * p + me()];
                if (box.size() != m.bytes.size())
                    error = "rank " + std::to_string(m.rank) + " sent " +
                            std::to_string(box.size()) + " bytes to rank " + std::to_string(rank_) +
                            ", which expected " + std::to_string(m.bytes.size());
                else
                    m.bytes = box;
            }
            all_.arriveAndWait();
            for (const PeerBytes& m : in) all_.mail_[slot(m.rank) * p + me()].clear();
            all_.arriveAndWait();  // every box empty before anyone fills the next
            if (!error.empty()) throw std::logic_error(error);
        }
        MachineCopy oneCopyPerMachine(const std::function<MachineCopy()>&) const override {
            throw std::logic_error("threads as ranks share nothing per machine");
        }

      private:
        std::size_t me() const { return static_cast<std::size_t>(rank_); }
        static std::size_t slot(int rank) { return static_cast<std::size_t>(rank); }
        ThreadRanks& all_;
        int rank_;
        mutable const std::vector<PeerBytes>* pendingOut_ = nullptr;
        mutable std::vector<PeerBytes>* pendingIn_ = nullptr;
    };

    /// Runs f(rank) for every rank of a new group of `size`, each on a thread of its own, and
    /// returns when all have.
    template <typename F>
    static void runOnEach(int size, const F& f) {
        ThreadRanks group(size);
        std::vector<std::thread> threads;
        for (int r = 0; r < size; ++r)
            threads.emplace_back([&group, &f, r] {
                Rank me(group, r);
                f(me);
            });
        for (std::thread& t : threads) t.join();
    }

  private:
    std::vector<std::vector<char>> parts_;
    std::vector<std::vector<char>> mail_;  ///< mail_[from · P + to]
    std::vector<std::uint32_t> bits_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::size_t arrived_ = 0;
    std::uint64_t generation_ = 0;
};

}  // namespace sdfdem
