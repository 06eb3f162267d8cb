// The output merger: depth functions, blend factors and ops, write masks, scissor, formats.
#include <catch2/catch.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "raster/output_merger.hpp"
#include "raster_harness.hpp"

using namespace tessera;
using raster::Blend;
using raster::BlendOp;
using raster::Comparison;

namespace {

struct FlatShader {
    glm::vec4 colour;
    test::PositionVertex vertex(const test::PositionVertex& v) const { return v; }
    glm::vec4 pixel(const test::PositionVertex&) const { return colour; }
};

/// Two triangles covering the whole viewport at NDC depth z.
std::vector<test::PositionVertex> fullscreen(float z) {
    return {{{-1, -1, z, 1}}, {{-1, 1, z, 1}}, {{1, 1, z, 1}}, {{-1, -1, z, 1}}, {{1, 1, z, 1}}, {{1, -1, z, 1}}};
}

}  // namespace

TEST_CASE("depth test with each comparison function", "[output-merger]") {
    struct Case {
        Comparison func;
        float second;
        bool passes;
    };
    // The first draw leaves depth 0.5; the second draws at `second`.
    const std::vector<Case> cases{
        {Comparison::Never, 0.3f, false},     {Comparison::Less, 0.3f, true},      {Comparison::Less, 0.5f, false},
        {Comparison::Equal, 0.5f, true},      {Comparison::Equal, 0.7f, false},    {Comparison::LessEqual, 0.5f, true},
        {Comparison::LessEqual, 0.7f, false}, {Comparison::Greater, 0.7f, true},   {Comparison::Greater, 0.5f, false},
        {Comparison::NotEqual, 0.7f, true},   {Comparison::NotEqual, 0.5f, false}, {Comparison::GreaterEqual, 0.5f, true},
        {Comparison::GreaterEqual, 0.3f, false}, {Comparison::Always, 0.9f, true}};
    for (const Case& c : cases) {
        test::DrawTargets t(8, 8);
        pipeline::Renderer renderer;
        const auto first = fullscreen(0.5f), second = fullscreen(c.second);
        renderer.draw(FlatShader{{1, 0, 0, 1}}, std::span<const test::PositionVertex>(first), t.state, t.targets);
        t.state.depth.func = c.func;
        renderer.draw(FlatShader{{0, 1, 0, 1}}, std::span<const test::PositionVertex>(second), t.state, t.targets);
        INFO("func " << int(c.func) << " second depth " << c.second);
        CHECK(t.colour.load(3, 4) == (c.passes ? glm::vec4(0, 1, 0, 1) : glm::vec4(1, 0, 0, 1)));
        CHECK(t.depth.load_depth(3, 4) == (c.passes ? c.second : 0.5f));
    }
}

TEST_CASE("a draw without a pixel stage tests and writes depth as the one-lane pixel stage does", "[output-merger]") {
    // The depth-only back end (rows of eight) against the one-lane stage (per pixel), bit for
    // bit and in its count, on overlapping perspective triangles over a target whose width is
    // not a multiple of 8, with every comparison function. Large triangles are rasterized by 8 x 8
    // blocks; small ones (a part of a tile up to 16 x 16 pixels) pixel by pixel along their rows.
    struct DepthOnly {
        test::PositionVertex vertex(const test::PositionVertex& v) const { return v; }
    };
    const bool small = GENERATE(false, true);
    INFO((small ? "small" : "large") << " triangles");
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> ndc(-1.6f, 1.6f), depth(0.0f, 1.0f), w(0.5f, 3.0f);
    // Small ones have their corners at pixel centres and corners (w = 1), so that edges run
    // through pixel centres and the top-left rule decides.
    std::uniform_int_distribution<int> pixel(-4, 206), near(-9, 9), half(0, 1);
    std::vector<test::PositionVertex> triangles;
    const int count = small ? 1200 : 120;
    for (int t = 0; t < count; ++t) {
        const int cx = pixel(rng), cy = pixel(rng);
        for (int k = 0; k < 3; ++k) {
            if (small) {
                const float x = 2.0f * (float(cx + near(rng)) + 0.5f * float(half(rng))) / 203.0f - 1.0f;
                const float y = 1.0f - 2.0f * (float(cy + near(rng)) + 0.5f * float(half(rng))) / 117.0f;
                triangles.push_back({{x, y, depth(rng), 1.0f}});
            } else {
                const float vw = w(rng);
                triangles.push_back({{ndc(rng) * vw, ndc(rng) * vw, depth(rng) * vw, vw}});
            }
        }
    }
    for (const Comparison func : {Comparison::Less, Comparison::LessEqual, Comparison::Greater, Comparison::Equal,
                                  Comparison::NotEqual, Comparison::GreaterEqual, Comparison::Always}) {
        INFO("func " << int(func));
        std::vector<float> depths[2];
        std::uint64_t counted[2] = {};
        for (const int pixel_stage : {0, 1}) {
            raster::Surface target(203, 117, raster::Format::D32_FLOAT);
            target.clear(glm::vec4(func == Comparison::Greater || func == Comparison::GreaterEqual ? 0.0f : 0.75f));
            pipeline::RenderTargets targets;
            targets.depth = &target;
            pipeline::PipelineState state;
            state.viewport = pipeline::full_viewport(203, 117);
            state.rasterizer.cull = raster::CullMode::None;
            pipeline::Renderer renderer({.threads = 2, .tile_size = 32, .lanes = 1});
            const auto draw = [&](std::span<const test::PositionVertex> vertices) {
                return pixel_stage ? renderer.draw(FlatShader{{1, 1, 1, 1}}, vertices, state, targets).pixels_shaded
                                   : renderer.draw(DepthOnly{}, vertices, state, targets).pixels_shaded;
            };
            // The first half, then the second with func over it (Equal passes where they meet).
            const auto all = std::span<const test::PositionVertex>(triangles);
            draw(all.first(all.size() / 2));
            state.depth.func = func;
            counted[pixel_stage] = draw(func == Comparison::Equal ? all.first(all.size() / 2) : all.subspan(all.size() / 2));
            for (int y = 0; y < 117; ++y)
                for (int x = 0; x < 203; ++x) depths[pixel_stage].push_back(target.load_depth(x, y));
        }
        CHECK(counted[0] == counted[1]);
        CHECK(counted[0] > (small ? 2000u : 5000u));
        int differ = 0;
        for (std::size_t i = 0; i < depths[0].size(); ++i)
            differ += std::bit_cast<std::uint32_t>(depths[0][i]) != std::bit_cast<std::uint32_t>(depths[1][i]);
        CHECK(differ == 0);
    }
}

TEST_CASE("depth write mask and disabled depth", "[output-merger]") {
    raster::Surface colour(4, 4, raster::Format::R32G32B32A32_FLOAT), depth(4, 4, raster::Format::D32_FLOAT);
    depth.clear(glm::vec4(1.0f));
    pipeline::RenderTargets targets;
    targets.color[0] = &colour;
    targets.depth = &depth;
    pipeline::PipelineState state;
    state.viewport = pipeline::full_viewport(4, 4);
    state.depth.write = false;
    pipeline::Renderer renderer;
    const auto quad = fullscreen(0.25f);
    renderer.draw(FlatShader{{1, 1, 1, 1}}, std::span<const test::PositionVertex>(quad), state, targets);
    CHECK(colour.load(1, 1) == glm::vec4(1.0f));
    CHECK(depth.load_depth(1, 1) == 1.0f);  // tested, not written
    // The viewport maps NDC depth 0.25 into [MinDepth, MaxDepth] = [0.6, 0.8].
    state.depth.write = true;
    state.depth.func = Comparison::Always;
    state.viewport.min_depth = 0.6f;
    state.viewport.max_depth = 0.8f;
    renderer.draw(FlatShader{{0, 0, 0, 1}}, std::span<const test::PositionVertex>(quad), state, targets);
    CHECK(depth.load_depth(1, 1) == Approx(0.65f));
    // Screen-space depth beyond the range is clamped to it before the test and the write.
    const std::vector<test::PositionVertex> beyond{{{0, 0, 1.5f, 1}}, {{4, 0, 1.5f, 1}}, {{0, 4, 1.5f, 1}}};
    renderer.draw_screen_space(FlatShader{{0, 0, 0, 1}}, std::span<const test::PositionVertex>(beyond), 3, state,
                               targets);
    CHECK(depth.load_depth(0, 0) == 0.8f);
}

TEST_CASE("blend factors and operations against hand values", "[output-merger]") {
    const glm::vec4 src{0.8f, 0.4f, 0.2f, 0.6f}, dst{0.1f, 0.5f, 1.0f, 0.3f}, k{0.25f, 0.5f, 0.75f, 1.0f};
    const auto run = [&](Blend s, Blend d, BlendOp op = BlendOp::Add) {
        raster::TargetBlend b{true, s, d, op, Blend::One, Blend::Zero, BlendOp::Add, raster::WriteAll};
        return raster::blend(b, src, dst, k, raster::Format::R32G32B32A32_FLOAT);
    };
    const auto near = [](glm::vec4 a, glm::vec4 b) {
        for (int i = 0; i < 4; ++i)
            if (std::abs(a[i] - b[i]) > 1e-6f) return false;
        return true;
    };
    CHECK(near(run(Blend::One, Blend::Zero), {0.8f, 0.4f, 0.2f, 0.6f}));
    CHECK(near(run(Blend::Zero, Blend::One), {0.1f, 0.5f, 1.0f, 0.6f}));
    CHECK(near(run(Blend::SrcAlpha, Blend::InvSrcAlpha), {0.8f * 0.6f + 0.1f * 0.4f, 0.4f * 0.6f + 0.5f * 0.4f,
                                                         0.2f * 0.6f + 1.0f * 0.4f, 0.6f}));
    CHECK(near(run(Blend::SrcColor, Blend::InvSrcColor), {0.64f + 0.1f * 0.2f, 0.16f + 0.5f * 0.6f, 0.04f + 0.8f, 0.6f}));
    CHECK(near(run(Blend::DestColor, Blend::Zero), {0.08f, 0.2f, 0.2f, 0.6f}));
    CHECK(near(run(Blend::Zero, Blend::InvDestColor), {0.1f * 0.9f, 0.5f * 0.5f, 0.0f, 0.6f}));
    CHECK(near(run(Blend::DestAlpha, Blend::InvDestAlpha), {0.8f * 0.3f + 0.1f * 0.7f, 0.4f * 0.3f + 0.5f * 0.7f,
                                                           0.2f * 0.3f + 0.7f, 0.6f}));
    // SrcAlphaSat: f = min(As, 1 - Ad) = min(0.6, 0.7) = 0.6 for colour.
    CHECK(near(run(Blend::SrcAlphaSat, Blend::Zero), {0.48f, 0.24f, 0.12f, 0.6f}));
    CHECK(near(run(Blend::BlendFactor, Blend::InvBlendFactor), {0.8f * 0.25f + 0.1f * 0.75f, 0.4f * 0.5f + 0.5f * 0.5f,
                                                               0.2f * 0.75f + 1.0f * 0.25f, 0.6f}));
    CHECK(near(run(Blend::One, Blend::One, BlendOp::Subtract), {0.7f, -0.1f, -0.8f, 0.6f}));
    CHECK(near(run(Blend::One, Blend::One, BlendOp::RevSubtract), {-0.7f, 0.1f, 0.8f, 0.6f}));
    // Min and Max ignore the factors.
    CHECK(near(run(Blend::Zero, Blend::Zero, BlendOp::Min), {0.1f, 0.4f, 0.2f, 0.6f}));
    CHECK(near(run(Blend::Zero, Blend::Zero, BlendOp::Max), {0.8f, 0.5f, 1.0f, 0.6f}));
    // UNORM targets clamp the source first.
    raster::TargetBlend add{true, Blend::One, Blend::One, BlendOp::Add, Blend::One, Blend::One, BlendOp::Add,
                            raster::WriteAll};
    CHECK(raster::blend(add, {2.0f, -1.0f, 0.5f, 1.0f}, {0.1f, 0.2f, 0.3f, 0.0f}, k, raster::Format::R8G8B8A8_UNORM) ==
          glm::vec4(1.1f, 0.2f, 0.8f, 1.0f));
}

TEST_CASE("alpha blending and write masks through the pipeline", "[output-merger]") {
    raster::Surface colour(4, 4, raster::Format::R8G8B8A8_UNORM);
    colour.clear({0.0f, 0.0f, 1.0f, 1.0f});
    pipeline::RenderTargets targets;
    targets.color[0] = &colour;
    pipeline::PipelineState state;
    state.viewport = pipeline::full_viewport(4, 4);
    state.blend = raster::BlendState::alpha();
    pipeline::Renderer renderer;
    const auto quad = fullscreen(0.5f);
    renderer.draw(FlatShader{{1.0f, 0.0f, 0.0f, 0.25f}}, std::span<const test::PositionVertex>(quad), state, targets);
    // 1 * 0.25 + 0 = 0.25 -> 64; blue 0 * 0.25 + 1 * 0.75 -> 191; alpha 0.25 + 1 * 0.75 = 1.
    const auto* t = colour.texel_address(2, 2);
    CHECK(int(t[0]) == 64);
    CHECK(int(t[1]) == 0);
    CHECK(int(t[2]) == 191);
    CHECK(int(t[3]) == 255);

    state.blend = raster::BlendState::opaque();
    state.blend.targets[0].write_mask = raster::WriteGreen | raster::WriteAlpha;
    renderer.draw(FlatShader{{0.5f, 1.0f, 0.0f, 0.0f}}, std::span<const test::PositionVertex>(quad), state, targets);
    CHECK(int(t[0]) == 64);
    CHECK(int(t[1]) == 255);
    CHECK(int(t[2]) == 191);
    CHECK(int(t[3]) == 0);
}

TEST_CASE("several render targets and float formats", "[output-merger]") {
    struct TwoTargets {
        test::PositionVertex vertex(const test::PositionVertex& v) const { return v; }
        pipeline::PixelOutput<2> pixel(const test::PositionVertex& in) const {
            return {{glm::vec4(in.position.x, 0, 0, 1), glm::vec4(-2.5f, 7.0f, in.position.y, 0.5f)}};
        }
    };
    raster::Surface r32(4, 4, raster::Format::R32_FLOAT), rgba32(4, 4, raster::Format::R32G32B32A32_FLOAT);
    pipeline::RenderTargets targets;
    targets.color[0] = &r32;
    targets.color[1] = &rgba32;
    pipeline::PipelineState state;
    state.viewport = pipeline::full_viewport(4, 4);
    pipeline::Renderer renderer;
    const auto quad = fullscreen(0.5f);
    renderer.draw(TwoTargets{}, std::span<const test::PositionVertex>(quad), state, targets);
    CHECK(r32.load(3, 1) == glm::vec4(3.5f, 0, 0, 1));
    CHECK(rgba32.load(3, 1) == glm::vec4(-2.5f, 7.0f, 1.5f, 0.5f));  // float targets keep out-of-range values
}

TEST_CASE("scissor rectangles limit the pixels drawn", "[output-merger]") {
    auto state = test::counting_state(16, 16, pipeline::Topology::TriangleList);
    state.rasterizer.scissor_enable = true;
    state.rasterizer.scissor = {2, 3, 7, 9};
    const auto quad = fullscreen(0.5f);
    std::vector<glm::vec4> positions;
    for (const auto& v : quad) positions.push_back(v.position);
    const test::Coverage c = test::cover_clip(16, 16, positions, state);
    CHECK(c.total() == 5 * 6);
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) CHECK(c.at(x, y) == ((x >= 2 && x < 7 && y >= 3 && y < 9) ? 1 : 0));
}

TEST_CASE("discard keeps colour and depth untouched", "[output-merger]") {
    struct Discarding {
        test::PositionVertex vertex(const test::PositionVertex& v) const { return v; }
        std::optional<glm::vec4> pixel(const test::PositionVertex& in) const {
            if (int(in.position.x) % 2 == 0) return std::nullopt;
            return glm::vec4(1.0f);
        }
    };
    test::DrawTargets t(4, 4);
    pipeline::Renderer renderer;
    const auto quad = fullscreen(0.5f);
    renderer.draw(Discarding{}, std::span<const test::PositionVertex>(quad), t.state, t.targets);
    CHECK(t.colour.load(0, 0) == glm::vec4(0.0f));
    CHECK(t.depth.load_depth(0, 0) == 1.0f);
    CHECK(t.colour.load(1, 0) == glm::vec4(1.0f));
    CHECK(t.depth.load_depth(1, 0) == 0.5f);
}

TEST_CASE("wireframe draws a triangle's edges as aliased lines", "[output-merger]") {
    auto state = test::counting_state(12, 12, pipeline::Topology::TriangleList);
    state.rasterizer.fill = raster::FillMode::Wireframe;
    // Screen (1, 1.5), (9, 1.5), (1, 9.5): a horizontal, a vertical and a diagonal edge.
    const std::vector<glm::vec2> tri{{1.0f, 1.5f}, {9.0f, 1.5f}, {1.0f, 9.5f}};
    const test::Coverage wire = test::cover_screen(12, 12, tri, 3, state, false);
    // The same edges drawn as a line list.
    auto lines_state = test::counting_state(12, 12, pipeline::Topology::LineList);
    const std::vector<glm::vec2> edges{tri[0], tri[1], tri[1], tri[2], tri[2], tri[0]};
    const test::Coverage lines = test::cover_screen(12, 12, edges, 2, lines_state, false);
    CHECK(wire.counts == lines.counts);
    // Worked out by the diamond rule: the top edge (x-major) covers columns 1 .. 8 of row 1; the
    // diagonal (|dx| = |dy|: x-major) starts on pixel (8, 1)'s right corner and runs along that
    // diamond's included lower-right edge, so (8, 1) is covered twice; the vertical edge x = 1
    // (y-major) passes through the right corners of column 0, which y-major lines include, and
    // ends on (0, 1)'s right corner, which it therefore does not leave.
    const char* expected[12] = {"000000000000", "011111112000", "100000010000", "100000100000",
                                "100001000000", "100010000000", "100100000000", "101000000000",
                                "110000000000", "100000000000", "000000000000", "000000000000"};
    for (int y = 0; y < 12; ++y)
        for (int x = 0; x < 12; ++x) CHECK(wire.at(x, y) == expected[y][x] - '0');
    // The interior stays empty.
    CHECK(wire.at(3, 4) == 0);
    // Solid fill covers the interior.
    CHECK(test::cover_screen(12, 12, tri).at(3, 4) == 1);
}

TEST_CASE("UNORM8 conversion: NaN to 0, saturate, round half up, the packed form agrees", "[output-merger]") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    CHECK(raster::float_to_unorm8(nan) == 0);
    CHECK(raster::float_to_unorm8(-inf) == 0);
    CHECK(raster::float_to_unorm8(inf) == 255);
    CHECK(raster::float_to_unorm8(-0.0f) == 0);
    CHECK(raster::float_to_unorm8(0.5f / 255.0f) == 1);
    CHECK(raster::float_to_unorm8(128.0f / 255.0f) == 128);
    CHECK(raster::float_to_unorm8(1.5f) == 255);
    // The four-channel form used by stores, against the scalar one over a dense sweep of
    // [-0.1, 1.1] (every value near each rounding boundary) and the special values.
    std::vector<float> values = {nan, inf, -inf, -0.0f, 0.0f, 1.0f, 2.0f, -1.0f, 1e30f, -1e30f};
    for (int i = -2600; i <= 28600; ++i) values.push_back(float(i) / 25500.0f);
    for (int k = 0; k <= 255; ++k) {
        const float boundary = (float(k) + 0.5f) / 255.0f;
        values.push_back(std::nextafter(boundary, 0.0f));
        values.push_back(boundary);
        values.push_back(std::nextafter(boundary, 1.0f));
    }
    int mismatches = 0;
    for (std::size_t i = 0; i < values.size(); ++i) {
        const glm::vec4 v(values[i], values[(i * 7 + 1) % values.size()], values[(i * 13 + 2) % values.size()],
                          values[(i * 31 + 3) % values.size()]);
        const std::uint32_t expected = std::uint32_t(raster::float_to_unorm8(v.x)) |
                                       std::uint32_t(raster::float_to_unorm8(v.y)) << 8 |
                                       std::uint32_t(raster::float_to_unorm8(v.z)) << 16 |
                                       std::uint32_t(raster::float_to_unorm8(v.w)) << 24;
        if (raster::float4_to_unorm8x4(v) != expected) ++mismatches;
    }
    CHECK(mismatches == 0);
}

TEST_CASE("Renderer::clear writes Surface::clear's bytes on any thread count, and clear_rows only its rows",
          "[output-merger]") {
    const glm::vec4 value(0.25f, -1.5f, 0.75f, 2.0f);
    for (const raster::Format format : {raster::Format::R8G8B8A8_UNORM, raster::Format::R32G32B32A32_FLOAT,
                                        raster::Format::D32_FLOAT, raster::Format::R8_UNORM}) {
        for (const auto& [w, h] : {std::pair{203, 117}, std::pair{1, 1}, std::pair{5, 3}, std::pair{64, 64}}) {
            INFO(raster::format_name(format) << " " << w << " x " << h);
            raster::Surface expected(w, h, format);
            expected.clear(value);
            for (const int threads : {1, 2, 3, 16}) {
                INFO(threads << " threads");
                pipeline::Renderer renderer({threads});
                raster::Surface target(w, h, format);
                target.clear(glm::vec4(0.5f));
                renderer.clear(target, value);
                CHECK(std::equal(target.bytes().begin(), target.bytes().end(), expected.bytes().begin()));
            }
            // Rows [1, h - 1) only: the first and last keep the old value.
            if (h >= 3) {
                raster::Surface target(w, h, format), old(w, h, format);
                target.clear(glm::vec4(0.5f));
                old.clear(glm::vec4(0.5f));
                target.clear_rows(value, 1, h - 1);
                const std::size_t row = target.bytes().size() / std::size_t(h);
                const auto bytes = target.bytes();
                CHECK(std::equal(bytes.begin(), bytes.begin() + std::ptrdiff_t(row), old.bytes().begin()));
                CHECK(std::equal(bytes.begin() + std::ptrdiff_t(row), bytes.end() - std::ptrdiff_t(row),
                                 expected.bytes().begin() + std::ptrdiff_t(row)));
                CHECK(std::equal(bytes.end() - std::ptrdiff_t(row), bytes.end(), old.bytes().end() - std::ptrdiff_t(row)));
            }
        }
    }
}

TEST_CASE("Surface::clear_rect writes clear's bytes inside the rectangle and nothing outside", "[output-merger]") {
    const glm::vec4 value(0.25f, -1.5f, 0.75f, 2.0f);
    for (const raster::Format format : {raster::Format::R8G8B8A8_UNORM, raster::Format::R32G32B32A32_FLOAT,
                                        raster::Format::D32_FLOAT, raster::Format::R8_UNORM}) {
        for (const raster::Rect rect : {raster::Rect{3, 2, 40, 9}, raster::Rect{0, 0, 41, 11}, raster::Rect{40, 10, 41, 11},
                                        raster::Rect{0, 4, 41, 6}, raster::Rect{5, 5, 5, 9}}) {
            INFO(raster::format_name(format) << " rect " << rect.left << "," << rect.top << " .. " << rect.right << ","
                                             << rect.bottom);
            raster::Surface target(41, 11, format), inside(41, 11, format), outside(41, 11, format);
            target.clear(glm::vec4(0.5f));
            inside.clear(value);
            outside.clear(glm::vec4(0.5f));
            target.clear_rect(value, rect);
            const std::size_t texel = raster::bytes_per_texel(format);
            int differ = 0;
            for (int y = 0; y < 11; ++y) {
                for (int x = 0; x < 41; ++x) {
                    const bool in = x >= rect.left && x < rect.right && y >= rect.top && y < rect.bottom;
                    differ += std::memcmp(target.texel_address(x, y), (in ? inside : outside).texel_address(x, y), texel) != 0;
                }
            }
            CHECK(differ == 0);
        }
    }
}

TEST_CASE("A draw's clear values clear every tile of its targets as Renderer::clear does, then draw", "[output-merger]") {
    // A target whose size is not a multiple of the tile, a triangle over part of it (most tiles
    // have no primitive), colour targets of two formats and depth, on 1, 2 and 3 threads, on one
    // lane and the native width: the bytes of Renderer::clear then the same draw.
    constexpr int w = 75, h = 43;
    const std::vector<test::PositionVertex> triangle{{{-0.5f, -0.5f, 0.25f, 1}}, {{-0.5f, 0.9f, 0.25f, 1}},
                                                     {{0.3f, 0.9f, 0.75f, 1}}};
    const glm::vec4 clear_colour(0.1f, 0.2f, 0.3f, 0.4f);
    const auto draw = [&](bool in_draw, raster::Format format, int threads, int lanes) {
        test::DrawTargets t(w, h, format);
        t.colour.clear(glm::vec4(0.9f));
        t.depth.clear(glm::vec4(0.0f));  // a depth test against it would fail everywhere
        t.state.rasterizer.cull = raster::CullMode::None;
        pipeline::Renderer renderer({threads, 16, lanes});
        if (in_draw) {
            t.targets.clear_color[0] = clear_colour;
            t.targets.clear_depth = 1.0f;
        } else {
            renderer.clear(t.colour, clear_colour);
            renderer.clear(t.depth, glm::vec4(1.0f));
        }
        const pipeline::DrawStats stats =
            renderer.draw(FlatShader{{1, 0, 0, 1}}, std::span<const test::PositionVertex>(triangle), t.state, t.targets);
        CHECK(stats.pixels_shaded > 200u);
        std::vector<std::byte> bytes(t.colour.bytes().begin(), t.colour.bytes().end());
        bytes.insert(bytes.end(), t.depth.bytes().begin(), t.depth.bytes().end());
        return bytes;
    };
    for (const raster::Format format : {raster::Format::R8G8B8A8_UNORM, raster::Format::R32G32B32A32_FLOAT}) {
        const std::vector<std::byte> expected = draw(false, format, 1, 1);
        for (const int threads : {1, 2, 3}) {
            for (const int lanes : {1, 0}) {
                INFO(raster::format_name(format) << ", " << threads << " threads, lanes " << lanes);
                CHECK(draw(true, format, threads, lanes) == expected);
            }
        }
    }
    // Clear values for targets that are not bound are refused before any work.
    raster::Surface colour(w, h, raster::Format::R8G8B8A8_UNORM);
    colour.clear(glm::vec4(0.9f));
    const glm::vec4 before = colour.load(0, 0);
    pipeline::PipelineState state;
    state.viewport = pipeline::full_viewport(w, h);
    pipeline::Renderer renderer({1});
    pipeline::RenderTargets targets;
    targets.color[0] = &colour;
    targets.clear_color[1] = clear_colour;
    const auto tri = std::span<const test::PositionVertex>(triangle);
    CHECK_THROWS_WITH(renderer.draw(FlatShader{{1, 0, 0, 1}}, tri, state, targets),
                      Catch::Contains("render target 1, which is not bound"));
    targets.clear_color[1].reset();
    targets.clear_depth = 1.0f;
    CHECK_THROWS_WITH(renderer.draw(FlatShader{{1, 0, 0, 1}}, tri, state, targets),
                      Catch::Contains("no depth buffer is bound"));
    CHECK(colour.load(0, 0) == before);
}
