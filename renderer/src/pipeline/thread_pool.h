// A fixed set of worker threads that run one parallel loop at a time. Internal to the renderer.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>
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
    // Positions [next, end) of order_, packed in one word (next low, end high) so that a claim is
    // one compare-and-swap: the owner takes from the front, the others from the back. Each run
    // on its own cache line: a thread claiming from its own run touches no line the other
    // threads write (claiming under a shared mutex moved that mutex's line between the cores on
    // every item, a few hundred nanoseconds each on some hosts).
    struct alignas(64) Run {
        std::atomic<std::uint64_t> span{0};
    };

    void worker_loop(int self);
    // Before waking sleeping workers: takes the CPU the caller runs on out of the workers'
    // affinity, where the other CPUs the process may use are enough for every worker. Woken, a
    // worker goes where the kernel places it, which on some virtual machines (whose CPUs share no
    // cache that the guest knows of) is the waking thread's own CPU: the two then took turns on
    // one CPU, each spinning while the other worked, for a whole burst of frames (which then took
    // as long as on one thread, or longer). The masks change only when the caller wakes them from
    // another CPU than last time.
    void keep_workers_off_caller();
    // Spins until `done` holds or about kSpinMicroseconds pass: frames come back to back, and a
    // thread asleep on a condition variable takes longer to wake than a small frame's loop runs.
    template <typename Done>
    static void spin_until(Done done);
    // Runs `first` (if >= 0), then claims and runs items until none is left, then counts them
    // off `pending_`.
    void run_items(int self, const std::function<void(int, int)>* body, int first = -1);
    // The next item for thread `self`: its own run's front, else another run's back; -1: none.
    int claim(int self);

    std::vector<std::thread> workers_;
    std::vector<int> cpus_;        // the CPUs the process may run on (at the pool's making)
    int keptOff_ = -1;             // the CPU the workers are kept off (-1: none)
    std::unique_ptr<Run[]> runs_;  // one per thread, the caller's first
    // Written by the caller while the loop is closed, read by the workers that join it:
    std::vector<int> order_;  // the items, each run's in the order its thread takes them
    std::vector<std::pair<int, int>> bounds_;  // each run's [first, end) while a loop is set
    const std::function<void(int, int)>* body_ = nullptr;
    // The loop's generation (high 32 bits, bumped on stopping too), kClosed while the caller sets
    // up the next loop, and the workers inside the loop (the low bits). A worker joins by a
    // compare-and-swap on this one word, and the caller closes it once no worker is inside (a
    // worker that joined late finds the runs empty, never the next loop's items). Taking a mutex
    // on both sides instead moved its cache line between the cores twice a loop, a few hundred
    // nanoseconds each on some hosts; the mutex is left to the threads that sleep. These words
    // share one cache line, apart from what the caller writes while it sets up a loop.
    static constexpr std::uint64_t kNextGeneration = std::uint64_t(1) << 32;
    static constexpr std::uint64_t kClosed = std::uint64_t(1) << 31;
    static constexpr std::uint64_t kInside = kClosed - 1;
    alignas(64) std::atomic<std::uint64_t> state_{0};
    std::atomic<int> pending_{0};           // the loop's items not yet run
    std::atomic<int> sleepers_{0};          // workers asleep on wake_, or about to be
    std::atomic<bool> callerWaits_{false};  // the caller asleep on done_
    std::atomic<bool> stopping_{false};
    alignas(64) std::mutex mutex_;  // for wake_ and done_
    std::condition_variable wake_;
    std::condition_variable done_;
};

// Whether each frame runs on the whole pool or on the calling thread alone. Where a virtual
// machine's two CPUs sit far apart, a short frame can take longer on two threads than on one:
// each cache line one thread writes that the other read the frame before waits for a trip between
// them, and those trips outweigh the work a short frame shares. So frames shorter than kShortMs
// on the pool are drawn alone now and then, and kept alone while that takes under kAloneShare of
// the pool's time (a frame drawn in bursts, its pool's threads asleep between them, times
// noisier); the image is the same either way. A try of the way not taken costs its frames, so
// each try that keeps the way doubles the frames to the next, up to kMostTryEvery: at a fixed
// period the tries fell on the same frames of every burst of a caller that draws bursts of about
// that many frames (the accuracy tool timed fast's textured-model rung on its tries alone). The
// first frame of a burst (after a pause over kBurstGapShare times the recent pauses, and over
// kBurstGapMs) pays for waking the pool's threads and refilling its caches, which a way's frames
// inside the burst do not: it is not counted either (counted, it had that rung drawn alone for
// most of a burst at 0.073-0.14 ms a frame, against 0.061-0.065 ms on the pool). So where frames
// come in bursts (one within the last kMostTryEvery frames), a try that falls due waits for the
// next burst's first frame, which pays for a cold start whichever way draws it: a try in the
// middle of a burst cost two of its frames the switch to the other way's caches and back, and
// the accuracy tool, which times the last frames of its bursts, timed rounds of a short rung on
// them.
class ThreadChoice {
  public:
    static constexpr double kShortMs = 0.2;
    static constexpr double kAloneShare = 0.9;
    // Short frames to the first try, and from a try that changed the way to the next.
    static constexpr unsigned kTryEvery = 32;
    static constexpr unsigned kMostTryEvery = 1024;  // the most short frames between tries
    static constexpr unsigned kTryFrames = 3;  // frames a try lasts (its first is not counted)
    static constexpr double kBurstGapMs = 1.0;
    static constexpr double kBurstGapShare = 8.0;

    // For the next frame, which starts `gapMs` after the last one ended: true = the calling thread
    // alone.
    bool alone(double gapMs = 0.0);
    // The frame alone() was last asked for took `ms`.
    void record(double ms);

  private:
    // A way's last kRecent counted frame times, and their median (0 = none yet): one slow frame
    // (the second of a burst, a host's hiccup) does not move it.
    struct Recent {
        static constexpr int kRecent = 3;
        double ms[kRecent] = {};
        int count = 0, next = 0;
        void add(double frameMs);
        double typical() const;
    };
    Recent ms_[2];        // [pool, alone]
    double gapMs_ = 0.0;  // recent pauses between frames
    std::uint64_t frame_ = 0;
    std::uint64_t short_ = 0;             // short frames so far
    std::uint64_t tryEvery_ = kTryEvery;  // short frames from the start of the last try to the next
    std::uint64_t nextTry_ = kTryEvery;   // the short frame the next try starts on (or after)
    std::uint64_t lastBurst_ = 0;         // the frame the last burst began on (0: none yet)
    bool triedFrom_ = false;              // the way chosen when the current try began
    bool alone_ = false;                  // the way of the frame being drawn
    // It is one of the first two frames, the first after a change, or the first of a burst.
    bool switched_ = false;
};

}  // namespace stone
