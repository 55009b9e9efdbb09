// Thread pool: workers sleep on a condition variable between loops; items are claimed under the
// mutex (loops here have tens to hundreds of coarse items, so contention is negligible).
#include "thread_pool.h"

namespace stone {

ThreadPool::ThreadPool(int threads) {
    if (threads <= 0) threads = int(std::thread::hardware_concurrency());
    if (threads <= 0) threads = 1;
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { worker_loop(); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : workers_) t.join();
}

void ThreadPool::run_items() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (next_ < count_) {
        const int i = next_++;
        const std::function<void(int)>* body = body_;
        ++active_;
        lock.unlock();
        (*body)(i);
        lock.lock();
        --active_;
    }
    if (active_ == 0) done_.notify_all();
}

void ThreadPool::worker_loop() {
    unsigned seen = 0;
    for (;;) {
        {
            std::unique_lock<std::mutex> lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
        }
        run_items();
    }
}

void ThreadPool::parallel_for(int count, const std::function<void(int)>& body) {
    if (count <= 0) return;
    if (workers_.empty() || count == 1) {
        for (int i = 0; i < count; ++i) body(i);
        return;
    }
    {
        std::lock_guard<std::mutex> lock(mutex_);
        body_ = &body;
        count_ = count;
        next_ = 0;
        ++generation_;
    }
    wake_.notify_all();
    run_items();
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return next_ >= count_ && active_ == 0; });
    body_ = nullptr;
}

}  // namespace stone
