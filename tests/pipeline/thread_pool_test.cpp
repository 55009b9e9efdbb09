#include "pipeline/thread_pool.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <random>
#include <thread>
#include <vector>
#if defined(__linux__)
#include <sched.h>
#endif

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

#if defined(__linux__)
// A worker woken for a loop may not run on the CPU its caller runs on, where the process may use
// more CPUs than the pool has workers: the kernel placed woken workers there on some virtual
// machines, and the two threads then took turns on one CPU.
TEST(ThreadPool, WokenWorkersStayOffTheCallersCpu) {
    cpu_set_t allowed;
    ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
    if (CPU_COUNT(&allowed) < 2) GTEST_SKIP() << "one CPU";
    ThreadPool pool(2);
    int checked = 0, apart = 0;
    // Items long enough that a worker woken late (under TSan, on a busy host) still finds its
    // item there rather than taken by the caller.
    for (int loop = 0; loop < 20; ++loop) {
        std::this_thread::sleep_for(std::chrono::milliseconds(2));  // the worker asleep
        const int callerCpu = sched_getcpu();
        std::atomic<int> workerCpuAllowed{-1};
        pool.parallel_for(2, [&](int, int thread) {
            if (thread == 1) {
                cpu_set_t mine;
                if (sched_getaffinity(0, sizeof mine, &mine) == 0)
                    workerCpuAllowed = CPU_ISSET(callerCpu, &mine) ? 1 : 0;
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(2));
        });
        if (workerCpuAllowed.load() < 0) continue;  // the caller ran both items
        ++checked;
        apart += workerCpuAllowed.load() == 0;
    }
    ASSERT_GT(checked, 10);
    // Four loops in five: the caller may move to another CPU between its look and the pool's.
    EXPECT_GE(apart * 5, checked * 4) << apart << " of " << checked;
}
#endif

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

// The ways ThreadChoice picks (true = alone) for `frames` frames, a frame taking poolMs or aloneMs
// (each a function of the frame).
template <typename PoolMs, typename AloneMs>
std::vector<bool> ways(PoolMs poolMs, AloneMs aloneMs, int frames) {
    ThreadChoice choice;
    std::vector<bool> out;
    for (int f = 0; f < frames; ++f) {
        const bool a = choice.alone();
        out.push_back(a);
        choice.record(a ? aloneMs(f) : poolMs(f));
    }
    return out;
}

std::vector<bool> ways(double poolMs, double aloneMs, int frames) {
    return ways([=](int) { return poolMs; }, [=](int) { return aloneMs; }, frames);
}

// The first frames of the runs of frames from `from` on that went the way other than `usual`,
// and the runs' lengths.
struct Runs {
    std::vector<int> starts, lengths;
};
Runs runs_against(const std::vector<bool>& way, bool usual, int from) {
    Runs r;
    for (int f = from; f < int(way.size()); ++f) {
        if (way[std::size_t(f)] == usual) continue;
        if (f == from || way[std::size_t(f - 1)] == usual) {
            r.starts.push_back(f);
            r.lengths.push_back(0);
        }
        ++r.lengths.back();
    }
    return r;
}

// Where a try of the way not taken starts, frame by frame, while every try keeps the way: the
// first after kTryEvery short frames, each next twice as far off, at most kMostTryEvery. The
// first two frames are not counted (their memory allocated) and the third, the first short one,
// tries alone for two (the first not counted), so short frame s is frame s + 3.
std::vector<int> expected_tries(int frames) {
    std::vector<int> starts;
    int gap = int(ThreadChoice::kTryEvery);
    for (int s = int(ThreadChoice::kTryEvery); s + 3 < frames;) {
        starts.push_back(s + 3);
        gap = std::min(2 * gap, int(ThreadChoice::kMostTryEvery));
        s += gap;
    }
    return starts;
}

// ThreadChoice keeps the faster way for short frames, tries the other ever more rarely while the
// tries keep the way, and keeps frames that are long on the pool on the pool.
TEST(ThreadChoice, KeepsTheFasterWayTryingTheOtherEverMoreRarely) {
    constexpr int kFrames = 5000;
    const std::vector<int> tries = expected_tries(kFrames);
    ASSERT_GE(tries.size(), 6u);  // the gaps reach kMostTryEvery
    const std::vector<int> lengths(tries.size(), int(ThreadChoice::kTryFrames));
    // Alone faster: alone from the sixth frame on but for the tries of the pool.
    Runs r = runs_against(ways(0.10, 0.08, kFrames), true, 5);
    EXPECT_EQ(r.starts, tries);
    EXPECT_EQ(r.lengths, lengths);
    // The pool faster: the pool but for the tries alone.
    r = runs_against(ways(0.06, 0.09, kFrames), false, 5);
    EXPECT_EQ(r.starts, tries);
    EXPECT_EQ(r.lengths, lengths);
    // Alone faster by less than the margin: the pool too.
    r = runs_against(ways(0.10, 0.095, kFrames), false, 5);
    EXPECT_EQ(r.starts, tries);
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
    r = runs_against(ways(ThreadChoice::kShortMs * 2, 0.01, kFrames), false, 0);
    EXPECT_TRUE(r.starts.empty());
}

// When alone becomes the faster way, the next try finds it and keeps it, and the tries of the
// pool after it start again kTryEvery short frames after that try's start.
TEST(ThreadChoice, FollowsAChangeAtTheNextTry) {
    constexpr int kChange = 1500, kFrames = 4000;
    const std::vector<bool> way =
        ways([](int) { return 0.06; }, [](int f) { return f < kChange ? 0.09 : 0.03; }, kFrames);
    const std::vector<int> tries = expected_tries(kFrames);
    const int found = *std::find_if(tries.begin(), tries.end(), [](int f) { return f > kChange; });
    const Runs before = runs_against({way.begin(), way.begin() + found}, false, 5);
    EXPECT_EQ(before.starts,
              std::vector<int>(tries.begin(), std::find(tries.begin(), tries.end(), found)));
    EXPECT_LE(found - kChange, int(ThreadChoice::kMostTryEvery));
    // Alone from the try on, but for the pool's tries, the first kTryEvery after it.
    const Runs after = runs_against(way, true, found);
    ASSERT_FALSE(after.starts.empty());
    EXPECT_EQ(after.starts[0], found + int(ThreadChoice::kTryEvery));
    EXPECT_EQ(after.lengths[0], int(ThreadChoice::kTryFrames));
    if (after.starts.size() > 1) {
        EXPECT_EQ(after.starts[1] - after.starts[0], 2 * int(ThreadChoice::kTryEvery));
    }
}

// A caller drawing bursts of frames with pauses between them (the accuracy tool): the first frame
// of each burst pays for waking the pool and is not counted, so the pool, faster inside the
// bursts, keeps them (but for the tries alone). Counted, that frame tipped the choice to alone.
TEST(ThreadChoice, TheFirstFrameOfABurstIsNotCounted) {
    constexpr int kBurst = 30, kBursts = 40;
    ThreadChoice choice;
    int alone = 0;
    for (int f = 0; f < kBurst * kBursts; ++f) {
        const bool first = f % kBurst == 0;
        const bool a = choice.alone(first && f > 0 ? 30.0 : 0.01);
        if (f >= kBurst && a) ++alone;
        choice.record(first ? 0.15 : a ? 0.075 : 0.06);
    }
    // The tries alone: at most kTryFrames each, and with the gaps doubling from kTryEvery, no
    // more than eight in these frames.
    EXPECT_LE(alone, 8 * int(ThreadChoice::kTryFrames));
    // Pauses of a steady rhythm (the lab: a frame every 16 ms) are no bursts: every frame counts,
    // and alone, faster, is kept.
    ThreadChoice steady;
    int steadyAlone = 0;
    for (int f = 0; f < 200; ++f) {
        const bool a = steady.alone(f > 0 ? 16.0 : 0.0);
        if (f >= int(ThreadChoice::kTryEvery) && a) ++steadyAlone;
        steady.record(a ? 0.05 : 0.08);
    }
    EXPECT_GE(steadyAlone, 200 - int(ThreadChoice::kTryEvery) - 3 * int(ThreadChoice::kTryFrames));
}

// In bursts, a try that falls due waits for the next burst's first frame: a try inside a burst
// had two of its frames pay for the switch to the other way's caches and back, where a caller
// times them (the accuracy tool times the last frames of its bursts). The tries still come, as
// far apart as in a stream without pauses or further, and where frames stop coming in bursts
// they fall due in the stream again.
TEST(ThreadChoice, InBurstsATryStartsWithABurst) {
    constexpr int kBurst = 23, kBursts = 120;
    ThreadChoice choice;
    std::vector<bool> way;
    for (int f = 0; f < kBurst * kBursts; ++f) {
        const bool first = f % kBurst == 0;
        const bool a = choice.alone(first && f > 0 ? 30.0 : 0.01);
        way.push_back(a);
        choice.record(first ? 0.15 : a ? 0.075 : 0.06);
    }
    const Runs r = runs_against(way, false, kBurst);
    ASSERT_GE(r.starts.size(), 4u);
    for (std::size_t k = 0; k < r.starts.size(); ++k) {
        EXPECT_EQ(r.starts[k] % kBurst, 0) << "try " << k << " at frame " << r.starts[k];
        EXPECT_EQ(r.lengths[k], int(ThreadChoice::kTryFrames));
        if (k > 0) {
            EXPECT_GE(r.starts[k] - r.starts[k - 1], int(ThreadChoice::kTryEvery));
        }
    }
    // The bursts stop: a stream without pauses from here on tries again within kMostTryEvery
    // frames of the last burst and the next due try.
    const int streamFrom = int(way.size());
    for (int f = 0; f < 3 * int(ThreadChoice::kMostTryEvery); ++f) {
        const bool a = choice.alone(0.01);
        way.push_back(a);
        choice.record(a ? 0.075 : 0.06);
    }
    EXPECT_FALSE(runs_against(way, false, streamFrom).starts.empty());
}

// A slow frame now and then on the faster way (the second frame of a burst, a hiccup of the
// host's) does not move the choice: a way's time is the median of its last frames. Averaged, one
// frame at five times the pool's usual had the accuracy tool's fast textured-model rung drawn
// alone, at 0.095 ms a frame against 0.055 ms on the pool, until the next try.
TEST(ThreadChoice, ASlowFrameNowAndThenKeepsTheWay) {
    constexpr int kFrames = 2000;
    const auto poolMs = [](int f) { return f % 17 == 0 ? 0.27 : 0.055; };
    const std::vector<bool> way = ways(
        poolMs, [](int) { return 0.095; }, kFrames);
    const Runs r = runs_against(way, false, 5);
    EXPECT_EQ(r.starts, expected_tries(kFrames));
    // And the other way round: alone faster, a slow frame alone now and then.
    const std::vector<bool> alone =
        ways([](int) { return 0.10; }, [](int f) { return f % 17 == 0 ? 0.5 : 0.05; }, kFrames);
    EXPECT_EQ(runs_against(alone, true, 5).starts, expected_tries(kFrames));
}

}  // namespace
}  // namespace stone
