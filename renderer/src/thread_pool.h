// A fixed set of worker threads that run one parallel loop at a time. Internal to the renderer.
#pragma once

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

    // Calls body(i) for every i in [0, count), items handed out dynamically; returns when all are
    // done. body must not throw.
    void parallel_for(int count, const std::function<void(int)>& body);

  private:
    void worker_loop();
    void run_items();

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::condition_variable done_;
    const std::function<void(int)>* body_ = nullptr;
    int count_ = 0;
    int next_ = 0;
    int active_ = 0;
    unsigned generation_ = 0;
    bool stopping_ = false;
};

}  // namespace stone
