// The sampler alone: samples per second (items_per_second; and "s/sample", in SI units: "25n" is
// 25 ns) per filter, format and address mode as the frame uses them: trilinear RGBA8 with wrap
// (the terrain's colour texture) and clamp (the normal map, the snowflake), bilinear R8 with
// clamp at level 0 (the domain stage's heightmap), bilinear RGBA8 at level 0 (the GUI's font
// atlas), point and linear comparisons on a 2048 x 2048 depth map (the shadow map, R32_FLOAT and
// D32_FLOAT), point loads of R32 and RGBA32F render targets (the blurs, the back buffer), and for
// the rest of the filter x format table point RGBA8 and R8 and bilinear RGBA32F.
//
// Each case runs twice: one lane (the name alone: glm vectors, what unit tests call) and the lane
// form over pipeline::Lanes<N> at the CPU's native width (the name with "/lanes:N":
// TextureView::Sample / SampleLevel / SampleCmpLevelZero on LaneVec<2, Lanes<N>>, compiled for
// that width's instruction set as the back end's kernels are). Where the lane form of a call does
// not exist yet it runs lane by lane, as a shader on lanes would. Each iteration runs 4096
// samples that walk rows of neighbouring "pixels" as a pixel stage would, so the texel caches
// behave as in a draw. Release builds only.
#include <benchmark/benchmark.h>

#include <cmath>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "pipeline/back_end.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/sampler.hpp"
#include "pipeline/texture.hpp"
#include "raster/surface.hpp"

using namespace tessera;
using pipeline::Filter;
using pipeline::Lanes;
using pipeline::TextureAddressMode;

namespace {

constexpr int rows = 64, columns = 64;
constexpr int query_count = rows * columns;

/// One sample's (or N lanes' of samples') coordinates and derivatives.
template <class F>
struct Query {
    pipeline::Vec2<F> uv, ddx, ddy;
};

/// rows x columns pixels whose footprint grows row by row from 2^lod_lo to 2^lod_hi texels of a
/// size x size level 0, the pixel axes turned by 0.3 rad against the texture's; uv starts at
/// `origin` (outside [0, 1] exercises the address modes).
std::vector<Query<float>> walk(int size, float lod_lo, float lod_hi, glm::vec2 origin) {
    std::vector<Query<float>> q;
    q.reserve(query_count);
    const float c = std::cos(0.3f), s = std::sin(0.3f);
    glm::vec2 row_start = origin;
    for (int r = 0; r < rows; ++r) {
        const float lod = lod_lo + (lod_hi - lod_lo) * float(r) / float(rows - 1);
        const float step = std::exp2(lod) / float(size);
        const glm::vec2 ddx(c * step, s * step), ddy(-s * step, c * step);
        glm::vec2 uv = row_start;
        for (int i = 0; i < columns; ++i, uv += ddx) q.push_back({uv, ddx, ddy});
        row_start += ddy;
    }
    return q;
}

/// The walk as six float arrays (uv, ddx, ddy by component), which the lane loops read N at a
/// time. Not an array of Query<Lanes<N>>: in baseline code a vector of 32 or 64 bytes is only
/// 16-byte aligned, while the AVX2 and AVX-512 code that reads it assumes its full alignment,
/// so lanes are loaded from floats inside that code, as the back end loads them.
struct Columns {
    std::vector<float> c[6];
    explicit Columns(const std::vector<Query<float>>& q) {
        for (const Query<float>& x : q) {
            const float v[6] = {x.uv.x, x.uv.y, x.ddx.x, x.ddx.y, x.ddy.x, x.ddy.y};
            for (int k = 0; k < 6; ++k) c[k].push_back(v[k]);
        }
    }
    std::size_t size() const { return c[0].size(); }
    /// Samples i .. i + N - 1.
    template <int N>
    Query<Lanes<N>> lanes(std::size_t i) const {
        Query<Lanes<N>> q;
        Lanes<N>* out[6] = {&q.uv.x, &q.uv.y, &q.ddx.x, &q.ddx.y, &q.ddy.x, &q.ddy.y};
        for (int k = 0; k < 6; ++k) std::memcpy(out[k], c[k].data() + i, sizeof(Lanes<N>));
        return q;
    }
};

/// Deterministic noise texels, so that the filter cannot be skipped for constant data.
std::uint32_t noise(std::uint32_t& state) {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
}

pipeline::Texture2D noise_texture(int size, int channels, bool mips) {
    std::vector<std::uint8_t> pixels(std::size_t(size) * std::size_t(size) * std::size_t(channels));
    std::uint32_t state = 1;
    for (std::uint8_t& p : pixels) p = std::uint8_t(noise(state));
    pipeline::Texture2D t(pixels, size, size, channels);
    if (mips) t.generate_mips();
    return t;
}

raster::Surface float_surface(int size, raster::Format format) {
    raster::Surface s(size, size, format);
    std::uint32_t state = 7;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const float v = float(noise(state) & 0xffff) / 65535.0f;
            s.store(x, y, glm::vec4(v, v * 0.5f, 0.25f, 1.0f));
        }
    }
    return s;
}

pipeline::SamplerState sampler(Filter filter, TextureAddressMode address) {
    pipeline::SamplerState s;
    s.filter = filter;
    s.address_u = s.address_v = address;
    return s;
}

/// x + y + z + w of a glm::vec4 or a LaneVec<4, Lanes<N>>.
template <class V>
auto sum4(const V& v) {
    return v.x + v.y + v.z + v.w;
}

/// Adds up `sample` over the queries (the sum keeps the samples from being optimised away).
template <class Sample>
float sum_samples(const std::vector<Query<float>>& queries, const Sample& sample) {
    float sum = 0.0f;
    for (const Query<float>& q : queries) sum += sample(q);
    return sum;
}
/// The same N lanes at a time.
template <int N, class Sample>
float sum_samples(const Columns& queries, const Sample& sample) {
    static_assert(columns % N == 0);
    Lanes<N> sum(0.0f);
    for (std::size_t i = 0; i < queries.size(); i += N) sum += sample(queries.lanes<N>(i));
    float total = 0.0f;
    for (int i = 0; i < N; ++i) total += sum[i];
    return total;
}

// The lane loops compiled for their widths' instruction sets, as the back end's kernels
// (pipeline/back_end.hpp): flatten inlines the sampler's lane code into them.
template <class Sample>
[[gnu::flatten]] float sum_lanes4(const Columns& q, const Sample& sample) {
    return sum_samples<4>(q, sample);
}
template <class Sample>
#if !defined(__SANITIZE_THREAD__)
[[gnu::target(TESSERA_LANES8_TARGET)]]
#endif
[[gnu::flatten]] float sum_lanes8(const Columns& q, const Sample& sample) {
    return sum_samples<8>(q, sample);
}
template <class Sample>
#if !defined(__SANITIZE_THREAD__)
[[gnu::target(TESSERA_LANES16_TARGET)]]
#endif
[[gnu::flatten]] float sum_lanes16(const Columns& q, const Sample& sample) {
    return sum_samples<16>(q, sample);
}

template <int N, class Sample>
void run_lanes(benchmark::State& st, const std::vector<Query<float>>& one, const Sample& sample) {
    const Columns q(one);
    for (auto _ : st) {
        float sum;
        if constexpr (N == 4) sum = sum_lanes4(q, sample);
        else if constexpr (N == 8) sum = sum_lanes8(q, sample);
        else sum = sum_lanes16(q, sample);
        benchmark::DoNotOptimize(sum);
    }
}

/// Runs `sample` (a generic callable of a Query<F>, F = float or Lanes<N>) over the queries,
/// one lane (lanes 1) or `lanes` at a time, and reports the rates.
template <class Sample>
void run(benchmark::State& st, int lanes, const std::vector<Query<float>>& queries, const Sample& sample) {
    switch (lanes) {
    case 4: run_lanes<4>(st, queries, sample); break;
    case 8: run_lanes<8>(st, queries, sample); break;
    case 16: run_lanes<16>(st, queries, sample); break;
    default:
        for (auto _ : st) benchmark::DoNotOptimize(sum_samples(queries, sample));
    }
    st.SetItemsProcessed(std::int64_t(st.iterations()) * std::int64_t(queries.size()));
    st.counters["s/sample"] = benchmark::Counter(double(queries.size()),
                                                 benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

/// SampleCmpLevelZero over F: one lane, or the lane form with every lane active.
template <class F>
F compare_level_zero(const pipeline::TextureView& v, const pipeline::SamplerState& s, const pipeline::Vec2<F>& uv, F ref) {
    if constexpr (std::is_same_v<F, float>) {
        return v.SampleCmpLevelZero(s, uv, ref);
    } else {  // every lane active
        return v.SampleCmpLevelZero(s, uv, ref, pipeline::LaneMask<F::size>::from_bits(~0u));
    }
}

/// Sample with the query's gradients (filters whose LOD comes from the derivatives).
template <class Tex>
auto sample_grad(const Tex& t, const pipeline::SamplerState& s) {
    return [&t, s](const auto& x) { return sum4(t.Sample(s, x.uv, x.ddx, x.ddy)); };
}
/// SampleLevel 0, all four channels (one-level reads: render targets, the font, the heightmap).
template <class Tex>
auto sample_level0(const Tex& t, const pipeline::SamplerState& s) {
    return [&t, s](const auto& x) { return sum4(t.SampleLevel(s, x.uv, 0.0f)); };
}

// ---------------------------------------------------------------------------------------------
// The cases. Each takes the lane count (1, or the native width) as its second argument.

/// The terrain's colour texture: 512 x 512 RGBA8, trilinear, wrap, uv in 2.6 .. 11 (repeated),
/// LODs 0.2 .. 4.7 (both levels of every blend taken).
void trilinear_rgba8_wrap(benchmark::State& st, int lanes) {
    const pipeline::Texture2D t = noise_texture(512, 4, true);
    run(st, lanes, walk(512, 0.2f, 4.7f, {2.6f, 3.1f}), sample_grad(t, sampler(Filter::Trilinear, TextureAddressMode::Wrap)));
}

/// The terrain's normal map: 256 x 256 RGBA8, trilinear, clamp, from magnified (LOD -1) up.
void trilinear_rgba8_clamp(benchmark::State& st, int lanes) {
    const pipeline::Texture2D t = noise_texture(256, 4, true);
    run(st, lanes, walk(256, -1.0f, 3.0f, {0.05f, 0.1f}), sample_grad(t, sampler(Filter::Trilinear, TextureAddressMode::Clamp)));
}

/// The domain stage's heightmap: 256 x 256 R8, bilinear, clamp, SampleLevel 0 (its x).
void bilinear_r8_clamp_level0(benchmark::State& st, int lanes) {
    const pipeline::Texture2D t = noise_texture(256, 1, false);
    const pipeline::SamplerState s = sampler(Filter::Linear, TextureAddressMode::Clamp);
    run(st, lanes, walk(256, -2.0f, 1.0f, {0.0f, 0.0f}), [&t, s](const auto& x) { return t.SampleLevel(s, x.uv, 0.0f).x; });
}

/// The GUI's font atlas: 512 x 64 RGBA8 (here 512 x 512), bilinear, clamp, SampleLevel 0, about
/// a texel per pixel.
void bilinear_rgba8_clamp_level0(benchmark::State& st, int lanes) {
    const pipeline::Texture2D t = noise_texture(512, 4, false);
    run(st, lanes, walk(512, 0.0f, 0.0f, {0.1f, 0.2f}), sample_level0(t, sampler(Filter::Linear, TextureAddressMode::Clamp)));
}

/// Point, clamp, SampleLevel 0 of a 512 x 512 RGBA8 texture at a texel per pixel.
void point_rgba8_clamp_level0(benchmark::State& st, int lanes) {
    const pipeline::Texture2D t = noise_texture(512, 4, false);
    run(st, lanes, walk(512, 0.0f, 0.0f, {-0.01f, 0.3f}), sample_level0(t, sampler(Filter::Point, TextureAddressMode::Clamp)));
}

/// Point, clamp, SampleLevel 0 of a 256 x 256 R8 texture at a texel per pixel.
void point_r8_clamp_level0(benchmark::State& st, int lanes) {
    const pipeline::Texture2D t = noise_texture(256, 1, false);
    run(st, lanes, walk(256, 0.0f, 0.0f, {-0.01f, 0.3f}), sample_level0(t, sampler(Filter::Point, TextureAddressMode::Clamp)));
}

/// Bilinear, clamp, SampleLevel 0 of a 1024 x 1024 RGBA32F render target at a texel per pixel.
void bilinear_rgba32f_clamp_level0(benchmark::State& st, int lanes) {
    const raster::Surface target = float_surface(1024, raster::Format::R32G32B32A32_FLOAT);
    const pipeline::TextureView v(target);
    run(st, lanes, walk(1024, 0.0f, 0.0f, {-0.01f, 0.3f}), sample_level0(v, sampler(Filter::Linear, TextureAddressMode::Clamp)));
}

/// The shadow map: 2048 x 2048, SampleCmpLevelZero with LESS; point (range(1) = 0) or the 2 x 2
/// PCF (1), on R32_FLOAT (range(0) = 0) or D32_FLOAT (1).
void compare_depth(benchmark::State& st, int lanes) {
    const raster::Surface map = float_surface(2048, st.range(0) ? raster::Format::D32_FLOAT : raster::Format::R32_FLOAT);
    pipeline::SamplerState s = sampler(st.range(1) ? Filter::ComparisonLinear : Filter::ComparisonPoint, TextureAddressMode::Clamp);
    s.comparison_func = pipeline::ComparisonFunc::Less;
    const pipeline::TextureView v(map);
    run(st, lanes, walk(2048, -1.0f, 1.0f, {0.1f, 0.2f}), [&v, s](const auto& x) {
        using F = std::decay_t<decltype(x.uv.x)>;
        return compare_level_zero<F>(v, s, x.uv, F(0.5f));
    });
}

/// The blurs' taps: point, clamp, SampleLevel 0 of a 1024 x 1024 render target, R32_FLOAT
/// (range(0) = 0) or R32G32B32A32_FLOAT (1), at about one texel per pixel.
void point_float(benchmark::State& st, int lanes) {
    const raster::Surface target =
        float_surface(1024, st.range(0) ? raster::Format::R32G32B32A32_FLOAT : raster::Format::R32_FLOAT);
    const pipeline::TextureView v(target);
    run(st, lanes, walk(1024, 0.0f, 0.0f, {-0.01f, 0.3f}), sample_level0(v, sampler(Filter::Point, TextureAddressMode::Clamp)));
}

/// Registers `name` (one lane) and `name/lanes:N` (the native width), each configured by
/// `configure` (arguments) and timed in real time.
template <class Configure>
void register_case(const std::string& name, void (*fn)(benchmark::State&, int), Configure configure) {
    __builtin_cpu_init();  // before static constructors have run it: the native width is asked here
    const int native = int(pipeline::native_lane_width());
    for (const int lanes : {1, native}) {
        const std::string full = lanes == 1 ? name : name + "/lanes:" + std::to_string(lanes);
        configure(benchmark::RegisterBenchmark(full.c_str(), fn, lanes)->UseRealTime());
    }
}

const bool registered = [] {
    const auto plain = [](benchmark::internal::Benchmark*) {};
    register_case("BM_SampleTrilinearRGBA8Wrap", trilinear_rgba8_wrap, plain);
    register_case("BM_SampleTrilinearRGBA8Clamp", trilinear_rgba8_clamp, plain);
    register_case("BM_SampleBilinearR8ClampLevel0", bilinear_r8_clamp_level0, plain);
    register_case("BM_SampleBilinearRGBA8ClampLevel0", bilinear_rgba8_clamp_level0, plain);
    register_case("BM_SampleBilinearRGBA32FClampLevel0", bilinear_rgba32f_clamp_level0, plain);
    register_case("BM_SamplePointRGBA8ClampLevel0", point_rgba8_clamp_level0, plain);
    register_case("BM_SamplePointR8ClampLevel0", point_r8_clamp_level0, plain);
    register_case("BM_SampleCmpDepth", compare_depth,
                  [](benchmark::internal::Benchmark* b) { b->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"d32", "linear"}); });
    register_case("BM_SamplePointFloat", point_float,
                  [](benchmark::internal::Benchmark* b) { b->Arg(0)->Arg(1)->ArgName("rgba32f"); });
    return true;
}();

}  // namespace
