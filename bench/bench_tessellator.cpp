// Tessellator throughput: patches per second and domain points per second for integer quad
// patches with all factors 2, 16 and 64 (the terrain uses 2 and 16), reusing one output so
// that the steady state allocates nothing; and the same patches through a TessellationCache that
// holds their pattern (what the front end does). Single-threaded. Release builds only.
#include <benchmark/benchmark.h>

#include <vector>

#include "pipeline/tessellator.hpp"

using namespace tessera::pipeline;

namespace {

void quad_integer(benchmark::State& state, OutputTopology topology) {
    const auto factor = static_cast<float>(state.range(0));
    const std::vector<float> outer(4, factor), inner(2, factor);
    TessellatorOutput out;
    tessellate(Domain::Quad, Partitioning::Integer, topology, outer, inner, out);  // warm capacity
    const auto points_per_patch = static_cast<double>(out.points.size());
    for (auto _ : state) {
        tessellate(Domain::Quad, Partitioning::Integer, topology, outer, inner, out);
        benchmark::DoNotOptimize(out.points.data());
        benchmark::DoNotOptimize(out.indices.data());
        benchmark::ClobberMemory();
    }
    const auto patches = static_cast<double>(state.iterations());
    state.counters["patches/s"] = benchmark::Counter(patches, benchmark::Counter::kIsRate);
    state.counters["points/s"] =
        benchmark::Counter(patches * points_per_patch, benchmark::Counter::kIsRate);
}

// The factors alternate between two sets that round to the same pattern (a stored pattern found).
void BM_TessellationCacheHit(benchmark::State& state) {
    const auto factor = static_cast<float>(state.range(0));
    const std::vector<float> outer(4, factor), inner(2, factor);
    const std::vector<float> outer_up(4, factor - 0.5f), inner_up(2, factor - 0.5f);  // ceil: the same
    TessellationCache cache;
    TessellatorOutput scratch;
    const auto points_per_patch = static_cast<double>(
        cache.tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, outer, inner, scratch)
            .points.size());
    bool up = false;
    for (auto _ : state) {
        const TessellatorOutput& out = cache.tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
                                                        up ? outer_up : outer, up ? inner_up : inner, scratch);
        benchmark::DoNotOptimize(out.points.data());
        up = !up;
    }
    const auto patches = static_cast<double>(state.iterations());
    state.counters["patches/s"] = benchmark::Counter(patches, benchmark::Counter::kIsRate);
    state.counters["points/s"] = benchmark::Counter(patches * points_per_patch, benchmark::Counter::kIsRate);
}

void BM_TessellateQuadIntegerTriangles(benchmark::State& state) {
    quad_integer(state, OutputTopology::TriangleCW);
}
void BM_TessellateQuadIntegerPoints(benchmark::State& state) {
    quad_integer(state, OutputTopology::Point);
}

}  // namespace

BENCHMARK(BM_TessellateQuadIntegerTriangles)->Arg(2)->Arg(16)->Arg(64);
BENCHMARK(BM_TessellateQuadIntegerPoints)->Arg(2)->Arg(16)->Arg(64);
BENCHMARK(BM_TessellationCacheHit)->Arg(2)->Arg(16)->Arg(64);
