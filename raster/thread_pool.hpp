// A small pool of worker threads that lives as long as its renderer: parallel_for gives each
// thread a contiguous share of the indices and lets threads that finish take from the others,
// and the caller works too. Work is split into pieces whose results do not
// depend on which thread ran them, which is what keeps frames bit-identical for any count.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace tessera::raster {

/// A non-owning reference to a callable (std::function would allocate for large captures).
class TaskRef {
public:
    /// Refers to f, which must outlive the TaskRef; implicit, so a lambda passes as a TaskRef.
    template <class F>
    TaskRef(const F& f) : object_(&f), call_([](const void* o, std::size_t i, int w) { (*static_cast<const F*>(o))(i, w); }) {}
    /// Calls f(index, worker).
    void operator()(std::size_t index, int worker) const { call_(object_, index, worker); }

private:
    const void* object_;
    void (*call_)(const void*, std::size_t, int);
};

/// The renderer's worker threads: size() - 1 threads that sleep between parallel_for calls,
/// plus the calling thread.
class ThreadPool {
public:
    /// threads: how many run a parallel_for, the caller included; 0 means the hardware's
    /// concurrency. Throws std::invalid_argument for a negative or absurd count.
    explicit ThreadPool(int threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return int(workers_.size()) + 1; }  ///< threads, the caller included

    /// Calls fn(index, worker) for every index in [0, count), worker in [0, size()), and returns
    /// when all are done. The first exception thrown by fn is rethrown here.
    void parallel_for(std::size_t count, TaskRef fn);

private:
    void run_worker(int worker);
    void drain(TaskRef job, int worker);
    void stop_handing_out();

    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    const TaskRef* job_ = nullptr;
    /// Each thread's share of a parallel_for's indices: a contiguous range it runs first, from
    /// the front, and that the others take from (also from the front) once theirs is done. The
    /// same thread gets the same indices draw after draw (the same tiles, whose target memory
    /// then stays in its cache) while the work still balances.
    struct alignas(64) Share {
        std::atomic<std::size_t> next{0};
        std::size_t end = 0;
    };
    std::unique_ptr<Share[]> shares_;
    std::size_t finished_ = 0;  ///< workers done with the current generation
    std::uint64_t generation_ = 0;
    bool stopping_ = false;
    std::exception_ptr error_;
};

}  // namespace tessera::raster
