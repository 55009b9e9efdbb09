// Thread pool: workers spin briefly, then sleep on a condition variable between loops; items are
// claimed by compare-and-swap on each thread's run, its own first.
#include "thread_pool.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <utility>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace stone {

namespace {

constexpr int kSpinMicroseconds = 50;

}  // namespace

template <typename Done>
void ThreadPool::spin_until(Done done) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 1; !done(); ++i) {
#if defined(__SSE2__)
        _mm_pause();
#endif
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
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        published_.fetch_add(1, std::memory_order_release);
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
    if (done > 0 && pending_.fetch_sub(done, std::memory_order_acq_rel) == done) {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.notify_all();
    }
}

void ThreadPool::worker_loop(int self) {
    unsigned seen = 0;
    for (;;) {
        spin_until([&] { return published_.load(std::memory_order_acquire) != seen; });
        const std::function<void(int, int)>* body = nullptr;
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
            body = body_;
            // Joined under the mutex, which the caller holds while it sets a loop's runs.
            inLoop_.fetch_add(1, std::memory_order_relaxed);
        }
        run_items(self, body);
        inLoop_.fetch_sub(1, std::memory_order_release);
    }
}

void ThreadPool::parallel_for(int count, const std::function<void(int, int)>& body,
                              const std::vector<float>* cost) {
    if (count <= 0) return;
    if (workers_.empty() || count == 1) {
        for (int i = 0; i < count; ++i) body(i, 0);
        return;
    }
    // A worker still inside the last loop (finding its runs empty) must leave before they are
    // set for this one: it would take this loop's items for the last one's body. Waited for
    // without the mutex (that worker may want it to wake a caller), then checked under it (no
    // worker joins without it).
    std::unique_lock<std::mutex> lock(mutex_, std::defer_lock);
    for (;;) {
        while (inLoop_.load(std::memory_order_acquire) != 0) std::this_thread::yield();
        lock.lock();
        if (inLoop_.load(std::memory_order_acquire) == 0) break;
        lock.unlock();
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
    ++generation_;
    published_.store(generation_, std::memory_order_release);
    lock.unlock();
    wake_.notify_all();
    run_items(0, &body, first);
    spin_until([&] { return pending_.load(std::memory_order_acquire) == 0; });
    lock.lock();
    done_.wait(lock, [&] { return pending_.load(std::memory_order_acquire) == 0; });
    body_ = nullptr;
}

bool ThreadChoice::alone() {
    const bool shortFrames = ms_[0] > 0.0 && ms_[0] < kShortMs;
    bool alone = shortFrames && ms_[1] > 0.0 && ms_[1] < kAloneShare * ms_[0];
    // Tried alone as soon as frames are short, then every kTryEvery frames the way not taken.
    if (shortFrames && (ms_[1] == 0.0 || frame_ % kTryEvery < kTryFrames)) alone = !alone;
    switched_ = frame_ < 2 || alone != alone_;
    ++frame_;
    alone_ = alone;
    return alone;
}

void ThreadChoice::record(double ms) {
    // The first frame after a change pays for bringing the data over to the other way's cores,
    // and the first two for allocating their memory and filling the caches.
    if (switched_ || !(ms > 0.0)) return;
    double& recent = ms_[alone_ ? 1 : 0];
    recent = recent > 0.0 ? 0.5 * (recent + ms) : ms;
}

}  // namespace stone
