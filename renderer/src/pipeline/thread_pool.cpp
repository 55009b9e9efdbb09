// Thread pool: workers spin briefly, then sleep on a condition variable between loops; items are
// claimed under the mutex, each thread from its own run first.
#include "thread_pool.h"

#include <algorithm>
#include <chrono>
#include <numeric>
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
    runs_.resize(std::size_t(threads));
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

void ThreadPool::run_items(int self, unsigned generation, std::unique_lock<std::mutex>& lock) {
    const int n = int(runs_.size());
    // A worker that woke late must not take items of the loop after its own.
    while (generation_ == generation) {
        // Own run from its front; then the others' from their backs, which leaves their owners
        // the items they had last time.
        int i = -1;
        for (int k = 0; k < n && i < 0; ++k) {
            Run& r = runs_[std::size_t((self + k) % n)];
            if (r.next < r.end) i = order_[std::size_t(k == 0 ? r.next++ : --r.end)];
        }
        if (i < 0) break;
        const std::function<void(int, int)>* body = body_;
        activeNow_.store(++active_, std::memory_order_relaxed);
        lock.unlock();
        (*body)(i, self);
        lock.lock();
        activeNow_.store(--active_, std::memory_order_release);
    }
    if (active_ == 0) done_.notify_all();
}

void ThreadPool::worker_loop(int self) {
    unsigned seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        lock.unlock();
        spin_until([&] { return published_.load(std::memory_order_acquire) != seen; });
        lock.lock();
        wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
        if (stopping_) return;
        seen = generation_;
        run_items(self, seen, lock);
    }
}

void ThreadPool::parallel_for(int count, const std::function<void(int, int)>& body,
                              const std::vector<float>* cost) {
    if (count <= 0) return;
    if (workers_.empty() || count == 1) {
        for (int i = 0; i < count; ++i) body(i, 0);
        return;
    }
    std::unique_lock<std::mutex> lock(mutex_);
    const int n = int(runs_.size());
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
            runs_[std::size_t(k)] = {first, item};
        }
    } else {
        for (int k = 0; k < n; ++k)
            runs_[std::size_t(k)] = {int(std::int64_t(count) * k / n),
                                     int(std::int64_t(count) * (k + 1) / n)};
    }
    order_.resize(std::size_t(count));
    std::iota(order_.begin(), order_.end(), 0);
    if (total > 0.0)
        for (const Run& r : runs_) {
            const auto first = order_.begin() + r.next, last = order_.begin() + r.end;
            const auto dearest = std::max_element(first, last, [&](int a, int b) {
                return (*cost)[std::size_t(a)] < (*cost)[std::size_t(b)];
            });
            if (dearest != last) std::rotate(first, dearest, dearest + 1);
        }
    body_ = &body;
    const unsigned generation = ++generation_;
    published_.store(generation_, std::memory_order_release);
    wake_.notify_all();
    run_items(0, generation, lock);
    lock.unlock();
    spin_until([&] { return activeNow_.load(std::memory_order_acquire) == 0; });
    lock.lock();
    done_.wait(lock, [&] { return active_ == 0; });
    body_ = nullptr;
}

}  // namespace stone
