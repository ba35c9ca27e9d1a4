// Runs the passes of a time step over the particle blocks so that every thread works on the
// same particles in every pass.
//
// Why: a step makes two passes over the particles (integration, which first adds the cross
// pairs' forces of the last evaluation; then pair and wall forces). Each pass writes the
// particles of a block, and the next one reads them. When the blocks are dealt to the threads
// afresh in every pass, as TBB's partitioners do, about half of them were written by the other
// core in the pass before, and their cache lines must be fetched from it: on the two-core
// machine of the benchmark one round trip of a line between the cores takes 450 ns. The two
// threads then spent 30 % more CPU time on a step than one thread did. Fixed shares alone do
// not help: the threads then wait for each other whenever the shares' costs differ, a core is
// slower (the benchmark machine's two differ by up to 28 %), or one thread is interrupted.
//
// So each thread owns a contiguous share of the blocks, the same in every pass, and takes them
// from its front; a thread whose share is done takes the remaining blocks of another share from
// its back. Which thread runs a block never changes what the block computes, so results do not
// depend on this (each block writes only its own data).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

namespace sdfdem {

class BlockScheduler {
  public:
    /// Runs body(b) once for every block b in [0, blocks), on the threads of the current task
    /// arena. Call it from inside the arena (task_arena::execute), one pass at a time: the
    /// shares are the scheduler's state.
    ///
    /// @param blocks  number of blocks
    /// @param body    callable as body(std::uint32_t b); bodies of different blocks must not
    ///                write the same data
    ///
    /// Example:
    ///     BlockScheduler scheduler;
    ///     arena.execute([&] { scheduler.run(blocks, [&](std::uint32_t b) { kick(b); }); });
    template <typename Body>
    void run(std::uint32_t blocks, const Body& body) {
        const int lanes = tbb::this_task_arena::max_concurrency();
        if (lanes <= 1 || blocks <= 1) {
            for (std::uint32_t b = 0; b < blocks; ++b) body(b);
            return;
        }
        prepare(lanes, blocks);
        tbb::parallel_for(
            tbb::blocked_range<int>(0, lanes, 1),
            [&](const tbb::blocked_range<int>&) {
                const int home = tbb::this_task_arena::current_thread_index() % lanes;
                std::uint32_t b;
                while (take(home, End::Front, b)) body(b);
                for (int k = 1; k < lanes; ++k)
                    while (take((home + k) % lanes, End::Back, b)) body(b);
            },
            tbb::simple_partitioner());
    }

  private:
    /// Blocks [begin, end) of a share not yet taken, packed as end << 32 | begin so that the
    /// owner (taking begin) and another thread (taking end - 1) never take the same block.
    struct alignas(64) Share {
        std::atomic<std::uint64_t> range{0};
    };

    enum class End { Front, Back };

    void prepare(int lanes, std::uint32_t blocks);
    /// Takes the first (Front) or last (Back) block not yet taken of a share; false if none.
    bool take(int share, End end, std::uint32_t& block);

    std::unique_ptr<Share[]> shares_;
    int shareCount_ = 0;
};

}  // namespace sdfdem
