#include "solver/engine/block_scheduler.h"

namespace sdfdem {

namespace {

std::uint64_t pack(std::uint32_t begin, std::uint32_t end) {
    return (static_cast<std::uint64_t>(end) << 32) | begin;
}
std::uint32_t beginOf(std::uint64_t r) {
    return static_cast<std::uint32_t>(r);
}
std::uint32_t endOf(std::uint64_t r) {
    return static_cast<std::uint32_t>(r >> 32);
}

}  // namespace

void BlockScheduler::prepare(int lanes, std::uint32_t blocks) {
    if (shareCount_ != lanes) {
        shares_ = std::make_unique<Share[]>(static_cast<std::size_t>(lanes));
        shareCount_ = lanes;
    }
    // Share k is blocks [k B / L, (k + 1) B / L): contiguous, so that a thread's particles are
    // neighbours in space (the blocks are the leaves of a k-d tree, spatial_order.h) and few
    // pairs cross to another share.
    const std::uint64_t n = blocks;
    for (int k = 0; k < lanes; ++k) {
        const auto begin = static_cast<std::uint32_t>(n * static_cast<std::uint64_t>(k) /
                                                      static_cast<std::uint64_t>(lanes));
        const auto end = static_cast<std::uint32_t>(n * static_cast<std::uint64_t>(k + 1) /
                                                    static_cast<std::uint64_t>(lanes));
        shares_[k].range.store(pack(begin, end), std::memory_order_relaxed);
    }
}

bool BlockScheduler::take(int share, End end, std::uint32_t& block) {
    std::atomic<std::uint64_t>& range = shares_[share].range;
    std::uint64_t r = range.load(std::memory_order_relaxed);
    for (;;) {
        const std::uint32_t first = beginOf(r), last = endOf(r);
        if (first >= last) return false;
        const std::uint64_t rest =
            end == End::Front ? pack(first + 1, last) : pack(first, last - 1);
        // Relaxed: the claim only has to be exclusive; what the blocks write is published to
        // the caller by the end of the parallel loop.
        if (range.compare_exchange_weak(r, rest, std::memory_order_relaxed)) {
            block = end == End::Front ? first : last - 1;
            return true;
        }
    }
}

}  // namespace sdfdem
