// The tiled, multithreaded renderer gives the same bytes for any thread count and tile size.
#include <catch2/catch.hpp>

#include <cstring>
#include <random>
#include <vector>

#include <glm/common.hpp>

#include "pipeline/pipeline.hpp"

using namespace tessera;

namespace {

struct BusyVertex {
    glm::vec4 position;
    glm::vec4 colour;
    float cut;  // discards where its interpolated value is negative
};

struct BusyShader {
    BusyVertex vertex(const BusyVertex& v) const { return v; }
    std::optional<glm::vec4> pixel(const BusyVertex& in) const {
        if (in.cut < 0.0f) return std::nullopt;
        return in.colour;
    }
};

/// Points become small crossed quads: front-end work in the geometry stage.
struct Sparkles {
    static constexpr int max_vertex_count = 4;
    BusyVertex vertex(const BusyVertex& v) const { return v; }
    void geometry(const std::array<BusyVertex, 1>& p, pipeline::TriangleStream<BusyVertex>& out) const {
        const float s = 0.03f * p[0].position.w;
        for (glm::vec2 d : {glm::vec2(-s, s), glm::vec2(s, s), glm::vec2(-s, -s), glm::vec2(s, -s)}) {
            BusyVertex v = p[0];
            v.position += glm::vec4(d, 0.0f, 0.0f);
            out.Append(v);
        }
    }
    glm::vec4 pixel(const BusyVertex& in) const { return in.colour; }
};

std::vector<BusyVertex> busy_triangles(int count, std::uint32_t seed) {
    std::mt19937 rng(seed);
    // Triangles of up to a fifth of the target across, some reaching past its edges and the
    // near plane (z < 0), with distinct w.
    std::uniform_real_distribution<float> centre(-1.2f, 1.2f), offset(-0.2f, 0.2f), z(-0.05f, 0.95f), w(0.5f, 3.0f),
        c(0.0f, 1.0f), cut(-0.5f, 1.0f);
    std::vector<BusyVertex> v;
    for (int i = 0; i < count; ++i) {
        const glm::vec2 m(centre(rng), centre(rng));
        for (int k = 0; k < 3; ++k) {
            const float ww = w(rng);
            v.push_back({{(m.x + offset(rng)) * ww, (m.y + offset(rng)) * ww, z(rng) * ww, ww},
                         {c(rng), c(rng), c(rng), c(rng)},
                         cut(rng)});
        }
    }
    return v;
}

std::vector<std::byte> render(int threads, int tile_size) {
    const int width = 203, height = 157;  // not a multiple of any tile size
    raster::Surface colour(width, height, raster::Format::R8G8B8A8_UNORM);
    raster::Surface hdr(width, height, raster::Format::R32G32B32A32_FLOAT);
    raster::Surface depth(width, height, raster::Format::D32_FLOAT);
    colour.clear({0.1f, 0.2f, 0.3f, 1.0f});
    hdr.clear(glm::vec4(0.0f));
    depth.clear(glm::vec4(1.0f));
    pipeline::RenderTargets targets;
    targets.color[0] = &colour;
    targets.depth = &depth;
    pipeline::PipelineState state;
    state.viewport = pipeline::full_viewport(width, height);
    state.rasterizer.cull = raster::CullMode::None;
    pipeline::Renderer renderer({threads, tile_size});

    const auto opaque = busy_triangles(1500, 1);
    renderer.draw(BusyShader{}, std::span<const BusyVertex>(opaque), state, targets);
    state.blend = raster::BlendState::alpha();
    state.depth.write = false;
    const auto blended = busy_triangles(2500, 2);
    renderer.draw(BusyShader{}, std::span<const BusyVertex>(blended), state, targets);
    state.rasterizer.fill = raster::FillMode::Wireframe;
    state.blend = raster::BlendState::additive();
    targets.color[1] = &hdr;
    state.blend.independent = true;
    state.blend.targets[1] = state.blend.targets[0];
    const auto wires = busy_triangles(800, 3);
    renderer.draw(BusyShader{}, std::span<const BusyVertex>(wires), state, targets);
    targets.color[1] = nullptr;
    state.rasterizer.fill = raster::FillMode::Solid;
    state.topology.kind = pipeline::Topology::PointList;
    const auto points = busy_triangles(700, 4);
    renderer.draw(Sparkles{}, std::span<const BusyVertex>(points), state, targets);

    std::vector<std::byte> bytes;
    for (const raster::Surface* s : {&colour, &hdr, &depth}) bytes.insert(bytes.end(), s->bytes().begin(), s->bytes().end());
    return bytes;
}

}  // namespace

TEST_CASE("a busy scene is byte-identical for 1, 2, 3 and 16 threads and two tile sizes", "[tiled]") {
    const auto reference = render(1, 64);
    // The scene is busy: most of the target was drawn.
    std::size_t changed = 0;
    const raster::Surface blank = [] {
        raster::Surface s(203, 157, raster::Format::R8G8B8A8_UNORM);
        s.clear({0.1f, 0.2f, 0.3f, 1.0f});
        return s;
    }();
    for (std::size_t i = 0; i < blank.bytes().size(); i += 4) changed += reference[i] != blank.bytes()[i];
    CHECK(changed > blank.bytes().size() / 4 / 2);
    for (const int threads : {2, 3, 16}) {
        for (const int tile : {64, 16}) {
            INFO("threads " << threads << ", tile " << tile);
            CHECK(render(threads, tile) == reference);
        }
    }
    CHECK(render(1, 16) == reference);
}

TEST_CASE("renderer options are checked", "[tiled]") {
    CHECK_THROWS_AS(pipeline::Renderer({-1, 64}), std::invalid_argument);
    CHECK_THROWS_AS(pipeline::Renderer({2, 12}), std::invalid_argument);
    CHECK(pipeline::Renderer({3, 32}).threads() == 3);
}
