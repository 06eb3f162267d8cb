// Texture2D, TextureView and sampling against hand computation (D3D11.3 spec 7.18).
// Texel values are small powers of two and coordinates dyadic, so filtered results are exact.
#include <catch2/catch.hpp>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipeline/sampler.hpp"
#include "pipeline/texture.hpp"
#include "raster/surface.hpp"

using tessera::pipeline::ComparisonFunc;
using tessera::pipeline::Filter;
using tessera::pipeline::SamplerState;
using tessera::pipeline::Texture2D;
using tessera::pipeline::TextureAddressMode;
using tessera::pipeline::TextureView;
using tessera::raster::Format;
using tessera::raster::Surface;

#define CHECK_VEC4(actual, ...)                      \
    do {                                             \
        const glm::vec4 a_ = (actual);               \
        const glm::vec4 e_ = glm::vec4(__VA_ARGS__); \
        CHECK(a_.x == e_.x);                         \
        CHECK(a_.y == e_.y);                         \
        CHECK(a_.z == e_.z);                         \
        CHECK(a_.w == e_.w);                         \
    } while (0)

namespace {

Surface r32(int width, int height, const std::vector<float>& values) {
    Surface s(width, height, Format::R32_FLOAT);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) s.store(x, y, glm::vec4(values[std::size_t(y * width + x)], 0, 0, 1));
    }
    return s;
}

// A 4 x 1 row of 1, 2, 4, 8: every texel and every blend of two is recognisable.
Surface row4() { return r32(4, 1, {1, 2, 4, 8}); }

SamplerState sampler(Filter filter, TextureAddressMode u, TextureAddressMode v = TextureAddressMode::Clamp) {
    SamplerState s;
    s.filter = filter;
    s.address_u = u;
    s.address_v = v;
    return s;
}

float point_u(const Surface& s, TextureAddressMode mode, float u) {
    return TextureView(s).SampleLevel(sampler(Filter::Point, mode), {u, 0.5f}, 0.0f).x;
}

float linear_u(const Surface& s, TextureAddressMode mode, float u) {
    return TextureView(s).SampleLevel(sampler(Filter::Linear, mode), {u, 0.5f}, 0.0f).x;
}

// A 16 x 16 chain whose level i holds the constant i: a sample's value names its level.
Texture2D level_index_chain() {
    Texture2D t(Surface(16, 16, Format::R32_FLOAT));
    t.generate_mips();
    for (int i = 0; i < t.mip_levels(); ++i) t.level(i).clear(glm::vec4(float(i), 0, 0, 1));
    return t;
}

constexpr float texel16 = 1.0f / 16.0f;

}  // namespace

TEST_CASE("point sampling picks floor(u * size), texel centres at (i + 0.5) / size", "[texture]") {
    const Surface s = row4();
    using M = TextureAddressMode;
    CHECK(point_u(s, M::Clamp, 0.125f) == 1.0f);
    CHECK(point_u(s, M::Clamp, 0.375f) == 2.0f);
    CHECK(point_u(s, M::Clamp, 0.625f) == 4.0f);
    CHECK(point_u(s, M::Clamp, 0.875f) == 8.0f);
    CHECK(point_u(s, M::Clamp, 0.25f) == 2.0f);        // a texel edge belongs to the texel to its right
    CHECK(point_u(s, M::Clamp, 0.2499f) == 1.0f);
    // The full vec4: R32_FLOAT reads as (r, 0, 0, 1).
    CHECK_VEC4(TextureView(s).SampleLevel(sampler(Filter::Point, M::Clamp), {0.625f, 0.5f}, 0.0f), 4, 0, 0, 1);
}

TEST_CASE("point sampling in every address mode, below 0 and above 1", "[texture]") {
    const Surface s = row4();
    using M = TextureAddressMode;

    SECTION("wrap") {
        CHECK(point_u(s, M::Wrap, 1.125f) == 1.0f);
        CHECK(point_u(s, M::Wrap, -0.125f) == 8.0f);
        CHECK(point_u(s, M::Wrap, -1.375f) == 4.0f);
        CHECK(point_u(s, M::Wrap, 7.625f) == 4.0f);
    }
    SECTION("mirror") {
        CHECK(point_u(s, M::Mirror, 1.125f) == 8.0f);   // mirrored to 0.875
        CHECK(point_u(s, M::Mirror, 1.375f) == 4.0f);   // 0.625
        CHECK(point_u(s, M::Mirror, -0.125f) == 1.0f);  // 0.125
        CHECK(point_u(s, M::Mirror, -0.375f) == 2.0f);  // 0.375
        CHECK(point_u(s, M::Mirror, 2.125f) == 1.0f);   // period 2
        CHECK(point_u(s, M::Mirror, -1.125f) == 8.0f);  // 0.875
    }
    SECTION("clamp") {
        CHECK(point_u(s, M::Clamp, 1.5f) == 8.0f);
        CHECK(point_u(s, M::Clamp, -0.5f) == 1.0f);
        CHECK(point_u(s, M::Clamp, 1000.0f) == 8.0f);
        CHECK(point_u(s, M::Clamp, -1000.0f) == 1.0f);
    }
    SECTION("border") {
        SamplerState b = sampler(Filter::Point, M::Border);
        b.border_color = {0.5f, 0.25f, 0.125f, 0.0f};
        const TextureView v(s);
        // R32_FLOAT uses the border's red and the format defaults for the rest.
        CHECK_VEC4(v.SampleLevel(b, {1.125f, 0.5f}, 0.0f), 0.5f, 0, 0, 1);
        CHECK_VEC4(v.SampleLevel(b, {-0.01f, 0.5f}, 0.0f), 0.5f, 0, 0, 1);
        CHECK_VEC4(v.SampleLevel(b, {0.99f, 0.5f}, 0.0f), 8, 0, 0, 1);
        // Border in v alone also gives the border colour.
        b.address_v = M::Border;
        CHECK_VEC4(v.SampleLevel(b, {0.125f, 1.5f}, 0.0f), 0.5f, 0, 0, 1);
    }
    SECTION("mirror once") {
        CHECK(point_u(s, M::MirrorOnce, -0.125f) == 1.0f);
        CHECK(point_u(s, M::MirrorOnce, -0.375f) == 2.0f);
        CHECK(point_u(s, M::MirrorOnce, -0.875f) == 8.0f);
        CHECK(point_u(s, M::MirrorOnce, -1.125f) == 8.0f);  // mirrored once, then clamped
        CHECK(point_u(s, M::MirrorOnce, 1.125f) == 8.0f);   // above 1 it clamps
    }
}

TEST_CASE("bilinear sampling weights from u * size - 0.5", "[texture]") {
    const Surface s = row4();
    using M = TextureAddressMode;
    CHECK(linear_u(s, M::Clamp, 0.375f) == 2.0f);   // a texel centre gives the texel
    CHECK(linear_u(s, M::Clamp, 0.625f) == 4.0f);
    CHECK(linear_u(s, M::Clamp, 0.25f) == 1.5f);    // halfway between texels 0 and 1
    CHECK(linear_u(s, M::Clamp, 0.3125f) == 1.75f); // s = 0.75: 0.25 * 1 + 0.75 * 2
    CHECK(linear_u(s, M::Clamp, 0.5625f) == 3.5f);  // s = 1.75: 0.25 * 2 + 0.75 * 4

    SECTION("2D weights go to the right texels") {
        // (0,0)=1 (1,0)=2 (0,1)=4 (1,1)=8; at (0.375, 0.625): su = 0.25, sv = 0.75.
        const Surface q = r32(2, 2, {1, 2, 4, 8});
        const float expected = 1 * (0.75f * 0.25f) + 4 * (0.75f * 0.75f) + 2 * (0.25f * 0.25f) + 8 * (0.25f * 0.75f);
        CHECK(expected == 4.0625f);
        CHECK(TextureView(q).SampleLevel(sampler(Filter::Linear, M::Clamp), {0.375f, 0.625f}, 0.0f).x == 4.0625f);
        CHECK(TextureView(q).SampleLevel(sampler(Filter::Linear, M::Clamp), {0.5f, 0.5f}, 0.0f).x == 3.75f);
    }
    SECTION("RGBA channels filter independently") {
        Surface c(2, 1, Format::R32G32B32A32_FLOAT);
        c.store(0, 0, {1, 2, 4, 8});
        c.store(1, 0, {3, 6, 12, 24});
        CHECK_VEC4(TextureView(c).SampleLevel(sampler(Filter::Linear, M::Clamp), {0.375f, 0.5f}, 0.0f), 1.5f, 3,
                   6, 12);
    }
}

TEST_CASE("bilinear sampling in every address mode, below 0 and above 1", "[texture]") {
    const Surface s = row4();
    using M = TextureAddressMode;

    SECTION("wrap") {
        CHECK(linear_u(s, M::Wrap, 0.0f) == 4.5f);   // texels 3 and 0
        CHECK(linear_u(s, M::Wrap, 1.0f) == 4.5f);
        CHECK(linear_u(s, M::Wrap, -0.25f) == 6.0f); // texels 2 and 3
        CHECK(linear_u(s, M::Wrap, 2.3125f) == 1.75f);
        CHECK(linear_u(s, M::Wrap, -3.6875f) == 1.75f);
    }
    SECTION("mirror") {
        CHECK(linear_u(s, M::Mirror, 0.0f) == 1.0f);   // texels -1 -> 0 and 0
        CHECK(linear_u(s, M::Mirror, 1.0f) == 8.0f);   // texels 3 and 4 -> 3
        CHECK(linear_u(s, M::Mirror, 1.25f) == 6.0f);  // texels 4 -> 3 and 5 -> 2
        CHECK(linear_u(s, M::Mirror, -0.25f) == 1.5f); // texels -2 -> 1 and -1 -> 0
        CHECK(linear_u(s, M::Mirror, 2.25f) == 1.5f);
    }
    SECTION("clamp") {
        CHECK(linear_u(s, M::Clamp, 0.0f) == 1.0f);
        CHECK(linear_u(s, M::Clamp, 1.0f) == 8.0f);
        CHECK(linear_u(s, M::Clamp, -0.75f) == 1.0f);
        CHECK(linear_u(s, M::Clamp, 1.75f) == 8.0f);
    }
    SECTION("border") {
        SamplerState b = sampler(Filter::Linear, M::Border);
        b.border_color = {0.5f, 0.25f, 0.125f, 0.0f};
        const TextureView v(s);
        CHECK_VEC4(v.SampleLevel(b, {0.0f, 0.5f}, 0.0f), 0.75f, 0, 0, 1);  // half border, half texel 0
        CHECK_VEC4(v.SampleLevel(b, {1.0f, 0.5f}, 0.0f), 4.25f, 0, 0, 1);  // half texel 3, half border
        CHECK_VEC4(v.SampleLevel(b, {1.5f, 0.5f}, 0.0f), 0.5f, 0, 0, 1);   // all border
        CHECK_VEC4(v.SampleLevel(b, {-1.0f, 0.5f}, 0.0f), 0.5f, 0, 0, 1);
    }
    SECTION("mirror once") {
        CHECK(linear_u(s, M::MirrorOnce, -0.25f) == 1.5f);
        CHECK(linear_u(s, M::MirrorOnce, 1.25f) == 8.0f);
        CHECK(linear_u(s, M::MirrorOnce, -1.0f) == 8.0f);
        CHECK(linear_u(s, M::MirrorOnce, -0.5f) == 3.0f);  // texels -3 -> 2 and -2 -> 1
    }
}

TEST_CASE("border colour is clamped to UNORM for 8-bit formats", "[texture]") {
    Surface c(1, 1, Format::R8G8B8A8_UNORM);
    c.clear({0, 0, 0, 0});
    SamplerState b = sampler(Filter::Point, TextureAddressMode::Border, TextureAddressMode::Border);
    b.border_color = {2.0f, -1.0f, 0.5f, 1.0f};
    CHECK_VEC4(TextureView(c).SampleLevel(b, {2.0f, 2.0f}, 0.0f), 1.0f, 0.0f, 0.5f, 1.0f);

    Surface g(1, 1, Format::R8_UNORM);
    CHECK_VEC4(TextureView(g).SampleLevel(b, {2.0f, 2.0f}, 0.0f), 1.0f, 0.0f, 0.0f, 1.0f);
}

TEST_CASE("NaN coordinates sample texel 0, as the spec's float-to-fixed conversion", "[texture]") {
    const Surface s = row4();
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    CHECK(point_u(s, TextureAddressMode::Wrap, nan) == 1.0f);
    CHECK(point_u(s, TextureAddressMode::Clamp, nan) == 1.0f);
    CHECK(point_u(s, TextureAddressMode::Wrap, inf) == 1.0f);  // frac(inf) is NaN
    CHECK(point_u(s, TextureAddressMode::Clamp, inf) == 8.0f);
    CHECK(point_u(s, TextureAddressMode::Clamp, -inf) == 1.0f);
    // In border mode too NaN is texel 0, not the border.
    SamplerState b = sampler(Filter::Point, TextureAddressMode::Border);
    b.border_color = {0.5f, 0, 0, 1};
    CHECK(TextureView(s).SampleLevel(b, {nan, 0.5f}, 0.0f).x == 1.0f);
    b.filter = Filter::Linear;
    CHECK(TextureView(s).SampleLevel(b, {nan, 0.5f}, 0.0f).x == 1.0f);  // s = 0: all weight on texel 0
}

TEST_CASE("mip chain sizes: floor(size / 2) per level, at least 1", "[texture]") {
    const auto sizes = [](int w, int h) {
        Texture2D t(Surface(w, h, Format::R8G8B8A8_UNORM));
        t.generate_mips();
        std::vector<std::pair<int, int>> out;
        for (int i = 0; i < t.mip_levels(); ++i) out.emplace_back(t.level(i).width(), t.level(i).height());
        return out;
    };
    using P = std::vector<std::pair<int, int>>;
    CHECK(sizes(1, 1) == P{{1, 1}});
    CHECK(sizes(2, 2) == P{{2, 2}, {1, 1}});
    CHECK(sizes(7, 3) == P{{7, 3}, {3, 1}, {1, 1}});
    CHECK(sizes(5, 8) == P{{5, 8}, {2, 4}, {1, 2}, {1, 1}});
    CHECK(sizes(16, 4) == P{{16, 4}, {8, 2}, {4, 1}, {2, 1}, {1, 1}});
    CHECK(sizes(640, 360) == P{{640, 360}, {320, 180}, {160, 90}, {80, 45}, {40, 22}, {20, 11}, {10, 5}, {5, 2},
                               {2, 1}, {1, 1}});
    CHECK(tessera::pipeline::full_mip_count(256, 256) == 9);
    CHECK(tessera::pipeline::full_mip_count(512, 1) == 10);

    // GetDimensions per level, and for a level out of range (0 x 0, count still given).
    Texture2D t(Surface(5, 8, Format::R32_FLOAT));
    t.generate_mips();
    int w = -1, h = -1, levels = -1;
    t.GetDimensions(1, w, h, levels);
    CHECK((w == 2 && h == 4 && levels == 4));
    t.GetDimensions(4, w, h, levels);
    CHECK((w == 0 && h == 0 && levels == 4));
    t.GetDimensions(-1, w, h, levels);
    CHECK((w == 0 && h == 0 && levels == 4));
    t.GetDimensions(w, h);
    CHECK((w == 5 && h == 8));
}

TEST_CASE("generate_mips box-filters each level from the one above", "[texture]") {
    SECTION("even sizes average 2 x 2 blocks") {
        Texture2D t(r32(4, 2, {1, 2, 4, 8, 16, 32, 64, 128}));
        t.generate_mips();
        REQUIRE(t.mip_levels() == 3);
        CHECK(t.level(1).load(0, 0).x == 12.75f);  // (1 + 2 + 16 + 32) / 4
        CHECK(t.level(1).load(1, 0).x == 51.0f);   // (4 + 8 + 64 + 128) / 4
        CHECK(t.level(2).load(0, 0).x == 31.875f); // (12.75 + 51) / 2
    }
    SECTION("odd sizes sample at the destination texel's centre, unshifted") {
        // 5 -> 2: centres at source 0.75 and 3.25 (less 0.5): 0.25*1 + 0.75*2 and 0.75*8 + 0.25*16.
        Texture2D t(r32(5, 1, {1, 2, 4, 8, 16}));
        t.generate_mips();
        REQUIRE(t.mip_levels() == 3);
        CHECK(t.level(1).load(0, 0).x == 1.75f);
        CHECK(t.level(1).load(1, 0).x == 10.0f);
        CHECK(t.level(2).load(0, 0).x == 5.875f);
        // 3 -> 1: the centre of the middle texel.
        Texture2D three(r32(3, 1, {1, 2, 4}));
        three.generate_mips();
        CHECK(three.level(1).load(0, 0).x == 2.0f);
    }
    SECTION("UNORM8 rounds each level to 8 bits") {
        Surface s(2, 2, Format::R8G8B8A8_UNORM);
        const std::uint8_t r[4] = {10, 20, 30, 41};  // mean 25.25 -> 25
        const std::uint8_t g[4] = {0, 255, 255, 255};  // mean 191.25 -> 191
        for (int i = 0; i < 4; ++i) {
            std::byte* p = s.texel_address(i % 2, i / 2);
            p[0] = std::byte(r[i]);
            p[1] = std::byte(g[i]);
            p[2] = std::byte(255);
            p[3] = std::byte(0);
        }
        Texture2D t(std::move(s));
        t.generate_mips();
        const std::byte* p = t.level(1).texel_address(0, 0);
        CHECK(int(p[0]) == 25);
        CHECK(int(p[1]) == 191);
        CHECK(int(p[2]) == 255);
        CHECK(int(p[3]) == 0);
    }
    SECTION("a second call rebuilds the chain from level 0") {
        Texture2D t(r32(2, 2, {1, 2, 4, 8}));
        t.generate_mips();
        t.level(0).clear({2, 0, 0, 1});
        t.generate_mips();
        REQUIRE(t.mip_levels() == 2);
        CHECK(t.level(1).load(0, 0).x == 2.0f);
    }
    SECTION("errors") {
        Texture2D empty;
        CHECK_THROWS_AS(empty.generate_mips(), std::logic_error);
        Texture2D depth(Surface(4, 4, Format::D32_FLOAT));
        CHECK_THROWS_WITH(depth.generate_mips(), Catch::Contains("D32_FLOAT"));
    }
}

TEST_CASE("LOD from derivatives selects the mip level", "[texture]") {
    const Texture2D t = level_index_chain();
    REQUIRE(t.mip_levels() == 5);
    const SamplerState mip_point = sampler(Filter::Linear, TextureAddressMode::Wrap, TextureAddressMode::Wrap);
    const glm::vec2 uv{0.5f, 0.5f};  // weights 1/4 (or 1) on every level: constants come back exact
    const auto level_for = [&](const SamplerState& s, glm::vec2 ddx, glm::vec2 ddy) {
        return t.Sample(s, uv, ddx, ddy).x;
    };

    CHECK(level_for(mip_point, {texel16, 0}, {0, texel16}) == 0.0f);          // one texel per pixel
    CHECK(level_for(mip_point, {4 * texel16, 0}, {0, texel16}) == 2.0f);      // four texels
    CHECK(level_for(mip_point, {texel16, 0}, {0, 4 * texel16}) == 2.0f);      // the larger of x and y
    CHECK(level_for(mip_point, {0, 4 * texel16}, {0, 0}) == 2.0f);            // length, not per axis
    CHECK(level_for(mip_point, {2 * texel16, 0}, {0, 2 * texel16}) == 1.0f);
    CHECK(level_for(mip_point, {3 * texel16, 0}, {0, 0}) == 2.0f);            // log2(3) = 1.58 -> nearest 2
    CHECK(level_for(mip_point, {2.5f * texel16, 0}, {0, 0}) == 1.0f);         // log2(2.5) = 1.32 -> 1
    CHECK(level_for(mip_point, {64 * texel16, 0}, {0, 0}) == 4.0f);           // clamped to the chain
    CHECK(level_for(mip_point, {0, 0}, {0, 0}) == 0.0f);                      // log2(0) = -inf: magnify
    CHECK(level_for(mip_point, {0.25f * texel16, 0}, {0, 0}) == 0.0f);        // negative LOD: level 0

    // The same through the free-function spelling and SampleGrad.
    CHECK(tessera::pipeline::Sample(t, mip_point, uv, {4 * texel16, 0}, {0, 0}).x == 2.0f);
    CHECK(tessera::pipeline::SampleGrad(t, mip_point, uv, {4 * texel16, 0}, {0, 0}).x == 2.0f);

    SECTION("mip point rounds the LOD to the nearest level, .5 up") {
        CHECK(t.SampleLevel(mip_point, uv, 1.5f).x == 2.0f);
        CHECK(t.SampleLevel(mip_point, uv, 1.49f).x == 1.0f);
        CHECK(t.SampleLevel(mip_point, uv, 0.5f).x == 1.0f);
        CHECK(t.SampleLevel(mip_point, uv, 3.6f).x == 4.0f);
        CHECK(t.SampleLevel(mip_point, uv, 100.0f).x == 4.0f);
        CHECK(t.SampleLevel(mip_point, uv, -3.0f).x == 0.0f);
    }
    SECTION("MipLODBias is added before the clamps") {
        SamplerState s = mip_point;
        s.mip_lod_bias = 1.0f;
        CHECK(level_for(s, {4 * texel16, 0}, {0, 0}) == 3.0f);
        CHECK(t.SampleLevel(s, uv, 1.0f).x == 2.0f);  // SampleLevel honours the bias too
        s.mip_lod_bias = -1.0f;
        CHECK(level_for(s, {4 * texel16, 0}, {0, 0}) == 1.0f);
    }
    SECTION("MinLOD and MaxLOD clamp; MinLOD wins if above MaxLOD") {
        SamplerState s = mip_point;
        s.max_lod = 1.0f;
        CHECK(level_for(s, {4 * texel16, 0}, {0, 0}) == 1.0f);
        s.max_lod = FLT_MAX;
        s.min_lod = 3.0f;
        CHECK(level_for(s, {texel16, 0}, {0, 0}) == 3.0f);
        s.max_lod = 1.0f;
        CHECK(level_for(s, {texel16, 0}, {0, 0}) == 3.0f);
    }
    SECTION("NaN derivatives: the LOD becomes MaxLOD (NaN never propagates)") {
        const float nan = std::numeric_limits<float>::quiet_NaN();
        CHECK(level_for(mip_point, {nan, 0}, {0, nan}) == 4.0f);
        SamplerState s = mip_point;
        s.max_lod = 2.0f;
        CHECK(level_for(s, {nan, nan}, {nan, nan}) == 2.0f);
    }
    SECTION("CalculateLevelOfDetail") {
        CHECK(t.CalculateLevelOfDetail(mip_point, {4 * texel16, 0}, {0, 0}) == 2.0f);
        CHECK(t.CalculateLevelOfDetail(mip_point, {64 * texel16, 0}, {0, 0}) == 4.0f);
        CHECK(t.CalculateLevelOfDetail(mip_point, {0, 0}, {0, 0}) == 0.0f);
        CHECK(t.CalculateLevelOfDetailUnclamped({64 * texel16, 0}, {0, 0}) == 6.0f);
        CHECK(t.CalculateLevelOfDetailUnclamped({0.25f * texel16, 0}, {0, 0}) == -2.0f);
        CHECK(t.CalculateLevelOfDetailUnclamped({0, 0}, {0, 0}) == -std::numeric_limits<float>::infinity());
        SamplerState s = mip_point;
        s.mip_lod_bias = 0.5f;
        CHECK(t.CalculateLevelOfDetail(s, {2 * texel16, 0}, {0, 0}) == 1.5f);
    }
}

TEST_CASE("trilinear blends the floor and ceil levels by frac(LOD)", "[texture]") {
    const Texture2D t = level_index_chain();
    SamplerState tri = sampler(Filter::Trilinear, TextureAddressMode::Clamp, TextureAddressMode::Clamp);
    const glm::vec2 uv{0.5f, 0.5f};
    CHECK(t.SampleLevel(tri, uv, 1.5f).x == 1.5f);   // halfway between levels 1 and 2
    CHECK(t.SampleLevel(tri, uv, 2.25f).x == 2.25f);
    CHECK(t.SampleLevel(tri, uv, 2.0f).x == 2.0f);
    CHECK(t.SampleLevel(tri, uv, 3.75f).x == 3.75f);
    CHECK(t.SampleLevel(tri, uv, 4.5f).x == 4.0f);   // beyond the chain: the last level
    CHECK(t.SampleLevel(tri, uv, -0.5f).x == 0.0f);
    // From derivatives: two texels (LOD 1) plus a bias of 0.5.
    tri.mip_lod_bias = 0.5f;
    CHECK(t.Sample(tri, uv, {2 * texel16, 0}, {0, 2 * texel16}).x == 1.5f);
    // Mip linear with point min/mag: the blend of the two levels' nearest texels.
    SamplerState mip_only = sampler(Filter::MinMagPointMipLinear, TextureAddressMode::Clamp);
    CHECK(t.SampleLevel(mip_only, uv, 0.25f).x == 0.25f);
}

TEST_CASE("magnification (LOD <= 0) uses the mag filter, minification the min filter", "[texture]") {
    Texture2D t(r32(4, 4, {1, 2, 4, 8, 1, 2, 4, 8, 1, 2, 4, 8, 1, 2, 4, 8}));
    t.generate_mips();
    const glm::vec2 uv{0.25f, 0.5f};  // halfway between texels 0 and 1 of level 0
    const SamplerState min_linear_mag_point = sampler(Filter::MinLinearMagMipPoint, TextureAddressMode::Clamp);
    const SamplerState min_point_mag_linear = sampler(Filter::MinPointMagLinearMipPoint, TextureAddressMode::Clamp);
    CHECK(t.SampleLevel(min_linear_mag_point, uv, 0.0f).x == 2.0f);   // magnify: point
    CHECK(t.SampleLevel(min_linear_mag_point, uv, 0.25f).x == 1.5f);  // minify at level 0: linear
    CHECK(t.SampleLevel(min_point_mag_linear, uv, 0.0f).x == 1.5f);
    CHECK(t.SampleLevel(min_point_mag_linear, uv, 0.25f).x == 2.0f);
}

TEST_CASE("comparison sampling compares per texel, then filters the 0/1 results", "[texture]") {
    // Depth map (0,0)=0.25 (1,0)=0.5 (0,1)=0.75 (1,1)=1.0.
    Surface depth(2, 2, Format::D32_FLOAT);
    depth.store_depth(0, 0, 0.25f);
    depth.store_depth(1, 0, 0.5f);
    depth.store_depth(0, 1, 0.75f);
    depth.store_depth(1, 1, 1.0f);
    const TextureView shadow(depth);

    SamplerState point = sampler(Filter::ComparisonPoint, TextureAddressMode::Clamp, TextureAddressMode::Clamp);
    point.comparison_func = ComparisonFunc::LessEqual;
    SamplerState pcf = point;
    pcf.filter = Filter::ComparisonLinear;

    SECTION("point: one compare, reference {func} texel") {
        CHECK(shadow.SampleCmpLevelZero(point, {0.25f, 0.25f}, 0.25f) == 1.0f);  // LessEqual at equality
        CHECK(shadow.SampleCmpLevelZero(point, {0.25f, 0.25f}, 0.3f) == 0.0f);
        CHECK(shadow.SampleCmpLevelZero(point, {0.75f, 0.25f}, 0.3f) == 1.0f);
        SamplerState less = point;
        less.comparison_func = ComparisonFunc::Less;
        CHECK(shadow.SampleCmpLevelZero(less, {0.25f, 0.25f}, 0.25f) == 0.0f);  // Less fails at equality
        SamplerState greater = point;
        greater.comparison_func = ComparisonFunc::Greater;
        CHECK(shadow.SampleCmpLevelZero(greater, {0.25f, 0.25f}, 0.3f) == 1.0f);
        SamplerState never = point, always = point;
        never.comparison_func = ComparisonFunc::Never;
        always.comparison_func = ComparisonFunc::Always;
        CHECK(shadow.SampleCmpLevelZero(never, {0.25f, 0.25f}, 0.0f) == 0.0f);
        CHECK(shadow.SampleCmpLevelZero(always, {0.25f, 0.25f}, 2.0f) == 1.0f);
    }
    SECTION("linear: bilinear-weighted 2 x 2 compares (PCF)") {
        CHECK(shadow.SampleCmpLevelZero(pcf, {0.5f, 0.5f}, 0.5f) == 0.75f);  // 0.5, 0.75, 1.0 pass
        CHECK(shadow.SampleCmpLevelZero(pcf, {0.5f, 0.5f}, 0.6f) == 0.5f);   // 0.75, 1.0 pass
        CHECK(shadow.SampleCmpLevelZero(pcf, {0.5f, 0.5f}, 1.5f) == 0.0f);
        // Filtering the depth first would give 0.625 and a pass (1): PCF is not that.
        CHECK(shadow.SampleLevel(sampler(Filter::Linear, TextureAddressMode::Clamp), {0.5f, 0.5f}, 0.0f).x ==
              0.625f);
        // Weights at (0.375, 0.625): (0,0) 3/16, (0,1) 9/16, (1,0) 1/16, (1,1) 3/16; 0.75 and 1.0 pass.
        CHECK(shadow.SampleCmpLevelZero(pcf, {0.375f, 0.625f}, 0.6f) == 0.75f);
        // Reference 0.5 also passes at (1,0) (equality): + 1/16.
        CHECK(shadow.SampleCmpLevelZero(pcf, {0.375f, 0.625f}, 0.5f) == 0.8125f);
    }
    SECTION("border texels compare the border colour's red") {
        SamplerState b = pcf;
        b.address_u = TextureAddressMode::Border;
        b.address_v = TextureAddressMode::Border;
        b.border_color = {1.0f, 0, 0, 0};
        CHECK(shadow.SampleCmpLevelZero(b, {-1.0f, -1.0f}, 0.5f) == 1.0f);
        CHECK(shadow.SampleCmpLevelZero(b, {0.0f, 0.25f}, 0.5f) == 0.5f);  // half border (pass), half 0.25 (fail)
        b.border_color = {0.0f, 0, 0, 0};
        CHECK(shadow.SampleCmpLevelZero(b, {-1.0f, -1.0f}, 0.5f) == 0.0f);
    }
    SECTION("SampleCmp takes derivatives; one texel per pixel is level 0") {
        CHECK(shadow.SampleCmp(pcf, {0.5f, 0.5f}, 0.5f, {0.5f, 0}, {0, 0.5f}) == 0.75f);
        CHECK(tessera::pipeline::SampleCmp(depth, pcf, {0.5f, 0.5f}, 0.6f, {0.5f, 0}, {0, 0.5f}) == 0.5f);
        CHECK(tessera::pipeline::SampleCmpLevelZero(depth, point, {0.25f, 0.25f}, 0.25f) == 1.0f);
    }
    SECTION("UNORM formats quantize the reference to 8 bits first") {
        Surface g(1, 1, Format::R8_UNORM);
        g.texel_address(0, 0)[0] = std::byte(128);
        SamplerState eq = point;
        eq.comparison_func = ComparisonFunc::Equal;
        CHECK(TextureView(g).SampleCmpLevelZero(eq, {0.5f, 0.5f}, 0.5f) == 1.0f);  // 0.5 -> 127.5 -> 128
        Surface f(1, 1, Format::R32_FLOAT);
        f.store(0, 0, {128.0f / 255.0f, 0, 0, 1});
        CHECK(TextureView(f).SampleCmpLevelZero(eq, {0.5f, 0.5f}, 0.5f) == 0.0f);  // float: as is
    }
}

TEST_CASE("sampling a depth surface returns the depth in x", "[texture]") {
    Surface depth(2, 1, Format::D32_FLOAT);
    depth.store_depth(0, 0, 0.25f);
    depth.store_depth(1, 0, 0.75f);
    const TextureView v(depth);
    CHECK_VEC4(v.SampleLevel(sampler(Filter::Point, TextureAddressMode::Clamp), {0.75f, 0.5f}, 0.0f), 0.75f, 0, 0,
               1);
    CHECK_VEC4(v.SampleLevel(sampler(Filter::Linear, TextureAddressMode::Clamp), {0.5f, 0.5f}, 0.0f), 0.5f, 0, 0, 1);
    CHECK_VEC4(v.Load({1, 0, 0}), 0.75f, 0, 0, 1);
}

TEST_CASE("Load reads texels unfiltered, out of range gives 0", "[texture]") {
    Texture2D t(row4());
    t.generate_mips();
    CHECK_VEC4(t.Load({1, 0, 0}), 2, 0, 0, 1);
    CHECK_VEC4(t.Load({0, 0, 1}), 1.5f, 0, 0, 1);
    // Out of range: 0 in the format's channel, the default 1 in alpha (D3D11 ld).
    CHECK_VEC4(t.Load({4, 0, 0}), 0, 0, 0, 1);
    CHECK_VEC4(t.Load({-1, 0, 0}), 0, 0, 0, 1);
    CHECK_VEC4(t.Load({0, 1, 0}), 0, 0, 0, 1);
    CHECK_VEC4(t.Load({0, 0, 3}), 0, 0, 0, 1);
    CHECK_VEC4(t.Load({0, 0, -1}), 0, 0, 0, 1);
    CHECK_VEC4(t.Load({1, 0, 2}), 0, 0, 0, 1);  // level 2 is 1 x 1

    Surface rgba(2, 2, Format::R8G8B8A8_UNORM);
    rgba.clear({1, 1, 1, 1});
    CHECK_VEC4(TextureView(rgba).Load({1, 1, 0}), 1, 1, 1, 1);
    CHECK_VEC4(TextureView(rgba).Load({2, 1, 0}), 0, 0, 0, 0);  // four channels: all 0
    CHECK_VEC4(tessera::pipeline::Load(rgba, {0, -5, 0}), 0, 0, 0, 0);
}

TEST_CASE("nothing bound: loads and samples return 0", "[texture]") {
    const TextureView none;
    const SamplerState s;
    CHECK_FALSE(none.bound());
    CHECK_VEC4(none.Load({0, 0, 0}), 0, 0, 0, 0);
    CHECK_VEC4(none.Sample(s, {0.5f, 0.5f}, {0, 0}, {0, 0}), 0, 0, 0, 0);
    CHECK_VEC4(none.SampleLevel(s, {0.5f, 0.5f}, 0.0f), 0, 0, 0, 0);
    CHECK(none.SampleCmpLevelZero(s, {0.5f, 0.5f}, 0.5f) == 0.0f);
    int w = -1, h = -1, levels = -1;
    none.GetDimensions(0, w, h, levels);
    CHECK((w == 0 && h == 0 && levels == 0));
    // An empty texture and an empty surface view as nothing bound.
    const Texture2D empty;
    CHECK_FALSE(TextureView(empty).bound());
    const Surface empty_surface;
    CHECK_FALSE(TextureView(empty_surface).bound());
}

TEST_CASE("8-bit pixels: 1 channel is R8, 3 expand to RGBA with alpha 1, 4 copy", "[texture]") {
    using tessera::raster::unorm8_to_float;
    const std::vector<std::uint8_t> rgb = {10, 20, 30, 40, 50, 60};
    const Texture2D t(rgb, 2, 1, 3);
    CHECK(t.format() == Format::R8G8B8A8_UNORM);
    CHECK(t.mip_levels() == 1);
    CHECK_VEC4(t.Load({0, 0, 0}), unorm8_to_float(10), unorm8_to_float(20), unorm8_to_float(30), 1.0f);
    CHECK_VEC4(t.Load({1, 0, 0}), unorm8_to_float(40), unorm8_to_float(50), unorm8_to_float(60), 1.0f);

    const std::vector<std::uint8_t> grey = {0, 255, 51};
    const Texture2D g(grey, 1, 3, 1);
    CHECK(g.format() == Format::R8_UNORM);
    CHECK_VEC4(g.Load({0, 1, 0}), 1.0f, 0, 0, 1);
    CHECK_VEC4(g.Load({0, 2, 0}), unorm8_to_float(51), 0, 0, 1);

    const std::vector<std::uint8_t> rgba = {1, 2, 3, 4};
    const Texture2D c(rgba, 1, 1, 4);
    CHECK_VEC4(c.Load({0, 0, 0}), unorm8_to_float(1), unorm8_to_float(2), unorm8_to_float(3), unorm8_to_float(4));

    CHECK_THROWS_WITH(Texture2D(rgb, 1, 1, 2), Catch::Contains("2 channels"));
    CHECK_THROWS_WITH(Texture2D(rgb, 3, 1, 3), Catch::Contains("6 bytes") && Catch::Contains("expected 9"));
    CHECK_THROWS_AS(Texture2D(rgb, 0, 1, 3), std::invalid_argument);
    CHECK_THROWS_AS(Texture2D(Surface()), std::invalid_argument);
}

// A view is two words, copied freely, and never made from a temporary (it would dangle).
static_assert(std::is_trivially_copyable_v<TextureView>);
static_assert(sizeof(TextureView) <= 2 * sizeof(void*));
static_assert(std::is_convertible_v<const Surface&, TextureView>);
static_assert(std::is_convertible_v<const Texture2D&, TextureView>);
static_assert(!std::is_constructible_v<TextureView, Surface&&>);
static_assert(!std::is_constructible_v<TextureView, Texture2D&&>);

TEST_CASE("a TextureView borrows a surface without copying", "[texture]") {
    Surface target = row4();
    const TextureView v(target);
    CHECK(&v.level(0) == &target);
    CHECK(v.mip_levels() == 1);
    target.store(0, 0, {16, 0, 0, 1});  // a later write is seen through the view
    CHECK(point_u(target, TextureAddressMode::Clamp, 0.125f) == 16.0f);
    CHECK(v.SampleLevel(sampler(Filter::Point, TextureAddressMode::Clamp), {0.125f, 0.5f}, 0.0f).x == 16.0f);
    CHECK_THROWS_AS(v.level(1), std::out_of_range);

    Texture2D t(row4());
    t.generate_mips();
    const TextureView tv = t;
    CHECK(tv.mip_levels() == 3);
    CHECK(&tv.level(2) == &t.level(2));
    CHECK_THROWS_WITH(t.level(3), Catch::Contains("mip level 3"));

    SECTION("a caller-owned chain is checked") {
        std::vector<Surface> chain;
        chain.emplace_back(4, 4, Format::R32_FLOAT);
        chain.emplace_back(2, 2, Format::R32_FLOAT);
        chain.emplace_back(1, 1, Format::R32_FLOAT);
        CHECK(TextureView(std::span<const Surface>(chain)).mip_levels() == 3);
        chain[1] = Surface(2, 1, Format::R32_FLOAT);
        CHECK_THROWS_WITH(TextureView(std::span<const Surface>(chain)), Catch::Contains("level 1 is 2 x 1"));
        chain[1] = Surface(2, 2, Format::R8_UNORM);
        CHECK_THROWS_WITH(TextureView(std::span<const Surface>(chain)), Catch::Contains("R8_UNORM"));
        chain[1] = Surface(2, 2, Format::R32_FLOAT);
        chain.emplace_back(1, 1, Format::R32_FLOAT);
        CHECK_THROWS_WITH(TextureView(std::span<const Surface>(chain)), Catch::Contains("4 levels"));
    }
}

TEST_CASE("a comparison filter's bit does not change Sample", "[texture]") {
    const Surface s = row4();
    SamplerState cmp = sampler(Filter::ComparisonLinear, TextureAddressMode::Clamp);
    cmp.comparison_func = ComparisonFunc::Never;
    CHECK(TextureView(s).SampleLevel(cmp, {0.25f, 0.5f}, 0.0f).x == 1.5f);
}

TEST_CASE("sampler validation names the bad value", "[texture]") {
    using tessera::pipeline::validate;
    using tessera::pipeline::validate_comparison;
    SamplerState s;
    CHECK_NOTHROW(validate(s));
    CHECK_THROWS_WITH(validate_comparison(s), Catch::Contains("not a comparison filter"));
    s.filter = Filter::ComparisonLinear;
    CHECK_NOTHROW(validate_comparison(s));
    s.mip_lod_bias = 16.5f;
    CHECK_THROWS_WITH(validate(s), Catch::Contains("mip_lod_bias 16.5"));
    s.mip_lod_bias = 0.0f;
    s.min_lod = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH(validate(s), Catch::Contains("min_lod is NaN"));
    s.min_lod = 0.0f;
    s.filter = Filter(0x02);
    CHECK_THROWS_WITH(validate(s), Catch::Contains("filter value 2"));
    s.filter = Filter::Point;
    s.address_v = TextureAddressMode(9);
    CHECK_THROWS_WITH(validate(s), Catch::Contains("address_v value 9"));
}

// The sampler is built per format and address-mode pair (both axes Wrap, both Clamp, any other
// pair from the sampler at run time): the specialised code must give the same bits as the
// general one wherever their modes agree.

TEST_CASE("every comparison function, NaN included, as raster::compare decides it", "[texture]") {
    Surface depth(1, 1, Format::D32_FLOAT);
    depth.store_depth(0, 0, 0.5f);
    const TextureView v(depth);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    SamplerState s = sampler(Filter::ComparisonPoint, TextureAddressMode::Clamp, TextureAddressMode::Clamp);
    SamplerState pcf = s;
    pcf.filter = Filter::ComparisonLinear;
    for (int f = 0; f <= int(ComparisonFunc::Always); ++f) {
        s.comparison_func = pcf.comparison_func = ComparisonFunc(f);
        for (const float reference : {0.25f, 0.5f, 0.75f, nan}) {
            const float expected = tessera::raster::compare(ComparisonFunc(f), reference, 0.5f) ? 1.0f : 0.0f;
            CHECK(v.SampleCmpLevelZero(s, {0.5f, 0.5f}, reference) == expected);
            CHECK(v.SampleCmpLevelZero(pcf, {0.3f, 0.7f}, reference) == expected);  // all four taps the one texel
        }
    }
    // A NaN texel: only NotEqual and Always pass.
    depth.store_depth(0, 0, nan);
    s.comparison_func = ComparisonFunc::NotEqual;
    CHECK(v.SampleCmpLevelZero(s, {0.5f, 0.5f}, 0.5f) == 1.0f);
    s.comparison_func = ComparisonFunc::LessEqual;
    CHECK(v.SampleCmpLevelZero(s, {0.5f, 0.5f}, 0.5f) == 0.0f);
    s.comparison_func = ComparisonFunc::GreaterEqual;
    CHECK(v.SampleCmpLevelZero(s, {0.5f, 0.5f}, 0.5f) == 0.0f);
}

TEST_CASE("wrap at the edges of [0, 1], for large coordinates and for sizes not a power of two", "[texture]") {
    using M = TextureAddressMode;
    const Surface s = r32(3, 1, {1, 2, 4});
    const float below_one = std::nextafter(1.0f, 0.0f);
    CHECK(point_u(s, M::Wrap, 1.0f) == 1.0f);        // frac(1) = 0
    CHECK(point_u(s, M::Wrap, below_one) == 4.0f);
    CHECK(point_u(s, M::Wrap, -1e-9f) == 1.0f);      // -1e-9 - floor(-1e-9) rounds to 1: texel 3 wraps to 0
    CHECK(point_u(s, M::Wrap, 3.0f + 0.5f) == 2.0f);
    CHECK(point_u(s, M::Wrap, 16777216.0f) == 1.0f);  // 2^24 is whole: frac 0
    CHECK(point_u(s, M::Wrap, -4194304.5f) == 2.0f);  // -(2^22 + 0.5): frac 0.5
    CHECK(linear_u(s, M::Wrap, 0.0f) == 2.5f);        // texels 2 and 0, half each
    CHECK(linear_u(s, M::Wrap, 1.0f) == 2.5f);
    CHECK(linear_u(s, M::Wrap, 5.0f / 6.0f) == 4.0f);  // texel 2's centre
    CHECK(linear_u(s, M::Wrap, -1.0f / 6.0f) == 4.0f);
}

TEST_CASE("the specialised Wrap and Clamp sampling matches the general sampling bit for bit", "[texture]") {
    using M = TextureAddressMode;
    // A 13 x 11 RGBA8 chain of varied bytes, and an R32 one: sizes not powers of two, odd levels.
    Surface rgba(13, 11, Format::R8G8B8A8_UNORM);
    Surface grey(13, 11, Format::R32_FLOAT);
    std::uint32_t state = 1;
    for (int y = 0; y < 11; ++y) {
        for (int x = 0; x < 13; ++x) {
            std::byte* p = rgba.texel_address(x, y);
            for (int c = 0; c < 4; ++c) {
                state = state * 1664525u + 1013904223u;
                p[c] = std::byte(state >> 24);
            }
            grey.store(x, y, glm::vec4(float(state >> 8) / 16777216.0f, 0, 0, 1));
        }
    }
    Texture2D colour(std::move(rgba)), depth(std::move(grey));
    colour.generate_mips();
    depth.generate_mips();
    // On the v axis the second mode gives the same texels as the first for v in (0.25, 0.75) at
    // every level (both texels of every bilinear footprint inside): the pair (first, first) takes
    // the specialised code, (first, second) the general.
    const std::pair<M, M> pairs[] = {{M::Wrap, M::Mirror}, {M::Clamp, M::MirrorOnce}};
    const Filter filters[] = {Filter::Point, Filter::Linear, Filter::Trilinear, Filter::MinLinearMagPointMipLinear};
    int compared = 0;
    for (const auto& [mode, other] : pairs) {
        for (const Filter filter : filters) {
            const SamplerState special = sampler(filter, mode, mode);
            const SamplerState general = sampler(filter, mode, other);
            SamplerState cmp_special = special, cmp_general = general;
            cmp_special.filter = cmp_general.filter = Filter(unsigned(filter) | 0x80u);
            cmp_special.comparison_func = cmp_general.comparison_func = ComparisonFunc::LessEqual;
            for (int i = 0; i < 200; ++i) {
                state = state * 1664525u + 1013904223u;
                const float u = float(int(state >> 8) % 8000 - 4000) / 1000.0f;  // -4 .. 4
                const float v = 0.3f + 0.4f * float(state & 0xff) / 256.0f;
                const float lod = float(int(state >> 16) % 500 - 100) / 100.0f;  // -1 .. 4
                const glm::vec4 a = colour.SampleLevel(special, {u, v}, lod);
                const glm::vec4 b = colour.SampleLevel(general, {u, v}, lod);
                CHECK((a.x == b.x && a.y == b.y && a.z == b.z && a.w == b.w));
                const glm::vec2 ddx{std::exp2(lod) / 13.0f, 0.0f}, ddy{0.0f, std::exp2(lod) / 11.0f};
                CHECK(depth.Sample(special, {u, v}, ddx, ddy).x == depth.Sample(general, {u, v}, ddx, ddy).x);
                CHECK(depth.SampleCmp(cmp_special, {u, v}, 0.5f, ddx, ddy) ==
                      depth.SampleCmp(cmp_general, {u, v}, 0.5f, ddx, ddy));
                ++compared;
            }
        }
    }
    CHECK(compared == 1600);
}

TEST_CASE("the inlined point sampling matches the format kernels bit for bit", "[texture]") {
    using M = TextureAddressMode;
    namespace detail = tessera::pipeline::detail;
    std::uint32_t state = 7;
    const auto next = [&] { return state = state * 1664525u + 1013904223u; };
    const float specials[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(), 0.0f, -0.0f, 1.0f, -1.0f, 10.0f, -10.5f,
                              16777216.0f, -8388609.0f, 1.0f - FLT_EPSILON / 2.0f, 0.5f / 13.0f};
    int compared = 0;
    for (const Format format : {Format::R8_UNORM, Format::R8G8B8A8_UNORM, Format::R32_FLOAT,
                                Format::R32G32B32A32_FLOAT, Format::D32_FLOAT}) {
        Surface level0(13, 11, format);
        for (std::byte& b : level0.bytes()) b = std::byte(next() >> 24 & 0x3f);  // finite floats too
        Texture2D chain(level0);
        if (format != Format::D32_FLOAT) chain.generate_mips();
        const Texture2D single(std::move(level0));
        for (const TextureView tex : {single.view(), chain.view()}) {
            for (const M mode : {M::Clamp, M::Wrap}) {
                for (const Filter filter : {Filter::Point, Filter::MinLinearMagMipPoint, Filter::ComparisonPoint}) {
                    const SamplerState ss = sampler(filter, mode, mode);
                    for (int i = 0; i < 400; ++i) {
                        next();
                        glm::vec2 uv{float(int(state >> 8) % 30000 - 15000) / 1000.0f,
                                     float(int(next() >> 8) % 3000 - 1000) / 1000.0f};
                        if (i < 13 * 13) uv = {specials[i % 13], specials[i / 13]};
                        const float lod = float(int(next() >> 16) % 400 - 200) / 100.0f;  // -2 .. 2
                        const glm::vec4 fast = tex.SampleLevel(ss, uv, lod);
                        const glm::vec4 kernel = detail::kernels_for(format, ss).sample(
                            tex.levels().data(), tex.mip_levels(), ss, uv, detail::bias_and_clamp_lod(lod, ss));
                        CHECK(std::memcmp(&fast, &kernel, sizeof fast) == 0);
                        ++compared;
                    }
                }
            }
        }
    }
    CHECK(compared == 5 * 2 * 2 * 3 * 400);
}

TEST_CASE("a trilinear RGBA8 sample is the blend of the two levels' bilinear samples", "[texture]") {
    // Level 0 all 64, level 1 all 192 (in 8 bits), so the blend is exact to compute by hand.
    std::vector<Surface> chain;
    chain.emplace_back(4, 4, Format::R8G8B8A8_UNORM);
    chain.emplace_back(2, 2, Format::R8G8B8A8_UNORM);
    chain.emplace_back(1, 1, Format::R8G8B8A8_UNORM);
    chain[0].clear(glm::vec4(64.0f / 255.0f));
    chain[1].clear(glm::vec4(192.0f / 255.0f));
    chain[2].clear(glm::vec4(1.0f));
    const TextureView v{std::span<const Surface>(chain)};
    const SamplerState tri = sampler(Filter::Trilinear, TextureAddressMode::Wrap, TextureAddressMode::Wrap);
    const float l0 = tessera::raster::unorm8_to_float(64), l1 = tessera::raster::unorm8_to_float(192);
    // LOD 0.25: bilinear weights of one texel value sum to (at most a rounding from) 1 per level.
    const glm::vec4 c = v.SampleLevel(tri, {0.375f, 0.625f}, 0.25f);
    CHECK(c.x == Approx(l0 * 0.75f + l1 * 0.25f).epsilon(1e-6));
    CHECK((c.x == c.y && c.y == c.z && c.z == c.w));
    // Through the derivatives: two texels of level 0 per pixel is LOD 1 exactly, level 1 alone.
    const glm::vec4 d = v.Sample(tri, {0.375f, 0.625f}, {0.5f, 0.0f}, {0.0f, 0.5f});
    CHECK(d.x == Approx(l1).epsilon(1e-6));
}
