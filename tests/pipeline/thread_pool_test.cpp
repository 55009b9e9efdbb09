#include "pipeline/thread_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <random>
#include <thread>
#include <vector>

namespace stone {
namespace {

// Each item runs exactly once, whatever the pool size and item count (counts below, at and above
// the pool's size, so some runs are empty and some threads must help with others' runs).
TEST(ThreadPool, RunsEveryItemExactlyOnce) {
    for (int threads : {1, 2, 3, 7})
        for (int count : {0, 1, 2, 5, 7, 64, 241, 1000}) {
            ThreadPool pool(threads);
            std::vector<std::atomic<int>> runs(static_cast<std::size_t>(count));
            pool.parallel_for(count, [&](int i, int) { runs[std::size_t(i)]++; });
            for (int i = 0; i < count; ++i)
                ASSERT_EQ(runs[std::size_t(i)].load(), 1)
                    << "item " << i << " of " << count << ", " << threads << " threads";
        }
}

// The same with the runs cut by cost: even, random, all on one item, all zero, negative.
TEST(ThreadPool, RunsEveryItemExactlyOnceWhateverTheCosts) {
    std::mt19937 random(7);
    for (int threads : {2, 3, 7})
        for (int count : {2, 5, 64, 241}) {
            std::vector<std::vector<float>> costs(5, std::vector<float>(std::size_t(count), 1.0f));
            for (float& c : costs[1]) c = std::uniform_real_distribution<float>(0.0f, 5.0f)(random);
            std::fill(costs[2].begin(), costs[2].end(), 0.0f);
            costs[2][std::size_t(count) / 2] = 100.0f;
            std::fill(costs[3].begin(), costs[3].end(), 0.0f);
            std::fill(costs[4].begin(), costs[4].end(), -1.0f);
            ThreadPool pool(threads);
            for (const std::vector<float>& cost : costs) {
                std::vector<std::atomic<int>> runs(static_cast<std::size_t>(count));
                pool.parallel_for(
                    count, [&](int i, int) { runs[std::size_t(i)]++; }, &cost);
                for (int i = 0; i < count; ++i)
                    ASSERT_EQ(runs[std::size_t(i)].load(), 1)
                        << "item " << i << " of " << count << ", " << threads << " threads";
            }
        }
}

// Loop after loop on one pool: a worker that wakes late for one loop must not run items of the
// next with the old body, and every loop returns only when all its items are done.
TEST(ThreadPool, BackToBackLoopsStayApart) {
    ThreadPool pool(4);
    for (int loop = 0; loop < 2000; ++loop) {
        std::vector<int> owner(37, -1);
        pool.parallel_for(37, [&](int i, int) { owner[std::size_t(i)] = loop; });
        for (int v : owner) ASSERT_EQ(v, loop);
    }
}

// Loops far enough apart that the workers fall asleep between them (they spin about 50 us) must
// wake them: the worker's run holds an item of 2 ms, so a woken worker takes part in the loop
// while the caller works, and the caller, its own run done, sleeps until the last item is
// counted off. A worker that never woke would leave the caller every item of every loop.
TEST(ThreadPool, SleepingWorkersWakeForTheNextLoop) {
    ThreadPool pool(2);
    int shared = 0;
    for (int loop = 0; loop < 30; ++loop) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
        std::atomic<int> done{0};
        std::atomic<unsigned> threads{0};
        pool.parallel_for(8, [&](int i, int thread) {
            threads |= 1u << thread;
            std::this_thread::sleep_for(std::chrono::microseconds(i == 7 ? 2000 : 200));
            ++done;
        });
        EXPECT_EQ(done.load(), 8) << "loop " << loop;
        shared += threads.load() == 3u;
    }
    // Both threads in most loops (a worker that never woke would leave none).
    EXPECT_GT(shared, 20);
}

// A pool destroyed right after a loop whose items the caller ran alone (its worker still on its
// way in) stops: the worker may join the generation the destructor starts, and must still see
// that it is stopping. A hang here is a worker asleep for good.
TEST(ThreadPool, StopsWhileAWorkerJoinsLate) {
    for (int i = 0; i < 500; ++i) {
        ThreadPool pool(2 + i % 3);
        std::atomic<int> done{0};
        pool.parallel_for(2, [&](int, int) { ++done; });
        ASSERT_EQ(done.load(), 2);
    }
}

// When one thread's run is stuck, the others take what is left of it. Item 0 (the caller's run
// is 0..9) waits until every other item is done: with a thread that only ran its own run, items
// 1..9 would queue behind it and the wait would time out.
TEST(ThreadPool, IdleThreadsTakeOverTheRestOfAStuckRun) {
    ThreadPool pool(2);
    std::atomic<int> done{0};
    bool othersFinished = false;
    pool.parallel_for(20, [&](int i, int) {
        if (i == 0) {
            const auto giveUp = std::chrono::steady_clock::now() + std::chrono::seconds(10);
            while (done.load() < 19 && std::chrono::steady_clock::now() < giveUp)
                std::this_thread::yield();
            othersFinished = done.load() == 19;
        }
        ++done;
    });
    EXPECT_EQ(done.load(), 20);
    EXPECT_TRUE(othersFinished);
}

// With costs, a thread starts on its run's dearest item and then takes the others in order:
// the caller's run here is items 0..9 (equal halves of the cost), item 7 the dearest of them, so
// the caller runs 7 first, then the rest of 0..9 in increasing order (the helper takes over from
// the run's end only, and the caller may then help with the helper's run, items 10..19).
TEST(ThreadPool, EachThreadStartsOnItsDearestItem) {
    ThreadPool pool(2);
    std::vector<float> cost(20, 1.0f);
    cost[7] = 3.0f;
    cost[17] = 3.0f;
    for (int loop = 0; loop < 200; ++loop) {
        std::vector<int> callersItems;
        pool.parallel_for(
            20,
            [&](int i, int thread) {
                if (thread == 0) callersItems.push_back(i);
            },
            &cost);
        ASSERT_FALSE(callersItems.empty());
        EXPECT_EQ(callersItems[0], 7);
        std::vector<int> ownRest;
        for (std::size_t k = 1; k < callersItems.size(); ++k)
            if (callersItems[k] < 10) ownRest.push_back(callersItems[k]);
        EXPECT_TRUE(std::is_sorted(ownRest.begin(), ownRest.end()));
        EXPECT_TRUE(ownRest.empty() || ownRest[0] == 0);
    }
}

// ThreadChoice keeps the faster way for short frames, tries the other every kTryEvery frames
// (not counting a try's first frame), and keeps frames that are long on the pool on the pool.
TEST(ThreadChoice, KeepsTheFasterWayForShortFramesOnly) {
    // `aloneMs` and `poolMs`: what a frame takes each way; returns how many of `frames` frames,
    // after the first kTryEvery, ran alone.
    const auto frames_alone = [](double poolMs, double aloneMs, unsigned frames) {
        ThreadChoice choice;
        unsigned alone = 0;
        for (unsigned f = 0; f < frames; ++f) {
            const bool a = choice.alone();
            if (f >= ThreadChoice::kTryEvery && a) ++alone;
            choice.record(a ? aloneMs : poolMs);
        }
        return alone;
    };
    constexpr unsigned kFrames = 20 * ThreadChoice::kTryEvery;
    constexpr unsigned kCounted = kFrames - ThreadChoice::kTryEvery;
    constexpr unsigned kTries = kCounted / ThreadChoice::kTryEvery * ThreadChoice::kTryFrames;
    // Alone faster: alone but for the tries of the pool.
    EXPECT_EQ(frames_alone(0.10, 0.08, kFrames), kCounted - kTries);
    // The pool faster: the pool but for the tries alone.
    EXPECT_EQ(frames_alone(0.06, 0.09, kFrames), kTries);
    // Alone faster by less than the margin: the pool too.
    EXPECT_EQ(frames_alone(0.10, 0.095, kFrames), kTries);
    // From the start: the first two frames (their memory allocated) are not counted, the third
    // is short, so the fourth and fifth are tried alone (the fourth not counted) and, alone being
    // faster, the sixth on stay alone.
    ThreadChoice choice;
    for (int f = 0; f < 10; ++f) {
        const bool a = choice.alone();
        if (f >= 3) {
            EXPECT_TRUE(a) << "frame " << f;
        }
        choice.record(f < 2 ? 9.0 : a ? 0.08 : 0.10);
    }
    // Long frames stay on the pool, however fast alone would be.
    EXPECT_EQ(frames_alone(ThreadChoice::kShortMs * 2, 0.01, kFrames), 0u);
}

}  // namespace
}  // namespace stone
