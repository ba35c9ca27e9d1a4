// BlockScheduler: every block runs exactly once, whatever the thread count and however the
// threads are held up; a thread that is held up loses blocks from the end of its share only.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <tbb/task_arena.h>

#include "solver/engine/block_scheduler.h"

namespace sdfdem {
namespace {

TEST(BlockScheduler, RunsEveryBlockOnceForAnyThreadAndBlockCount) {
    for (int threads : {1, 2, 3, 4}) {
        tbb::task_arena arena(threads);
        BlockScheduler scheduler;
        for (std::uint32_t blocks : {0u, 1u, 2u, 3u, 5u, 7u, 100u, 1001u}) {
            std::vector<std::atomic<int>> runs(blocks);
            for (int pass = 0; pass < 20; ++pass) {
                arena.execute([&] {
                    scheduler.run(blocks, [&](std::uint32_t b) {
                        runs[b].fetch_add(1, std::memory_order_relaxed);
                    });
                });
            }
            for (std::uint32_t b = 0; b < blocks; ++b)
                ASSERT_EQ(runs[b].load(), 20)
                    << threads << " threads, " << blocks << " blocks, block " << b;
        }
    }
}

TEST(BlockScheduler, OneThreadRunsTheBlocksInOrder) {
    tbb::task_arena arena(1);
    BlockScheduler scheduler;
    std::vector<std::uint32_t> order;
    arena.execute([&] { scheduler.run(9, [&](std::uint32_t b) { order.push_back(b); }); });
    ASSERT_EQ(order, (std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5, 6, 7, 8}));
}

TEST(BlockScheduler, AHeldUpThreadLosesOnlyTheEndOfItsShare) {
    // Two threads, 40 blocks: thread 0's share is blocks 0–19. Thread 0 is slowed down on its
    // own blocks, so the other thread, done with 20–39, takes blocks of share 0 from the back.
    tbb::task_arena arena(2);
    BlockScheduler scheduler;
    const std::uint32_t blocks = 40;
    std::vector<int> ranBy(blocks, -1);
    std::vector<std::atomic<int>> runs(blocks);
    arena.execute([&] {
        scheduler.run(blocks, [&](std::uint32_t b) {
            const int thread = tbb::this_task_arena::current_thread_index();
            runs[b].fetch_add(1, std::memory_order_relaxed);
            ranBy[b] = thread;
            if (thread == 0 && b < blocks / 2)
                std::this_thread::sleep_for(std::chrono::milliseconds(2));
        });
    });
    for (std::uint32_t b = 0; b < blocks; ++b) ASSERT_EQ(runs[b].load(), 1) << "block " << b;
    // Whether the second thread joined at all is up to TBB; if it took blocks of share 0, they
    // are a tail of it: after the first block it took, thread 0 ran none.
    std::uint32_t firstTaken = blocks / 2;
    for (std::uint32_t b = 0; b < blocks / 2; ++b)
        if (ranBy[b] != 0) {
            firstTaken = b;
            break;
        }
    for (std::uint32_t b = firstTaken; b < blocks / 2; ++b)
        EXPECT_NE(ranBy[b], 0) << "block " << b << " of share 0, after block " << firstTaken
                               << " was taken by the other thread";
}

}  // namespace
}  // namespace sdfdem
