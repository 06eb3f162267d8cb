#include "raster/thread_pool.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tessera::raster {

namespace {
constexpr int max_threads = 256;
}

ThreadPool::ThreadPool(int threads) {
    if (threads < 0 || threads > max_threads) {
        throw std::invalid_argument("thread count " + std::to_string(threads) + ": must be 0 (all cores) to " +
                                    std::to_string(max_threads));
    }
    if (threads == 0) threads = std::max(1, int(std::thread::hardware_concurrency()));
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this, i] { run_worker(i); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
}

void ThreadPool::drain(TaskRef job, std::size_t count, int worker) {
    for (;;) {
        const std::size_t i = next_.fetch_add(1, std::memory_order_relaxed);
        if (i >= count) return;
        try {
            job(i, worker);
        } catch (...) {
            std::lock_guard lock(mutex_);
            if (!error_) error_ = std::current_exception();
            next_.store(count, std::memory_order_relaxed);  // stop handing out work
        }
    }
}

void ThreadPool::run_worker(int worker) {
    std::uint64_t seen = 0;
    for (;;) {
        const TaskRef* job;
        std::size_t count;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
            job = job_;
            count = count_;
        }
        drain(*job, count, worker);
        {
            std::lock_guard lock(mutex_);
            // Every worker reports every generation, so none can still be in an old job when the
            // next one starts.
            if (++finished_ == workers_.size()) done_.notify_all();
        }
    }
}

void ThreadPool::parallel_for(std::size_t count, TaskRef fn) {
    if (count == 0) return;
    if (workers_.empty() || count == 1) {
        for (std::size_t i = 0; i < count; ++i) fn(i, 0);
        return;
    }
    {
        std::lock_guard lock(mutex_);
        job_ = &fn;
        count_ = count;
        next_.store(0, std::memory_order_relaxed);
        error_ = nullptr;
        finished_ = 0;
        ++generation_;
    }
    wake_.notify_all();
    drain(fn, count, 0);
    std::exception_ptr error;
    {
        std::unique_lock lock(mutex_);
        done_.wait(lock, [&] { return finished_ == workers_.size(); });
        job_ = nullptr;
        error = error_;
    }
    if (error) std::rethrow_exception(error);
}

}  // namespace tessera::raster
