// How far apart the machine's first two CPUs are: the one-way latency of a cache line passed
// between a thread on CPU 0 and one on CPU 1. Every 2-thread figure depends on it. On this
// project's 2-vCPU virtual machines the hypervisor places the two vCPUs now close together
// (about 50 ns) and now on distant cores (about 180-250 ns), and moves them within minutes; at
// the distant placement the frame's second thread gains about 10% less (docs/benchmarks.md).
// scripts/bench-scaling.sh and scripts/bench-vs-llvmpipe.sh print it beside their rounds.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <thread>

#include <pthread.h>
#include <sched.h>

namespace {

bool pin_to(int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    return pthread_setaffinity_np(pthread_self(), sizeof set, &set) == 0;
}

/// Ping-pong on one atomic: CPU 0 writes an odd value, CPU 1 answers with the next even one.
void BM_CoreToCoreLatency(benchmark::State& st) {
    if (std::thread::hardware_concurrency() < 2) {
        st.SkipWithError("needs two CPUs");
        return;
    }
    constexpr long hops_per_iteration = 2 * 1000;
    alignas(64) std::atomic<long> ball{0};
    std::atomic<bool> pinned{true}, stop{false};
    std::thread partner([&] {
        if (!pin_to(1)) pinned = false;
        for (long seen = 0;;) {
            long v;
            while (((v = ball.load(std::memory_order_acquire)) == seen || (v & 1) == 0) &&
                   !stop.load(std::memory_order_relaxed)) {
            }
            if (stop.load(std::memory_order_relaxed)) return;
            seen = v + 1;
            ball.store(seen, std::memory_order_release);
        }
    });
    if (!pin_to(0)) pinned = false;
    long value = 0;
    const auto start = std::chrono::steady_clock::now();
    for (auto _ : st) {
        for (long i = 0; i < hops_per_iteration / 2; ++i) {
            ball.store(++value, std::memory_order_release);
            ++value;
            while (ball.load(std::memory_order_acquire) != value) {
            }
        }
    }
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    stop = true;
    partner.join();
    if (!pinned) st.SkipWithError("could not pin threads to CPUs 0 and 1");
    st.counters["one_way_ns"] = ns / (double(st.iterations()) * hops_per_iteration);
}

}  // namespace

BENCHMARK(BM_CoreToCoreLatency)->UseRealTime()->MinTime(0.05);
