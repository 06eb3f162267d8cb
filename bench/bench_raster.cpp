// Draw-path rates at 1920 x 1080 with 1 and 2 threads (the benchmark's argument): fill rate of
// screen-covering flat and textured triangles, 100k small (about 10 pixel) triangles, and a
// depth-only pass. Release builds only; scripts/bench.sh prints the table with the ratios.
#include <benchmark/benchmark.h>

#include <vector>

#include <glm/vec2.hpp>

#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "allocation_counter.hpp"
#include "bench_targets.hpp"

using namespace tessera;

namespace {

constexpr int width = 1920, height = 1080;

struct Vertex {
    glm::vec4 position;
    glm::vec4 colour;
};

struct FlatShader {
    Vertex vertex(const Vertex& v) const { return v; }
    glm::vec4 pixel(const Vertex& in) const { return in.colour; }
};

/// The same with a trilinearly filtered, repeated 256 x 256 texture, its mip level from the
/// quad's derivatives.
struct TexturedShader {
    struct Out {
        glm::vec4 position;
        glm::vec2 uv;
    };
    pipeline::TextureView texture;
    pipeline::SamplerState sampler;
    Out vertex(const Vertex& v) const { return {v.position, glm::vec2(v.position.x, -v.position.y) * 4.0f}; }
    glm::vec4 pixel(const Out& in, const pipeline::PixelContext<Out>& q) const {
        return pipeline::Sample(texture, sampler, in.uv, q.ddx(&Out::uv), q.ddy(&Out::uv));
    }
};

/// Depth only: no pixel stage.
struct DepthOnlyShader {
    Vertex vertex(const Vertex& v) const { return v; }
};

pipeline::Texture2D checker_texture() {
    std::vector<std::uint8_t> texels(256 * 256 * 4);
    for (int y = 0; y < 256; ++y) {
        for (int x = 0; x < 256; ++x) {
            const std::uint8_t c = ((x / 16 + y / 16) & 1) ? 230 : 40;
            std::uint8_t* t = &texels[std::size_t(y * 256 + x) * 4];
            t[0] = c;
            t[1] = std::uint8_t(x);
            t[2] = std::uint8_t(y);
            t[3] = 255;
        }
    }
    pipeline::Texture2D texture(texels, 256, 256, 4);
    texture.generate_mips();
    return texture;
}

struct Frame : bench::BenchTargets {
    explicit Frame(int threads) : BenchTargets(width, height, raster::Format::R8G8B8A8_UNORM, threads) {}
};

/// A full-screen quad per layer, nearer layers drawn last so that every pixel is shaded.
std::vector<Vertex> fullscreen_layers(int layers) {
    std::vector<Vertex> v;
    for (int i = 0; i < layers; ++i) {
        const float z = 0.9f - 0.1f * float(i);
        const glm::vec4 c(0.2f * float(i), 0.5f, 0.7f, 1.0f);
        for (glm::vec2 p : {glm::vec2(-1, -1), glm::vec2(-1, 1), glm::vec2(1, 1), glm::vec2(-1, -1), glm::vec2(1, 1),
                            glm::vec2(1, -1)}) {
            v.push_back({{p.x, p.y, z, 1.0f}, c});
        }
    }
    return v;
}

/// 100k right triangles with legs of 4.5 pixels (about 10 pixels each) on a grid over the screen.
std::vector<Vertex> small_triangles(int count) {
    std::vector<Vertex> v;
    const int columns = 400;
    for (int i = 0; i < count; ++i) {
        const float x = 4.8f * float(i % columns) + 0.3f, y = 4.8f * float((i / columns) % 225) + 0.2f;
        const auto clip = [](float px, float py) {
            return glm::vec4(px / (0.5f * width) - 1.0f, 1.0f - py / (0.5f * height), 0.5f, 1.0f);
        };
        const glm::vec4 c(float(i % 7) / 7.0f, 0.4f, 0.6f, 1.0f);
        v.push_back({clip(x, y), c});
        v.push_back({clip(x + 4.5f, y), c});
        v.push_back({clip(x, y + 4.5f), c});
    }
    return v;
}

/// Reports the rates and the allocations of a steady-state iteration.
template <class Run>
void measure(benchmark::State& st, Run&& run) {
    std::uint64_t pixels = 0, triangles = 0, allocations = 0;
    run();  // warm-up: arenas reach their steady size
    for (auto _ : st) {
        const std::uint64_t before = bench::allocation_count();
        const pipeline::DrawStats s = run();
        allocations += bench::allocation_count() - before;
        pixels += s.pixels_shaded;
        triangles += s.rasterized;
    }
    st.counters["Mpixels/s"] = benchmark::Counter(double(pixels) / 1e6, benchmark::Counter::kIsRate);
    st.counters["Mtriangles/s"] = benchmark::Counter(double(triangles) / 1e6, benchmark::Counter::kIsRate);
    st.counters["allocs/iter"] = benchmark::Counter(double(allocations), benchmark::Counter::kAvgIterations);
}

void BM_FillFlat(benchmark::State& st) {
    Frame f(int(st.range(0)));
    const auto quads = fullscreen_layers(4);
    measure(st, [&] {
        f.depth.clear(glm::vec4(1.0f));
        return f.renderer.draw(FlatShader{}, std::span<const Vertex>(quads), f.state, f.targets);
    });
}
BENCHMARK(BM_FillFlat)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FillTextured(benchmark::State& st) {
    Frame f(int(st.range(0)));
    const auto quads = fullscreen_layers(2);
    const pipeline::Texture2D texture = checker_texture();
    TexturedShader shader;
    shader.texture = texture;
    shader.sampler.filter = pipeline::Filter::Trilinear;
    measure(st, [&] {
        f.depth.clear(glm::vec4(1.0f));
        return f.renderer.draw(shader, std::span<const Vertex>(quads), f.state, f.targets);
    });
}
BENCHMARK(BM_FillTextured)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SmallTriangles(benchmark::State& st) {
    Frame f(int(st.range(0)));
    const auto tris = small_triangles(100000);
    measure(st, [&] {
        f.depth.clear(glm::vec4(1.0f));
        return f.renderer.draw(FlatShader{}, std::span<const Vertex>(tris), f.state, f.targets);
    });
}
BENCHMARK(BM_SmallTriangles)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_DepthOnly(benchmark::State& st) {
    Frame f(int(st.range(0)));
    const auto quads = fullscreen_layers(4);
    f.targets.color[0] = nullptr;
    measure(st, [&] {
        f.depth.clear(glm::vec4(1.0f));
        return f.renderer.draw(DepthOnlyShader{}, std::span<const Vertex>(quads), f.state, f.targets);
    });
}
BENCHMARK(BM_DepthOnly)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
