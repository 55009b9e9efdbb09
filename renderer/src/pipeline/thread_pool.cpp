// Thread pool: workers spin briefly, then sleep on a condition variable between loops; they join a
// loop, and claim its items from each thread's run (their own first), by compare-and-swap.
#include "thread_pool.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <utility>
#if defined(__SSE2__)
#include <immintrin.h>
#endif
#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

namespace stone {

namespace {

constexpr int kSpinMicroseconds = 50;

void spin_pause() {
#if defined(__SSE2__)
    _mm_pause();
#endif
}

}  // namespace

template <typename Done>
void ThreadPool::spin_until(Done done) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 1; !done(); ++i) {
        spin_pause();
        if (i % 64 == 0 &&
            std::chrono::steady_clock::now() - start > std::chrono::microseconds(kSpinMicroseconds))
            return;
    }
}

ThreadPool::ThreadPool(int threads) {
    if (threads <= 0) threads = int(std::thread::hardware_concurrency());
    if (threads <= 0) threads = 1;
    runs_ = std::make_unique<Run[]>(std::size_t(threads));
    bounds_.resize(std::size_t(threads));
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { worker_loop(i); });
#if defined(__linux__)
    cpu_set_t allowed;
    if (sched_getaffinity(0, sizeof allowed, &allowed) == 0)
        for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
            if (CPU_ISSET(cpu, &allowed)) cpus_.push_back(cpu);
#endif
}

void ThreadPool::keep_workers_off_caller() {
#if defined(__linux__)
    if (cpus_.size() <= workers_.size()) return;
    const int cpu = sched_getcpu();
    if (cpu < 0 || cpu == keptOff_) return;
    cpu_set_t others;
    CPU_ZERO(&others);
    for (int c : cpus_)
        if (c != cpu) CPU_SET(c, &others);
    for (std::thread& t : workers_)
        pthread_setaffinity_np(t.native_handle(), sizeof others, &others);
    keptOff_ = cpu;
#endif
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_.store(true, std::memory_order_seq_cst);
        state_.fetch_add(kNextGeneration, std::memory_order_seq_cst);
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
}

namespace {

std::uint64_t span_of(std::uint32_t next, std::uint32_t end) {
    return std::uint64_t(next) | std::uint64_t(end) << 32;
}

}  // namespace

int ThreadPool::claim(int self) {
    // Own run from its front; then the others' from their backs, which leaves their owners the
    // items they had last time.
    const int n = size();
    for (int k = 0; k < n; ++k) {
        Run& r = runs_[std::size_t((self + k) % n)];
        std::uint64_t s = r.span.load(std::memory_order_acquire);
        for (;;) {
            const std::uint32_t next = std::uint32_t(s), end = std::uint32_t(s >> 32);
            if (next >= end) break;
            const std::uint64_t claimed = k == 0 ? span_of(next + 1, end) : span_of(next, end - 1);
            if (r.span.compare_exchange_weak(s, claimed, std::memory_order_acq_rel,
                                             std::memory_order_acquire))
                return order_[k == 0 ? next : end - 1];
        }
    }
    return -1;
}

void ThreadPool::run_items(int self, const std::function<void(int, int)>* body, int first) {
    int done = 0;
    for (int i = first >= 0 ? first : claim(self); i >= 0; i = claim(self), ++done)
        (*body)(i, self);
    // The thread that counts off the last items wakes a caller asleep on them.
    if (done > 0 && pending_.fetch_sub(done, std::memory_order_seq_cst) == done &&
        callerWaits_.load(std::memory_order_seq_cst)) {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.notify_all();
    }
}

void ThreadPool::worker_loop(int self) {
    std::uint32_t seen = 0;
    const auto generation = [](std::uint64_t s) { return std::uint32_t(s / kNextGeneration); };
    for (;;) {
        // A new loop, or stopping (a worker that joined the generation the destructor bumped
        // to sees no other).
        std::uint64_t s = 0;
        const auto woken = [&](std::memory_order order) {
            s = state_.load(order);
            return generation(s) != seen || stopping_.load(order);
        };
        spin_until([&] { return woken(std::memory_order_acquire); });
        if (!woken(std::memory_order_acquire)) {
            std::unique_lock<std::mutex> lock(mutex_);
            sleepers_.fetch_add(1, std::memory_order_seq_cst);
            wake_.wait(lock, [&] { return woken(std::memory_order_seq_cst); });
            sleepers_.fetch_sub(1, std::memory_order_relaxed);
        }
        if (stopping_.load(std::memory_order_acquire)) return;
        // Join the open loop (one the caller has closed is about to be the next: wait for it).
        for (;;) {
            if (s & kClosed) {
                spin_pause();
                s = state_.load(std::memory_order_acquire);
                continue;
            }
            if (state_.compare_exchange_weak(s, s + 1, std::memory_order_acq_rel,
                                             std::memory_order_acquire))
                break;
        }
        seen = generation(s);
        run_items(self, body_);
        state_.fetch_sub(1, std::memory_order_release);
    }
}

void ThreadPool::parallel_for(int count, const std::function<void(int, int)>& body,
                              const std::vector<float>* cost) {
    if (count <= 0) return;
    if (workers_.empty() || count == 1) {
        for (int i = 0; i < count; ++i) body(i, 0);
        return;
    }
    // Close the last loop once no worker is inside it (a worker that joined late finds its runs
    // empty, but must leave before they are set for this one). The close reads what the workers
    // wrote in it (their leaving is a release).
    std::uint64_t s = state_.load(std::memory_order_acquire);
    for (;;) {
        if ((s & kInside) != 0) {
            std::this_thread::yield();
            s = state_.load(std::memory_order_acquire);
            continue;
        }
        if (state_.compare_exchange_weak(s, s | kClosed, std::memory_order_acq_rel,
                                         std::memory_order_acquire))
            break;
    }
    const int n = size();
    double total = 0.0;
    if (cost && int(cost->size()) == count)
        for (float c : *cost) total += c > 0.0f ? double(c) : 0.0;
    if (total > 0.0) {
        // Run k takes the items whose cost midpoints fall below (k + 1) / n of the total; the
        // last run takes the rest.
        double sum = 0.0;
        int item = 0;
        for (int k = 0; k < n; ++k) {
            const int first = item;
            const double target = total * double(k + 1) / double(n);
            for (; item < count; ++item) {
                const float c = (*cost)[std::size_t(item)];
                const double share = c > 0.0f ? double(c) : 0.0;
                if (k < n - 1 && sum + share / 2 > target) break;
                sum += share;
            }
            bounds_[std::size_t(k)] = {first, item};
        }
    } else {
        for (int k = 0; k < n; ++k)
            bounds_[std::size_t(k)] = {int(std::int64_t(count) * k / n),
                                       int(std::int64_t(count) * (k + 1) / n)};
    }
    order_.resize(std::size_t(count));
    std::iota(order_.begin(), order_.end(), 0);
    for (int k = 0; k < n; ++k) {
        const auto [first, end] = bounds_[std::size_t(k)];
        if (total > 0.0) {
            const auto from = order_.begin() + first, to = order_.begin() + end;
            const auto dearest = std::max_element(from, to, [&](int a, int b) {
                return (*cost)[std::size_t(a)] < (*cost)[std::size_t(b)];
            });
            if (dearest != to) std::rotate(from, dearest, dearest + 1);
        }
        runs_[std::size_t(k)].span.store(span_of(std::uint32_t(first), std::uint32_t(end)),
                                         std::memory_order_relaxed);
    }
    pending_.store(count, std::memory_order_relaxed);
    // The caller's first item (its run's dearest) is its own before any worker can take it.
    const int first = claim(0);
    body_ = &body;
    // Open: the next generation, nobody inside. A worker going to sleep counts itself in
    // sleepers_ before it looks at state_ again, and this looks at sleepers_ after the store
    // (both sequentially consistent), so one of the two sees the other.
    state_.store((s & ~(kClosed | kInside)) + kNextGeneration, std::memory_order_seq_cst);
    if (sleepers_.load(std::memory_order_seq_cst) > 0) {
        keep_workers_off_caller();
        { std::lock_guard<std::mutex> lock(mutex_); }
        wake_.notify_all();
    }
    run_items(0, &body, first);
    spin_until([&] { return pending_.load(std::memory_order_acquire) == 0; });
    if (pending_.load(std::memory_order_acquire) != 0) {
        std::unique_lock<std::mutex> lock(mutex_);
        callerWaits_.store(true, std::memory_order_seq_cst);
        done_.wait(lock, [&] { return pending_.load(std::memory_order_seq_cst) == 0; });
        callerWaits_.store(false, std::memory_order_relaxed);
    }
}

void ThreadChoice::Recent::add(double frameMs) {
    ms[next] = frameMs;
    next = (next + 1) % kRecent;
    count = std::min(count + 1, kRecent);
}

double ThreadChoice::Recent::typical() const {
    if (count < kRecent) return count == 0 ? 0.0 : count == 1 ? ms[0] : 0.5 * (ms[0] + ms[1]);
    static_assert(kRecent == 3);
    return std::max(std::min(ms[0], ms[1]), std::min(std::max(ms[0], ms[1]), ms[2]));
}

bool ThreadChoice::alone(double gapMs) {
    const double poolMs = ms_[0].typical(), aloneMs = ms_[1].typical();
    const bool shortFrames = poolMs > 0.0 && poolMs < kShortMs;
    const bool chosen = shortFrames && aloneMs > 0.0 && aloneMs < kAloneShare * poolMs;
    bool alone = chosen;
    const bool burst = frame_ > 0 && gapMs > std::max(kBurstGapMs, kBurstGapShare * gapMs_);
    gapMs_ = frame_ > 0 ? 0.5 * (gapMs_ + gapMs) : gapMs;
    if (burst) lastBurst_ = frame_;
    const bool inBursts = lastBurst_ > 0 && frame_ - lastBurst_ <= kMostTryEvery;
    if (shortFrames) {
        if (short_ == nextTry_ && inBursts && !burst) ++nextTry_;  // due: waits for a burst
        // Tried alone as soon as frames are short, then from time to time the way not taken,
        // counted in short frames: a try that kept the way puts the next twice as far off, one
        // that changed it kTryEvery off.
        if (short_ == nextTry_) triedFrom_ = chosen;
        if (short_ == nextTry_ + kTryFrames) {
            tryEvery_ = chosen == triedFrom_ ? std::min<std::uint64_t>(2 * tryEvery_, kMostTryEvery)
                                             : kTryEvery;
            nextTry_ += tryEvery_;
        }
        if (aloneMs == 0.0)
            alone = true;
        else if (short_ >= nextTry_ && short_ < nextTry_ + kTryFrames)
            alone = !triedFrom_;
        ++short_;
    }
    switched_ = frame_ < 2 || alone != alone_ || burst;
    ++frame_;
    alone_ = alone;
    return alone;
}

void ThreadChoice::record(double ms) {
    // The first frame after a change pays for bringing the data over to the other way's cores,
    // the first two for allocating their memory and filling the caches, and the first of a burst
    // for waking the pool.
    if (switched_ || !(ms > 0.0)) return;
    ms_[alone_ ? 1 : 0].add(ms);
}

}  // namespace stone
