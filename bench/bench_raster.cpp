// Single-threaded draw-path rates at 1920 x 1080: fill rate of screen-covering triangles and the
// rate of 100k small (about 10 pixel) triangles. Release builds only.
#include <benchmark/benchmark.h>

#include <vector>

#include <glm/vec2.hpp>

#include "pipeline/pipeline.hpp"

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

struct Frame {
    raster::Surface colour{width, height, raster::Format::R8G8B8A8_UNORM};
    raster::Surface depth{width, height, raster::Format::D32_FLOAT};
    pipeline::RenderTargets targets;
    pipeline::PipelineState state;
    pipeline::Renderer renderer;
    Frame() {
        targets.color[0] = &colour;
        targets.depth = &depth;
        state.viewport = pipeline::full_viewport(width, height);
        state.rasterizer.cull = raster::CullMode::None;
    }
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

void BM_FillRate(benchmark::State& st) {
    Frame f;
    const auto quads = fullscreen_layers(4);
    std::uint64_t pixels = 0;
    for (auto _ : st) {
        f.depth.clear(glm::vec4(1.0f));
        pixels += f.renderer.draw(FlatShader{}, std::span<const Vertex>(quads), f.state, f.targets).pixels_shaded;
    }
    st.counters["Mpixels/s"] = benchmark::Counter(double(pixels) / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FillRate)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SmallTriangles(benchmark::State& st) {
    Frame f;
    const auto tris = small_triangles(100000);
    std::uint64_t triangles = 0, pixels = 0;
    for (auto _ : st) {
        f.depth.clear(glm::vec4(1.0f));
        const auto s = f.renderer.draw(FlatShader{}, std::span<const Vertex>(tris), f.state, f.targets);
        triangles += s.rasterized;
        pixels += s.pixels_shaded;
    }
    st.counters["Mtriangles/s"] = benchmark::Counter(double(triangles) / 1e6, benchmark::Counter::kIsRate);
    st.counters["Mpixels/s"] = benchmark::Counter(double(pixels) / 1e6, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SmallTriangles)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
