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
    shares_ = std::make_unique<Share[]>(std::size_t(threads));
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

void ThreadPool::drain(TaskRef job, int worker) {
    const int n = size();
    for (int k = 0; k < n; ++k) {  // its own share first, then the others' in turn
        Share& share = shares_[std::size_t((worker + k) % n)];
        for (;;) {
            const std::size_t i = share.next.fetch_add(1, std::memory_order_relaxed);
            if (i >= share.end) break;
            try {
                job(i, worker);
            } catch (...) {
                std::lock_guard lock(mutex_);
                if (!error_) error_ = std::current_exception();
                stop_handing_out();
            }
        }
    }
}

void ThreadPool::stop_handing_out() {
    for (int w = 0; w < size(); ++w) shares_[std::size_t(w)].next.store(shares_[std::size_t(w)].end, std::memory_order_relaxed);
}

void ThreadPool::run_worker(int worker) {
    std::uint64_t seen = 0;
    for (;;) {
        const TaskRef* job;
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
            if (stopping_) return;
            seen = generation_;
            job = job_;
        }
        drain(*job, worker);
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
        const std::size_t n = std::size_t(size());
        for (std::size_t w = 0; w < n; ++w) {
            shares_[w].next.store(count * w / n, std::memory_order_relaxed);
            shares_[w].end = count * (w + 1) / n;
        }
        error_ = nullptr;
        finished_ = 0;
        ++generation_;
    }
    wake_.notify_all();
    drain(fn, 0);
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
