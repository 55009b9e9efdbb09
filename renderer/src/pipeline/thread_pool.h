// A fixed set of worker threads that run one parallel loop at a time. Internal to the renderer.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace stone {

class ThreadPool {
  public:
    // threads <= 0: one per hardware thread. The calling thread takes part, so a pool of N runs
    // N - 1 workers.
    explicit ThreadPool(int threads);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return int(workers_.size()) + 1; }

    // Calls body(i, thread) for every i in [0, count), `thread` in [0, size()) naming the pool's
    // thread that runs it (for per-thread scratch); returns when all are done. body must not throw.
    // Thread k of the pool takes the k-th of `size()` equal runs of items first, in order, then
    // helps with what is left of the others' runs, from their ends: the same thread gets mostly
    // the same items frame after frame (so their data stays in its core's cache), and no thread
    // idles while work remains.
    // With `cost` (count values >= 0, e.g. each item's time in the previous frame), the runs are
    // cut at equal shares of the total cost instead of equal numbers of items, so that little
    // needs taking over and each thread keeps its own items; and each thread takes its run's
    // dearest item first, then the others in order (one tile of a third of a small frame's work,
    // last in its run, left the other thread idle: once started, an item cannot be taken over).
    void parallel_for(int count, const std::function<void(int item, int thread)>& body,
                      const std::vector<float>* cost = nullptr);

  private:
    // Positions [next, end) of order_.
    struct Run {
        int next = 0;
        int end = 0;
    };

    void worker_loop(int self);
    // Spins until `done` holds or about kSpinMicroseconds pass: frames come back to back, and a
    // thread asleep on a condition variable takes longer to wake than a small frame's loop runs.
    template <typename Done>
    static void spin_until(Done done);
    // Claims and runs items of loop `generation` until none is left; called and returns with
    // `lock` held.
    void run_items(int self, unsigned generation, std::unique_lock<std::mutex>& lock);

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable done_;
    // Guarded by mutex_ (loops here have tens to hundreds of coarse items, so claiming under the
    // lock costs nothing measurable):
    std::vector<Run> runs_;   // one per thread, the caller's first
    std::vector<int> order_;  // the items, each run's in the order its thread takes them
    const std::function<void(int, int)>* body_ = nullptr;
    int active_ = 0;  // items being run
    unsigned generation_ = 0;
    bool stopping_ = false;
    // Mirrors read without the mutex while spinning: generation_ (bumped on stopping too) and
    // active_.
    std::atomic<unsigned> published_{0};
    std::atomic<int> activeNow_{0};
};

}  // namespace stone
