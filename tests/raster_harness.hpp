// Shared helpers for the draw-path tests: count, per pixel, how often primitives cover it.
#pragma once

#include <array>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "pipeline/pipeline.hpp"

namespace tessera::test {

struct PositionVertex {
    glm::vec4 position;
};

/// Passes positions through and writes 1 to every covered pixel: with additive blending into an
/// R32_FLOAT target, each pixel ends up holding how many primitives covered it.
struct CountingShader {
    PositionVertex vertex(const PositionVertex& v) const { return v; }
    glm::vec4 pixel(const PositionVertex&) const { return glm::vec4(1.0f); }
};

struct Coverage {
    int width = 0, height = 0;
    std::vector<int> counts;
    int at(int x, int y) const { return counts[std::size_t(y * width + x)]; }
    int total() const {
        int n = 0;
        for (int c : counts) n += c;
        return n;
    }
    int max() const {
        int m = 0;
        for (int c : counts) m = c > m ? c : m;
        return m;
    }
};

/// A colour target cleared to 0 and a depth buffer cleared to 1, bound together, with a
/// full-target viewport and D3D11's default state otherwise.
struct DrawTargets {
    raster::Surface colour, depth;
    pipeline::RenderTargets targets;
    pipeline::PipelineState state;

    DrawTargets(int width, int height, raster::Format format = raster::Format::R8G8B8A8_UNORM)
        : colour(width, height, format), depth(width, height, raster::Format::D32_FLOAT) {
        colour.clear(glm::vec4(0.0f));
        depth.clear(glm::vec4(1.0f));
        targets.color[0] = &colour;
        targets.depth = &depth;
        state.viewport = pipeline::full_viewport(width, height);
    }
};

inline pipeline::PipelineState counting_state(int width, int height, pipeline::Topology topology) {
    pipeline::PipelineState state;
    state.topology.kind = topology;
    state.viewport = pipeline::full_viewport(width, height);
    state.rasterizer.cull = raster::CullMode::None;
    state.depth.enable = false;
    state.blend = raster::BlendState::additive();
    return state;
}

inline Coverage read_counts(const raster::Surface& target) {
    Coverage c{target.width(), target.height(), {}};
    for (int y = 0; y < target.height(); ++y) {
        for (int x = 0; x < target.width(); ++x) c.counts.push_back(int(target.load(x, y).x));
    }
    return c;
}

/// Rasterizes screen-space primitives (pixels; z 0.5, w 1) of `per` vertices each.
inline Coverage cover_screen(int width, int height, std::span<const glm::vec2> points, int per = 3,
                             pipeline::PipelineState state = {}, bool default_state = true) {
    if (default_state) state = counting_state(width, height, pipeline::Topology::TriangleList);
    raster::Surface target(width, height, raster::Format::R32_FLOAT);
    target.clear(glm::vec4(0.0f));
    pipeline::RenderTargets targets;
    targets.color[0] = &target;
    std::vector<PositionVertex> vertices;
    for (const glm::vec2& p : points) vertices.push_back({{p.x, p.y, 0.5f, 1.0f}});
    pipeline::Renderer renderer;
    renderer.draw_screen_space(CountingShader{}, std::span<const PositionVertex>(vertices), per, state, targets);
    return read_counts(target);
}

/// Draws clip-space vertices through the whole path (clip, divide, viewport).
inline Coverage cover_clip(int width, int height, std::span<const glm::vec4> positions,
                           const pipeline::PipelineState& state, pipeline::DrawStats* stats = nullptr) {
    raster::Surface target(width, height, raster::Format::R32_FLOAT);
    target.clear(glm::vec4(0.0f));
    pipeline::RenderTargets targets;
    targets.color[0] = &target;
    std::vector<PositionVertex> vertices;
    for (const glm::vec4& p : positions) vertices.push_back({p});
    pipeline::Renderer renderer;
    const auto s = renderer.draw(CountingShader{}, std::span<const PositionVertex>(vertices), state, targets);
    if (stats) *stats = s;
    return read_counts(target);
}

}  // namespace tessera::test
