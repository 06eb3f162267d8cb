// The sampler alone: ns per sample (the "s/sample" counter, in SI units: "25n" is 25 ns) for the
// samples the terrain frame takes: trilinear RGBA8 with wrap (the colour texture) and clamp (the
// normal map), bilinear R8 with clamp at level 0 (the domain stage's heightmap), point and linear
// comparisons on a 2048 x 2048 depth map (the shadow map, R32_FLOAT and D32_FLOAT), and point
// loads of R32 and RGBA32F render targets (the blurs). Each iteration runs 4096 samples that
// walk rows of neighbouring "pixels" as a pixel stage would, so the texel caches behave as in a
// draw. Release builds only.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "pipeline/sampler.hpp"
#include "pipeline/texture.hpp"
#include "raster/surface.hpp"

using namespace tessera;

namespace {

constexpr int rows = 64, columns = 64;
constexpr int query_count = rows * columns;

struct Query {
    glm::vec2 uv, ddx, ddy;
};

/// rows x columns pixels whose footprint grows row by row from 2^lod_lo to 2^lod_hi texels of a
/// size x size level 0, the pixel axes turned by 0.3 rad against the texture's; uv starts at
/// `origin` (outside [0, 1] exercises the address modes).
std::vector<Query> walk(int size, float lod_lo, float lod_hi, glm::vec2 origin) {
    std::vector<Query> q;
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

/// Deterministic noise texels, so that the filter cannot be skipped for constant data.
std::uint32_t noise(std::uint32_t& state) {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
}

pipeline::Texture2D rgba8_texture(int size) {
    std::vector<std::uint8_t> pixels(std::size_t(size) * std::size_t(size) * 4);
    std::uint32_t state = 1;
    for (std::uint8_t& p : pixels) p = std::uint8_t(noise(state));
    pipeline::Texture2D t(pixels, size, size, 4);
    t.generate_mips();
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

pipeline::SamplerState sampler(pipeline::Filter filter, pipeline::TextureAddressMode address) {
    pipeline::SamplerState s;
    s.filter = filter;
    s.address_u = s.address_v = address;
    return s;
}

template <class Sample>
void run(benchmark::State& st, const std::vector<Query>& queries, Sample&& sample) {
    for (auto _ : st) {
        float sum = 0.0f;
        for (const Query& q : queries) sum += sample(q);
        benchmark::DoNotOptimize(sum);
    }
    st.counters["s/sample"] = benchmark::Counter(double(queries.size()),
                                                 benchmark::Counter::kIsIterationInvariantRate |
                                                     benchmark::Counter::kInvert);
}

float sum4(const glm::vec4& v) { return v.x + v.y + v.z + v.w; }

/// The terrain's colour texture: 512 x 512 RGBA8, trilinear, wrap, uv in 2.6 .. 11 (repeated),
/// LODs 0.2 .. 4.7 (both levels of every blend taken).
void BM_SampleTrilinearRGBA8Wrap(benchmark::State& st) {
    const pipeline::Texture2D t = rgba8_texture(512);
    const pipeline::SamplerState s = sampler(pipeline::Filter::Trilinear, pipeline::TextureAddressMode::Wrap);
    const std::vector<Query> q = walk(512, 0.2f, 4.7f, {2.6f, 3.1f});
    run(st, q, [&](const Query& x) { return sum4(t.Sample(s, x.uv, x.ddx, x.ddy)); });
}
BENCHMARK(BM_SampleTrilinearRGBA8Wrap)->UseRealTime();

/// The terrain's normal map: 256 x 256 RGBA8, trilinear, clamp, from magnified (LOD -1) up.
void BM_SampleTrilinearRGBA8Clamp(benchmark::State& st) {
    const pipeline::Texture2D t = rgba8_texture(256);
    const pipeline::SamplerState s = sampler(pipeline::Filter::Trilinear, pipeline::TextureAddressMode::Clamp);
    const std::vector<Query> q = walk(256, -1.0f, 3.0f, {0.05f, 0.1f});
    run(st, q, [&](const Query& x) { return sum4(t.Sample(s, x.uv, x.ddx, x.ddy)); });
}
BENCHMARK(BM_SampleTrilinearRGBA8Clamp)->UseRealTime();

/// The domain stage's heightmap: 256 x 256 R8, bilinear, clamp, SampleLevel 0.
void BM_SampleBilinearR8ClampLevel0(benchmark::State& st) {
    std::vector<std::uint8_t> pixels(256 * 256);
    std::uint32_t state = 3;
    for (std::uint8_t& p : pixels) p = std::uint8_t(noise(state));
    const pipeline::Texture2D t(pixels, 256, 256, 1);
    const pipeline::SamplerState s = sampler(pipeline::Filter::Linear, pipeline::TextureAddressMode::Clamp);
    const std::vector<Query> q = walk(256, -2.0f, 1.0f, {0.0f, 0.0f});
    run(st, q, [&](const Query& x) { return t.SampleLevel(s, x.uv, 0.0f).x; });
}
BENCHMARK(BM_SampleBilinearR8ClampLevel0)->UseRealTime();

/// The shadow map: 2048 x 2048, SampleCmpLevelZero with LESS; point (range(1) = 0) or the 2 x 2
/// PCF (1), on R32_FLOAT (range(0) = 0) or D32_FLOAT (1).
void BM_SampleCmpDepth(benchmark::State& st) {
    const raster::Surface map =
        float_surface(2048, st.range(0) ? raster::Format::D32_FLOAT : raster::Format::R32_FLOAT);
    pipeline::SamplerState s = sampler(st.range(1) ? pipeline::Filter::ComparisonLinear : pipeline::Filter::ComparisonPoint,
                                       pipeline::TextureAddressMode::Clamp);
    s.comparison_func = pipeline::ComparisonFunc::Less;
    const pipeline::TextureView v(map);
    const std::vector<Query> q = walk(2048, -1.0f, 1.0f, {0.1f, 0.2f});
    run(st, q, [&](const Query& x) { return v.SampleCmpLevelZero(s, x.uv, 0.5f); });
}
BENCHMARK(BM_SampleCmpDepth)->ArgsProduct({{0, 1}, {0, 1}})->ArgNames({"d32", "linear"})->UseRealTime();

/// The blurs' taps: point, clamp, SampleLevel 0 of a 1024 x 1024 render target, R32_FLOAT
/// (range(0) = 0) or R32G32B32A32_FLOAT (1), at about one texel per pixel.
void BM_SamplePointFloat(benchmark::State& st) {
    const raster::Surface target =
        float_surface(1024, st.range(0) ? raster::Format::R32G32B32A32_FLOAT : raster::Format::R32_FLOAT);
    const pipeline::SamplerState s = sampler(pipeline::Filter::Point, pipeline::TextureAddressMode::Clamp);
    const pipeline::TextureView v(target);
    const std::vector<Query> q = walk(1024, 0.0f, 0.0f, {-0.01f, 0.3f});
    run(st, q, [&](const Query& x) { return sum4(v.SampleLevel(s, x.uv, 0.0f)); });
}
BENCHMARK(BM_SamplePointFloat)->Arg(0)->Arg(1)->ArgName("rgba32f")->UseRealTime();

}  // namespace
