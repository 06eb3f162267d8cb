// HorizontalBlurShader and VerticalBlurShader (one BlurShader): weights, the depth gate, a step
// edge by hand, the clamped frame edge, and horizontal against vertical under transposition,
// drawn end to end on the full-screen quad.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "pipeline/pipeline.hpp"
#include "scene/meshes.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/horizontal_blur_shader.hpp"
#include "shaders_cpp/vertical_blur_shader.hpp"

using namespace tessera;
using shaders::HorizontalBlurShader;
using shaders::VerticalBlurShader;

namespace {

/// Draws the full-screen quad of w x h with a blur shader into a fresh target.
template <class Blur>
test::ShaderTarget blur(Blur shader, int w, int h) {
    const scene::Mesh quad = scene::fullscreen_quad(w, h);
    shader.matrices.projection = scene::orthographic_pixels(w, h);
    shader.validate();
    test::ShaderTarget t(w, h, glm::vec4(-1.0f));
    pipeline::Renderer r;
    r.draw(shader, std::span<const scene::MeshVertex>(quad.vertices),
           pipeline::IndexBuffer(std::span<const std::uint32_t>(quad.indices)), pipeline::DrawArgs{6, 0, 0},
           test::scene_state(w, h, {pipeline::Topology::TriangleList, 0}, raster::CullMode::None), t.targets);
    return t;
}

/// A w x h colour texture with values that differ per texel and channel.
raster::Surface pattern(int w, int h, bool transposed = false) {
    raster::Surface s(transposed ? h : w, transposed ? w : h, raster::Format::R32G32B32A32_FLOAT);
    std::uint32_t state = 2024;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            glm::vec4 c;
            for (int i = 0; i < 4; ++i) {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                c[i] = float(state >> 8) / float(1 << 24);
            }
            transposed ? s.store(y, x, c) : s.store(x, y, c);
        }
    }
    return s;
}

}  // namespace

TEST_CASE("Blur weights: 1.0, 0.9, 0.55, 0.18, 0.1 normalised to sum 1 over the 9 taps", "[shaders]") {
    const auto& w = shaders::blur_weights;
    float sum = w[0];
    for (int i = 1; i <= 4; ++i) sum += 2.0f * w[std::size_t(i)];
    CHECK(sum == Approx(1.0f).epsilon(1e-6));
    const float raw[5] = {1.0f, 0.9f, 0.55f, 0.18f, 0.1f};
    for (int i = 0; i < 5; ++i) CHECK(w[std::size_t(i)] == Approx(raw[i] / 4.46f).epsilon(1e-6));
}

TEST_CASE("Blur vertex: nine texture coordinates 1 / size apart along the blur's direction", "[shaders]") {
    HorizontalBlurShader h;
    h.screen.screen_size = 8.0f;
    VerticalBlurShader v;
    v.screen.screen_size = 4.0f;
    const shaders::VertexIn in{{0, 0, 0}, {0.5f, 0.25f}, {0, 0, -1}};
    const auto ho = h.vertex(in);
    const auto vo = v.vertex(in);
    for (int k = -4; k <= 4; ++k) {
        CHECK(ho.tex[k + 4] == glm::vec2(0.5f + float(k) / 8.0f, 0.25f));
        CHECK(vo.tex[k + 4] == glm::vec2(0.5f, 0.25f + float(k) / 4.0f));
    }
    CHECK(ho.tex[4] == in.tex);
    CHECK(ho.position == glm::vec4(0, 0, 0, 1));
}

TEST_CASE("Blur: a texel nearer than depth 0.95 keeps its colour exactly, alpha 1", "[shaders]") {
    const raster::Surface colours = pattern(16, 8);
    raster::Surface depths(16, 8, raster::Format::R32_FLOAT);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 16; ++x) depths.store(x, y, glm::vec4((x + y) % 3 == 0 ? 0.9499f : 0.95f, 0, 0, 1));
    HorizontalBlurShader h;
    h.texture = colours;
    h.depth_map = depths;
    h.screen.screen_size = 16.0f;
    VerticalBlurShader v;
    v.texture = colours;
    v.depth_map = depths;
    v.screen.screen_size = 8.0f;
    const test::ShaderTarget th = blur(h, 16, 8);
    const test::ShaderTarget tv = blur(v, 16, 8);
    int kept = 0;
    for (int y = 0; y < 8; ++y) {
        for (int x = 0; x < 16; ++x) {
            INFO("pixel " << x << ", " << y);
            const glm::vec4 own(glm::vec3(colours.load(x, y)), 1.0f);
            if ((x + y) % 3 == 0) {
                ++kept;
                CHECK(th.at(x, y) == own);
                CHECK(tv.at(x, y) == own);
            } else {
                CHECK(th.at(x, y) != own);  // at depth 0.95 it blurs
                CHECK(th.at(x, y).w == 1.0f);
            }
        }
    }
    CHECK(kept > 0);
}

TEST_CASE("Blur: a step edge blurs to the values worked out by hand", "[shaders]") {
    // 16 x 1: columns 0..7 black, 8..15 white; all far (depth 1).
    raster::Surface step(16, 1, raster::Format::R32G32B32A32_FLOAT);
    for (int x = 0; x < 16; ++x) step.store(x, 0, glm::vec4(x < 8 ? 0.0f : 1.0f));
    const raster::Surface far = test::r32(16, 1, std::vector<float>(16, 1.0f));
    HorizontalBlurShader h;
    h.texture = step;
    h.depth_map = far;
    h.screen.screen_size = 16.0f;
    const test::ShaderTarget t = blur(h, 16, 1);
    // Column x gets the weights of its taps at 8 and beyond, out of 1 + 2 (0.9 + 0.55 + 0.18 + 0.1) = 4.46.
    const float expected[16] = {0.0f,
                                0.0f,
                                0.0f,
                                0.0f,
                                0.1f / 4.46f,
                                (0.18f + 0.1f) / 4.46f,
                                (0.55f + 0.18f + 0.1f) / 4.46f,
                                (0.9f + 0.55f + 0.18f + 0.1f) / 4.46f,
                                (1.0f + 0.9f + 0.55f + 0.18f + 0.1f) / 4.46f,
                                (1.0f + 2.0f * 0.9f + 0.55f + 0.18f + 0.1f) / 4.46f,
                                (1.0f + 2.0f * (0.9f + 0.55f) + 0.18f + 0.1f) / 4.46f,
                                (1.0f + 2.0f * (0.9f + 0.55f + 0.18f) + 0.1f) / 4.46f,
                                1.0f,
                                1.0f,
                                1.0f,
                                1.0f};
    for (int x = 0; x < 16; ++x) {
        INFO("column " << x);
        CHECK(t.at(x, 0).x == Approx(expected[x]).margin(1e-6));
        CHECK(t.at(x, 0).y == t.at(x, 0).x);
        CHECK(t.at(x, 0).w == 1.0f);
    }
    CHECK(t.at(7, 0).x == Approx(0.387892f).margin(1e-6));
    CHECK(t.at(8, 0).x == Approx(0.612108f).margin(1e-6));
}

TEST_CASE("Blur: taps beyond the frame's edge read the edge texel", "[shaders]") {
    // Only column 0 is white: at column 0 the taps at -4..0 all read it.
    raster::Surface line(8, 1, raster::Format::R32G32B32A32_FLOAT);
    line.clear(glm::vec4(0.0f));
    line.store(0, 0, glm::vec4(1.0f));
    const raster::Surface far = test::r32(8, 1, std::vector<float>(8, 1.0f));
    HorizontalBlurShader h;
    h.texture = line;
    h.depth_map = far;
    h.screen.screen_size = 8.0f;
    const test::ShaderTarget t = blur(h, 8, 1);
    CHECK(t.at(0, 0).x == Approx((1.0f + 0.9f + 0.55f + 0.18f + 0.1f) / 4.46f).margin(1e-6));
    CHECK(t.at(1, 0).x == Approx((0.9f + 0.55f + 0.18f + 0.1f) / 4.46f).margin(1e-6));
    CHECK(t.at(4, 0).x == Approx(0.1f / 4.46f).margin(1e-6));
    CHECK(t.at(5, 0).x == 0.0f);
}

TEST_CASE("Blur: horizontal and vertical agree under transposition", "[shaders]") {
    const int w = 23, h = 11;
    const raster::Surface colours = pattern(w, h), colours_t = pattern(w, h, true);
    raster::Surface depths(w, h, raster::Format::R32_FLOAT), depths_t(h, w, raster::Format::R32_FLOAT);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const float d = (x * 7 + y * 3) % 5 == 0 ? 0.5f : 1.0f;
            depths.store(x, y, glm::vec4(d, 0, 0, 1));
            depths_t.store(y, x, glm::vec4(d, 0, 0, 1));
        }
    }
    HorizontalBlurShader hb;
    hb.texture = colours;
    hb.depth_map = depths;
    hb.screen.screen_size = float(w);
    VerticalBlurShader vb;
    vb.texture = colours_t;
    vb.depth_map = depths_t;
    vb.screen.screen_size = float(w);  // the transposed frame is h wide and w high
    const test::ShaderTarget th = blur(hb, w, h);
    const test::ShaderTarget tv = blur(vb, h, w);
    int differ = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) differ += th.at(x, y) != tv.at(y, x);
    CHECK(differ == 0);
    // And both match a direct evaluation of the 9 clamped taps.
    int off = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (depths.load(x, y).x < 0.95f) continue;
            glm::vec4 sum(0.0f);
            for (int k = -4; k <= 4; ++k) {
                const int tx = std::min(std::max(x + k, 0), w - 1);
                sum += colours.load(tx, y) * shaders::blur_weights[std::size_t(k < 0 ? -k : k)];
            }
            off += std::abs(th.at(x, y).x - sum.x) > 1e-6f || std::abs(th.at(x, y).z - sum.z) > 1e-6f;
        }
    }
    CHECK(off == 0);
}

TEST_CASE("Blur: validate names a bad screen size", "[shaders]") {
    HorizontalBlurShader h;
    CHECK_THROWS_WITH(h.validate(), Catch::Contains("HorizontalBlurShader") && Catch::Contains("screen size"));
    h.screen.screen_size = 1280.0f;
    CHECK_NOTHROW(h.validate());
}
