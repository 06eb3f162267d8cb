// SIMD lanes (pipeline/lanes.hpp): lane-wise arithmetic and masks against one float, texture
// sampling on lanes against one-lane samples, the shaders with a lane pixel stage against their
// one-lane calls on the same inputs, and whole draws and frames byte-identical for every width.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipeline/back_end.hpp"
#include "pipeline/front_end.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "raster/thread_pool.hpp"
#include "scene/camera.hpp"
#include "scene/frame.hpp"
#include "scene/meshes.hpp"
#include "scene/surface_image.hpp"
#include "raster_harness.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/depth_blur_shader.hpp"
#include "shaders_cpp/depth_shader.hpp"
#include "shaders_cpp/geometry_shader.hpp"
#include "shaders_cpp/horizontal_blur_shader.hpp"
#include "shaders_cpp/light_shader.hpp"
#include "shaders_cpp/shadow_shader.hpp"
#include "shaders_cpp/tessellation_quad_shader.hpp"
#include "shaders_cpp/texture_shader.hpp"
#include "shaders_cpp/vertical_blur_shader.hpp"

using namespace tessera;
using pipeline::LaneVec;
using pipeline::Lanes;

namespace {

/// Deterministic floats in [lo, hi), with a few special values mixed in when `specials`.
struct Floats {
    std::uint32_t state = 12345;
    float next(float lo, float hi) {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return lo + (hi - lo) * float(state >> 8) / float(1 << 24);
    }
};

bool same_bits(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }
bool same_bits(const glm::vec4& a, const glm::vec4& b) {
    return same_bits(a.x, b.x) && same_bits(a.y, b.y) && same_bits(a.z, b.z) && same_bits(a.w, b.w);
}

/// A w x h RGBA32F texture of values that differ per texel and channel.
raster::Surface pattern(int w, int h, raster::Format format = raster::Format::R32G32B32A32_FLOAT) {
    raster::Surface s(w, h, format);
    Floats f;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) s.store(x, y, {f.next(0, 1), f.next(0, 1), f.next(0, 1), f.next(0, 1)});
    return s;
}

/// Calls fn with the FixedSampler of `s` (its state, the filter and the address mode of both
/// axes as template arguments) where `s`'s filter is one of Filters and both its axes one of
/// Clamp, Wrap, Mirror, Border; returns whether it did.
template <pipeline::Filter F, class Fn>
bool with_fixed_modes(const pipeline::SamplerState& s, Fn& fn) {
    using pipeline::TextureAddressMode;
    const auto as = [&]<TextureAddressMode M>() {
        if (s.address_u != M || s.address_v != M) return false;
        fn(pipeline::FixedSampler<F, M>::from(s));
        return true;
    };
    return as.template operator()<TextureAddressMode::Clamp>() || as.template operator()<TextureAddressMode::Wrap>() ||
           as.template operator()<TextureAddressMode::Mirror>() || as.template operator()<TextureAddressMode::Border>();
}
template <pipeline::Filter... Filters, class Fn>
bool with_fixed_sampler(const pipeline::SamplerState& s, Fn&& fn) {
    return ((s.filter == Filters && with_fixed_modes<Filters>(s, fn)) || ...);
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("Lanes: arithmetic, comparisons and select give each lane what one float gives", "[lanes]",
                       ((int N), N), 4, 8, 16) {
    using F = Lanes<N>;
    Floats f;
    const float specials[] = {0.0f, -0.0f, 1.0f, std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN(),
                              1e-40f, -3.5f};
    for (int round = 0; round < 200; ++round) {
        F a, b;
        for (int i = 0; i < N; ++i) {
            a[i] = round % 7 == 0 ? specials[std::size_t(i) % 8] : f.next(-100, 100);
            b[i] = round % 5 == 0 ? specials[std::size_t(i + round) % 8] : f.next(-100, 100);
        }
        const F sum = a + b, difference = a - b, product = a * b, quotient = a / b, affine = F(0.5f) + a * 2.0f + b * b;
        const pipeline::LaneMask<N> less = a < b;
        const F chosen = pipeline::select(less, a, b);
        // Masks joined by & and | (detail::unfoldable's case: a comparison and a NaN test).
        const pipeline::LaneMask<N> both = (a < b) & (a > -50.0f), either = (a > b) | (b != b);
        const F d3d_max = pipeline::select(either, a, b), inside = pipeline::select(both, a, F(7.0f));
        unsigned bits = 0;
        for (int i = 0; i < N; ++i) {
            const float x = a[i], y = b[i];
            CHECK(same_bits(sum[i], x + y));
            CHECK(same_bits(difference[i], x - y));
            CHECK(same_bits(product[i], x * y));
            CHECK(same_bits(quotient[i], x / y));
            CHECK(same_bits(affine[i], 0.5f + x * 2.0f + y * y));
            CHECK(less[i] == (x < y));
            CHECK(same_bits(chosen[i], x < y ? x : y));
            CHECK(both[i] == (x < y && x > -50.0f));
            CHECK(either[i] == (x > y || y != y));
            CHECK(same_bits(d3d_max[i], x > y || y != y ? x : y));
            CHECK(same_bits(inside[i], x < y && x > -50.0f ? x : 7.0f));
            bits |= (x < y ? 1u : 0u) << i;
        }
        CHECK(less.bits() == bits);
        CHECK(pipeline::LaneMask<N>::from_bits(bits).bits() == bits);
        const pipeline::LaneMask<N> from_bits = pipeline::LaneMask<N>::from_bits(bits);
        for (int i = 0; i < N; ++i) CHECK(from_bits[i] == less[i]);
        CHECK(pipeline::any(less) == (bits != 0));
        CHECK(pipeline::all(less) == (bits == (1u << N) - 1u));
    }
}

TEMPLATE_TEST_CASE_SIG("Texture sampling on lanes: each lane is the one-lane sample, bit for bit", "[lanes][texture]",
                       ((int N), N), 4, 8, 16) {
    // Every format (the point path gathers and converts each in vector form), float and UNORM mips.
    const auto format = GENERATE(raster::Format::R32G32B32A32_FLOAT, raster::Format::R8G8B8A8_UNORM,
                                 raster::Format::R32_FLOAT, raster::Format::D32_FLOAT, raster::Format::R8_UNORM);
    INFO("format " << raster::format_name(format));
    // Derivatives up to 0.3 reach LODs between the levels; up to 8, past the last level too.
    const float spread = GENERATE(0.3f, 8.0f);
    // Derivatives per lane (lanes at different levels), or one set for every lane (one level:
    // the trilinear filter's shared-level path), or that with the last lane far off and not
    // live (it may not pull the others off that path, nor read outside the level).
    const int shared = GENERATE(0, 1, 2);
    INFO("shared derivatives " << shared);
    const int outlier = shared == 2 ? N - 1 : -1;
    // Coordinates anywhere (lanes clamp and wrap at the edges, one is NaN), or all well inside
    // the level, where a bilinear footprint's two texels of a row are side by side in every lane
    // (the trilinear filter reads them as pairs).
    const bool inside = GENERATE(false, true);
    INFO("inside " << inside);
    const float low = inside ? 0.2f : -1.5f, high = inside ? 0.8f : 2.5f;
    // SampleLevel magnified, or minified (one level: level 0 by the min filter; a chain: past it).
    const float lod = spread > 1.0f ? 1.3f : 0.0f;
    const raster::Surface level = pattern(13, 7, format);
    pipeline::Texture2D mipped(pattern(16, 16, format == raster::Format::D32_FLOAT ? raster::Format::R32_FLOAT : format));
    mipped.generate_mips();
    Floats f;
    using pipeline::TextureAddressMode;
    for (const auto filter : {pipeline::Filter::MinMagMipPoint, pipeline::Filter::MinMagLinearMipPoint, pipeline::Filter::MinMagMipLinear, pipeline::Filter::MinPointMagLinearMipPoint}) {
        for (const auto address : {TextureAddressMode::Clamp, TextureAddressMode::Wrap, TextureAddressMode::Mirror}) {
            pipeline::SamplerState sampler;
            sampler.filter = filter;
            sampler.address_u = sampler.address_v = address;
            for (const pipeline::TextureView view : {pipeline::TextureView(level), pipeline::TextureView(mipped)}) {
                LaneVec<2, Lanes<N>> uv, dx, dy;
                for (int i = 0; i < N; ++i) {
                    uv.x[i] = f.next(low, high);
                    uv.y[i] = i == 3 && !inside ? std::numeric_limits<float>::quiet_NaN() : f.next(low, high);
                    dx.x[i] = f.next(-spread, spread);
                    dx.y[i] = f.next(-spread, spread);
                    dy.x[i] = f.next(-spread, spread);
                    dy.y[i] = f.next(-spread, spread);
                    if (shared > 0 && i > 0) {
                        const float far = i == outlier ? 64.0f : 1.0f;
                        dx.x[i] = dx.x[0] * far;
                        dx.y[i] = dx.y[0] * far;
                        dy.x[i] = dy.x[0] * far;
                        dy.y[i] = dy.y[0] * far;
                    }
                }
                const pipeline::ScopedLiveLanes live(outlier >= 0 ? ~(1u << outlier) : ~0u);
                const LaneVec<4, Lanes<N>> level_samples = view.SampleLevel(sampler, uv, lod);
                const LaneVec<4, Lanes<N>> grad_samples = view.Sample(sampler, uv, dx, dy);
                for (int i = 0; i < N; ++i) {
                    if (i == outlier) continue;
                    INFO("filter " << int(filter) << ", address " << int(address) << ", lane " << i);
                    CHECK(same_bits(pipeline::lane(level_samples, i), view.SampleLevel(sampler, pipeline::lane(uv, i), lod)));
                    CHECK(same_bits(pipeline::lane(grad_samples, i),
                                    view.Sample(sampler, pipeline::lane(uv, i), pipeline::lane(dx, i), pipeline::lane(dy, i))));
                }
                // The same state fixed at compile time (its own kernels, or the fallback): the same bits.
                using pipeline::Filter;
                const bool fixed = with_fixed_sampler<Filter::MinMagMipPoint, Filter::MinMagLinearMipPoint, Filter::MinMagMipLinear,
                                                      Filter::MinPointMagLinearMipPoint>(sampler, [&](const auto& fixed_sampler) {
                    const LaneVec<4, Lanes<N>> fixed_level = view.SampleLevel(fixed_sampler, uv, lod);
                    const LaneVec<4, Lanes<N>> fixed_grad = view.Sample(fixed_sampler, uv, dx, dy);
                    for (int i = 0; i < N; ++i) {
                        if (i == outlier) continue;
                        INFO("fixed: filter " << int(filter) << ", address " << int(address) << ", lane " << i);
                        CHECK(same_bits(pipeline::lane(fixed_level, i), pipeline::lane(level_samples, i)));
                        CHECK(same_bits(pipeline::lane(fixed_grad, i), pipeline::lane(grad_samples, i)));
                    }
                });
                REQUIRE(fixed);
            }
        }
    }
}

TEMPLATE_TEST_CASE_SIG("Comparison sampling on lanes: each active lane is the one-lane sample, the others 0",
                       "[lanes][texture]", ((int N), N), 4, 8, 16) {
    // The vector kernel (Clamp, R32_FLOAT or D32_FLOAT, level 0) and the fallbacks (other
    // address modes and formats, a mip chain read past level 0) against the one-lane call.
    const auto format = GENERATE(raster::Format::D32_FLOAT, raster::Format::R32_FLOAT, raster::Format::R8_UNORM);
    INFO("format " << raster::format_name(format));
    const raster::Surface level = pattern(13, 7, format);
    pipeline::Texture2D mipped(pattern(16, 16, format == raster::Format::D32_FLOAT ? raster::Format::R32_FLOAT : format));
    mipped.generate_mips();
    Floats f;
    using pipeline::TextureAddressMode;
    for (const auto filter : {pipeline::Filter::ComparisonMinMagMipPoint, pipeline::Filter::ComparisonMinMagMipLinear,
                              pipeline::Filter::ComparisonMinPointMagLinearMipPoint}) {
        for (const auto address : {TextureAddressMode::Clamp, TextureAddressMode::Wrap, TextureAddressMode::Border}) {
            for (int func = 0; func < 8; ++func) {
                for (const float min_lod : {-1000.0f, 1.5f}) {
                    pipeline::SamplerState sampler;
                    sampler.filter = filter;
                    sampler.address_u = sampler.address_v = address;
                    sampler.comparison_func = pipeline::ComparisonFunc(func);
                    sampler.min_lod = min_lod;
                    for (const pipeline::TextureView view : {pipeline::TextureView(level), pipeline::TextureView(mipped)}) {
                        LaneVec<2, Lanes<N>> uv;
                        Lanes<N> reference;
                        unsigned active = 0;
                        for (int i = 0; i < N; ++i) {
                            uv.x[i] = i == 1 ? std::numeric_limits<float>::infinity() : f.next(-1.5f, 2.5f);
                            uv.y[i] = i == 3 ? std::numeric_limits<float>::quiet_NaN() : f.next(-1.5f, 2.5f);
                            // A texel's own value often (Equal, LessEqual at equality), NaN once.
                            const raster::Surface& top = view.levels()[0];
                            const float texel = top.load(int(f.next(0, float(top.width()) - 0.5f)),
                                                         int(f.next(0, float(top.height()) - 0.5f))).x;
                            reference[i] = i == 2 ? std::numeric_limits<float>::quiet_NaN()
                                                  : (i % 3 == 0 ? texel : f.next(-0.2f, 1.2f));
                            if (f.next(0, 1) < 0.8f) active |= 1u << i;
                        }
                        const Lanes<N> wide =
                            view.SampleCmpLevelZero(sampler, uv, reference, pipeline::LaneMask<N>::from_bits(active));
                        for (int i = 0; i < N; ++i) {
                            INFO("filter " << int(filter) << ", address " << int(address) << ", func " << func
                                           << ", min LOD " << min_lod << ", lane " << i);
                            const float one = active & (1u << i)
                                                  ? view.SampleCmpLevelZero(sampler, pipeline::lane(uv, i), reference[i])
                                                  : 0.0f;
                            CHECK(same_bits(wide[i], one));
                        }
                        // The same state fixed at compile time: the same bits.
                        using pipeline::Filter;
                        const bool fixed = with_fixed_sampler<Filter::ComparisonMinMagMipPoint, Filter::ComparisonMinMagMipLinear,
                                                              Filter::ComparisonMinPointMagLinearMipPoint>(
                            sampler, [&](const auto& fixed_sampler) {
                                const Lanes<N> fixed_wide = view.SampleCmpLevelZero(
                                    fixed_sampler, uv, reference, pipeline::LaneMask<N>::from_bits(active));
                                for (int i = 0; i < N; ++i) {
                                    INFO("fixed: filter " << int(filter) << ", address " << int(address) << ", func "
                                                          << func << ", min LOD " << min_lod << ", lane " << i);
                                    CHECK(same_bits(fixed_wide[i], wide[i]));
                                }
                            });
                        REQUIRE(fixed);
                    }
                }
            }
        }
    }
}

TEMPLATE_TEST_CASE_SIG("store_lanes writes the kept lanes as Surface::store does, and only those", "[lanes]",
                       ((int N), N), 4, 8, 16) {
    const auto format = GENERATE(raster::Format::R32G32B32A32_FLOAT, raster::Format::R8G8B8A8_UNORM,
                                 raster::Format::R32_FLOAT, raster::Format::D32_FLOAT, raster::Format::R8_UNORM);
    INFO("format " << raster::format_name(format));
    Floats f;
    for (int round = 0; round < 20; ++round) {
        raster::Surface wide(8, 8, format), one(8, 8, format);
        wide.clear({0.25f, 0.5f, 0.75f, 1.0f});
        one.clear({0.25f, 0.5f, 0.75f, 1.0f});
        int qx[N / 4], qy[N / 4];
        for (int q = 0; q < N / 4; ++q) {  // distinct quads of the 4 x 4 grid of quads
            qx[q] = 2 * ((q + round) % 4);
            qy[q] = 2 * (((q + round) / 4) % 4);
        }
        LaneVec<4, Lanes<N>> colour;
        for (int c = 0; c < 4; ++c) {
            for (int i = 0; i < N; ++i) {  // out of range, NaN and exact halves of UNORM steps included
                colour[c][i] = (i + c + round) % 7 == 0 ? std::numeric_limits<float>::quiet_NaN()
                                                        : ((i + round) % 5 == 0 ? 127.5f / 255.0f : f.next(-0.5f, 1.5f));
            }
        }
        const unsigned keep = unsigned(f.next(0.0f, 1.0f) * float(1u << N)) | 1u;
        pipeline::detail::store_lanes<N>(wide, qx, qy, keep, colour);
        for (int i = 0; i < N; ++i) {
            if (keep & (1u << i)) one.store(qx[i >> 2] + (i & 1), qy[i >> 2] + ((i >> 1) & 1), pipeline::lane(colour, i));
        }
        REQUIRE(std::memcmp(wide.bytes().data(), one.bytes().data(), one.bytes().size()) == 0);
    }
}

TEMPLATE_TEST_CASE_SIG("store_lanes writes full rows of side-by-side quads with Surface::store's bytes", "[lanes]",
                       ((int N), N), 8, 16) {
    Floats f;
    // Quads side by side with every lane kept go a row of texels at a time (from any x, on a
    // line or not); with a lane not kept, quad by quad.
    const auto format = GENERATE(raster::Format::R32G32B32A32_FLOAT, raster::Format::R8G8B8A8_UNORM);
    INFO("format " << raster::format_name(format));
    for (const int x0 : {0, 4, 8, 2, 6}) {
        for (const unsigned keep : {(1u << N) - 1u, ((1u << N) - 1u) & ~(1u << (N - 3))}) {
            INFO("x " << x0 << ", keep " << keep);
            raster::Surface wide(40, 6, format), one(40, 6, format);
            wide.clear({0.25f, 0.5f, 0.75f, 1.0f});
            one.clear({0.25f, 0.5f, 0.75f, 1.0f});
            int qx[N / 4], qy[N / 4];
            for (int q = 0; q < N / 4; ++q) {
                qx[q] = x0 + 2 * q;
                qy[q] = 2;
            }
            LaneVec<4, Lanes<N>> colour;
            for (int c = 0; c < 4; ++c) {
                for (int i = 0; i < N; ++i) colour[c][i] = f.next(-0.5f, 1.5f);
            }
            CHECK(pipeline::detail::full_row_of_quads<N>(qx, qy, keep) == (keep == (1u << N) - 1u));
            pipeline::detail::store_lanes<N>(wide, qx, qy, keep, colour);
            for (int i = 0; i < N; ++i) {
                if (keep & (1u << i)) one.store(qx[i >> 2] + (i & 1), qy[i >> 2] + ((i >> 1) & 1), pipeline::lane(colour, i));
            }
            REQUIRE(std::memcmp(wide.bytes().data(), one.bytes().data(), one.bytes().size()) == 0);
        }
    }
    // Quads not in one row of quads, or not left to right, are not a full row.
    int qx[N / 4], qy[N / 4];
    for (int q = 0; q < N / 4; ++q) {
        qx[q] = 2 * q;
        qy[q] = q == N / 4 - 1 ? 4 : 2;
    }
    CHECK_FALSE(pipeline::detail::full_row_of_quads<N>(qx, qy, (1u << N) - 1u));
    for (int q = 0; q < N / 4; ++q) {
        qx[q] = 2 * (N / 4 - 1 - q);
        qy[q] = 2;
    }
    CHECK_FALSE(pipeline::detail::full_row_of_quads<N>(qx, qy, (1u << N) - 1u));
}

namespace {

/// The one-lane pixel stage of each lane of `wide` (quads of four lanes, as the back end makes
/// them) against the wide stage: the same bits, and for a stage that may discard the same lanes
/// discarded. Returns the lanes kept (of a stage that may discard; else 0).
template <int N, class Shader>
int check_lanes_match(const Shader& shader, const typename Shader::template PixelInT<Lanes<N>>& wide) {
    using P = typename Shader::PixelIn;
    using W = typename Shader::template PixelInT<Lanes<N>>;
    constexpr int stride = int(sizeof(P) / sizeof(float));
    Lanes<N> columns[stride];
    std::memcpy(columns, &wide, sizeof wide);
    const auto out = [&] {
        if constexpr (pipeline::HasPixelStageWithContext<Shader, W>) return shader.pixel(wide, pipeline::PixelContext<W>(wide, true, 0));
        else return shader.pixel(wide);
    }();
    constexpr bool discards = !std::is_same_v<std::decay_t<decltype(out)>, LaneVec<4, Lanes<N>>>;
    int kept = 0;
    for (int q = 0; q < N / 4; ++q) {
        std::array<P, 4> quad;
        for (int lane = 0; lane < 4; ++lane) {
            float floats[stride];
            for (int k = 0; k < stride; ++k) floats[k] = columns[k][4 * q + lane];
            std::memcpy(&quad[std::size_t(lane)], floats, sizeof(P));
        }
        for (int lane = 0; lane < 4; ++lane) {
            const auto one = [&] {
                if constexpr (pipeline::HasPixelStageWithContext<Shader, P>) {
                    return shader.pixel(quad[std::size_t(lane)], pipeline::PixelContext<P>(quad, lane, true, 0));
                } else {
                    return shader.pixel(quad[std::size_t(lane)]);
                }
            }();
            INFO("quad " << q << ", lane " << lane);
            if constexpr (discards) {  // std::optional against LaneDiscard
                REQUIRE(out.kept[4 * q + lane] == one.has_value());
                if (one) {
                    ++kept;
                    CHECK(same_bits(pipeline::lane(out.value, 4 * q + lane), *one));
                }
            } else {
                CHECK(same_bits(pipeline::lane(out, 4 * q + lane), one));
            }
        }
    }
    return kept;
}

/// Fills every float of a wide stage input from `f` in [lo, hi).
template <class W>
void fill(W& wide, Floats& f, float lo, float hi) {
    float* floats = reinterpret_cast<float*>(&wide);
    for (std::size_t i = 0; i < sizeof(W) / sizeof(float); ++i) floats[i] = f.next(lo, hi);
}

/// check_lanes_match on a wide input of floats from `f` in [lo, hi).
template <int N, class Shader>
int check_random_lanes(const Shader& shader, Floats& f, float lo, float hi) {
    typename Shader::template PixelInT<Lanes<N>> wide;
    fill(wide, f, lo, hi);
    return check_lanes_match<N>(shader, wide);
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("The blurs and the TextureShader on lanes match their one-lane calls", "[lanes][shaders]",
                       ((int N), N), 4, 8, 16) {
    const raster::Surface colour = pattern(37, 23);
    raster::Surface depth(37, 23, raster::Format::R32_FLOAT);
    Floats f;
    for (int y = 0; y < 23; ++y)
        for (int x = 0; x < 37; ++x) depth.store(x, y, glm::vec4(f.next(0.9f, 1.0f)));  // sharp and blurred lanes
    shaders::HorizontalBlurShader horizontal;
    horizontal.texture = colour;
    horizontal.depth_map = depth;
    shaders::VerticalBlurShader vertical;
    vertical.texture = colour;
    vertical.depth_map = depth;
    shaders::TextureShader present;
    present.texture = colour;
    for (int round = 0; round < 20; ++round) {
        check_random_lanes<N>(horizontal, f, -0.2f, 1.2f);
        check_random_lanes<N>(vertical, f, -0.2f, 1.2f);
        check_random_lanes<N>(present, f, -0.2f, 1.2f);
    }
}

namespace {

/// Sets every lane of a lane-vector member from `f` in [lo, hi).
template <int K, int N>
void fill(LaneVec<K, Lanes<N>>& v, Floats& f, float lo, float hi) {
    for (int k = 0; k < K; ++k)
        for (int i = 0; i < N; ++i) v[k][i] = f.next(lo, hi);
}

/// A shadow map of random depths and the light-clip positions that land in it (and some that
/// do not: x, y a little beyond [-1, 1]).
template <int N>
void fill_light_clip(LaneVec<4, Lanes<N>>& p, Floats& f) {
    fill(p, f, -1.2f, 1.2f);
    for (int i = 0; i < N; ++i) {
        p.z[i] = f.next(0.0f, 1.0f);
        p.w[i] = 1.0f;
    }
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("The depth, snow, light, shadow and terrain shaders on lanes match their one-lane calls",
                       "[lanes][shaders]", ((int N), N), 4, 8, 16) {
    const raster::Surface colour = pattern(37, 23);
    const raster::Surface normals = pattern(16, 16);
    raster::Surface shadow_map(32, 32, raster::Format::R32_FLOAT);
    Floats f;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) shadow_map.store(x, y, glm::vec4(f.next(0.0f, 1.0f)));

    shaders::DepthShader depth;
    shaders::DepthBlurShader depth_blur;
    shaders::GeometryShader snow;
    snow.texture = colour;
    shaders::GeometryDepthShader snow_depth;
    snow_depth.texture = colour;
    shaders::LightShader light;
    light.texture = colour;
    light.lights.light_direction = {glm::vec3(0.3f, -1.0f, 0.2f), glm::vec3(0.0f)};  // light 1 a point light
    light.lights.light_position = {glm::vec3(0.0f), glm::vec3(0.2f, 0.5f, 0.1f)};
    light.lights.diffuse_colour = {glm::vec3(0.8f), glm::vec3(0.5f, 0.4f, 0.3f)};
    light.lights.range[1] = 1.5f;
    light.lights.attenuation[1] = {1.0f, 0.5f, 0.25f};
    shaders::ShadowShader cube;
    cube.texture = colour;
    cube.shadow.depth = shadow_map;
    cube.light.diffuse_colour = glm::vec3(0.9f);
    cube.light.ambient_colour = glm::vec3(0.1f);
    shaders::TessellationQuadShader terrain;
    terrain.texture = colour;
    terrain.normal_map = normals;
    terrain.shadow.depth = shadow_map;
    terrain.light.ambient_colour = glm::vec3(0.15f);
    shaders::TessellationQuadShader point_terrain = terrain;  // the point light: range and attenuation
    point_terrain.light.light_direction = glm::vec3(0.0f);
    point_terrain.light.light_position = glm::vec3(0.1f, 0.6f, 0.2f);
    point_terrain.light.range = 1.2f;
    point_terrain.light.attenuation = {1.0f, 0.3f, 0.2f};
    shaders::TessellationQuadShader pcf_terrain = terrain;
    pcf_terrain.shadow.sampler = shaders::shadow_pcf_sampler();

    int snow_kept = 0, snow_lanes = 0;
    for (int round = 0; round < 20; ++round) {
        check_random_lanes<N>(depth, f, -1.0f, 1.0f);
        check_random_lanes<N>(depth_blur, f, -1.0f, 1.0f);
        typename shaders::GeometryShader::PixelInT<Lanes<N>> g;
        fill(g, f, -0.2f, 1.2f);
        snow_kept += check_lanes_match<N>(snow, g);
        snow_lanes += N;
        check_lanes_match<N>(snow_depth, g);
        check_random_lanes<N>(light, f, -1.0f, 1.0f);
        typename shaders::ShadowShader::PixelInT<Lanes<N>> c;
        fill(c, f, -1.0f, 1.0f);
        fill_light_clip(c.light_view_position, f);
        check_lanes_match<N>(cube, c);
        typename shaders::TessellationQuadShader::PixelInT<Lanes<N>> t;
        fill(t, f, -1.0f, 1.0f);
        fill(t.tex, f, -0.2f, 1.2f);
        fill_light_clip(t.light_view_position, f);
        check_lanes_match<N>(terrain, t);
        check_lanes_match<N>(point_terrain, t);
        check_lanes_match<N>(pcf_terrain, t);
    }
    // The snow's test saw lanes kept and lanes discarded.
    CHECK(snow_kept > 0);
    CHECK(snow_kept < snow_lanes);
}

/// An R8 heightmap of width x height values from f, a different one per texel.
raster::Surface random_heightmap(int width, int height, Floats& f) {
    raster::Surface heights(width, height, raster::Format::R8_UNORM);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) heights.store(x, y, glm::vec4(f.next(0.0f, 1.0f)));
    return heights;
}

/// The domain stage of `shader` over `points` on `width` lanes, byte-compared with one-lane
/// calls on the same points.
template <class Shader>
void check_domain_lanes(const Shader& shader, pipeline::LaneWidth width, const shaders::TessellationFactors& factors,
                        const typename Shader::OutputPatch& patch, const std::vector<glm::vec3>& points) {
    using DomainOut = typename pipeline::TessellationTypes<Shader, shaders::VertexIn>::DomainOut;
    std::vector<DomainOut> wide(points.size() + 1);
    std::memset(static_cast<void*>(wide.data()), 0x5a, wide.size() * sizeof(DomainOut));
    pipeline::run_domain_stage<Shader, shaders::VertexIn>(width, shader, factors, patch, std::span(points), wide.data());
    for (std::size_t i = 0; i < points.size(); ++i) {
        INFO("point " << i << " of " << points.size() << ", lanes " << int(width));
        const DomainOut one = shader.domain(factors, glm::vec2(points[i]), patch);
        CHECK(std::memcmp(&one, &wide[i], sizeof one) == 0);
    }
    // The last batch's padding lanes are not stored.
    const std::vector<unsigned char> untouched(sizeof(DomainOut), 0x5a);
    CHECK(std::memcmp(&wide[points.size()], untouched.data(), sizeof(DomainOut)) == 0);
}

TEMPLATE_TEST_CASE_SIG("The terrain's domain stages on lanes match their one-lane calls, tail batches included",
                       "[lanes][shaders][tessellation]", ((int N), N), 4, 8, 16) {
    const auto width = pipeline::LaneWidth(N);
    // A heightmap of values that differ per texel, read bilinearly at level 0 between texels.
    Floats f;
    const raster::Surface heights = random_heightmap(37, 23, f);
    shaders::TessellationQuadShader terrain;
    terrain.heightmap.texture = heights;
    terrain.heightmap.scale = 3.5f;
    terrain.matrices.world = glm::mat4(1.0f, 0.1f, 0.0f, 0.0f, -0.2f, 0.9f, 0.3f, 0.0f, 0.0f, 0.1f, 1.1f, 0.0f, 0.5f,
                                       -1.0f, 2.0f, 1.0f);
    terrain.matrices.view = glm::mat4(0.9f, 0.0f, 0.1f, 0.0f, 0.0f, 1.0f, 0.2f, 0.0f, -0.1f, 0.0f, 0.8f, 0.0f, 0.0f,
                                      -2.0f, -6.0f, 1.0f);
    terrain.light_matrices.light_view = terrain.matrices.view;
    terrain.light_matrices.light_projection = glm::mat4(0.05f);
    shaders::DepthShader depth;
    static_cast<shaders::TerrainTessellation&>(depth) = static_cast<const shaders::TerrainTessellation&>(terrain);
    shaders::TessellationFactors factors{};
    typename shaders::TessellationQuadShader::OutputPatch patch;
    for (std::size_t c = 0; c < 4; ++c) {
        const float u = c == 1 || c == 2 ? 1.0f : 0.0f, v = c >= 2 ? 1.0f : 0.0f;
        patch[c].position = glm::vec3(u * 4.0f + f.next(-0.3f, 0.3f), f.next(-1.0f, 1.0f), v * 4.0f);
        patch[c].tex = glm::vec2(u * 0.8f + 0.1f, v * 0.7f + 0.2f);
        // One zero normal: the interpolated normal's normalisation meets 0 near that corner.
        patch[c].normal = c == 3 ? glm::vec3(0.0f) : glm::vec3(f.next(-1, 1), f.next(0.2f, 1), f.next(-1, 1));
    }
    // Point counts below, at and past the width and not a multiple of it; the tessellator's
    // points (0 .. 1) and points between them.
    for (const int count : {1, N - 1, N, N + 3, 3 * N + 5}) {
        std::vector<glm::vec3> points;
        for (int i = 0; i < count; ++i) {
            points.emplace_back(i == 0 ? 0.0f : f.next(0.0f, 1.0f), i == 1 ? 1.0f : f.next(0.0f, 1.0f), 0.0f);
        }
        if (points.empty()) continue;
        check_domain_lanes(terrain, width, factors, patch, points);
        check_domain_lanes(depth, width, factors, patch, points);
    }
}

TEMPLATE_TEST_CASE_SIG("The terrain's hull stage on lanes (control points, patch constants) matches its one-lane calls, culled lanes included",
                       "[lanes][shaders][tessellation]", ((int N), N), 4, 8, 16) {
    const auto width = pipeline::LaneWidth(N);
    Floats f;
    const raster::Surface heights = random_heightmap(19, 11, f);
    shaders::TessellationQuadShader terrain;
    terrain.heightmap.texture = heights;
    const scene::Camera camera;  // (0, 6, -10) looking down 15 degrees towards +z
    terrain.matrices.view = camera.view();
    terrain.matrices.projection = camera.projection();
    terrain.tessellation.camera_position = camera.position();
    using Patch = shaders::TerrainTessellation::InputPatch;
    using Factors = shaders::TessellationFactors;
    // Unit patches across and around the view: in front (near and far factors), behind the
    // camera, beyond the sides and the far plane (culled), with uneven texture coordinates.
    int made = 0;
    const auto random_patch = [&] {
        const bool close = ++made % 5 == 0;  // one in five within reach of the near factor
        const float x0 = close ? f.next(-5.0f, 5.0f) : f.next(-70.0f, 70.0f);
        const float z0 = close ? f.next(-12.0f, 0.0f) : f.next(-40.0f, 130.0f);
        const glm::vec2 t0(f.next(0.0f, 1.0f), f.next(0.0f, 1.0f));
        Patch p;
        for (std::size_t c = 0; c < 4; ++c) {
            const float u = c == 1 || c == 2 ? 1.0f : 0.0f, v = c >= 2 ? 1.0f : 0.0f;
            p[c] = {glm::vec3(x0 + u, f.next(-2.0f, 2.0f), z0 + v), t0 + glm::vec2(u, v) * 0.05f, glm::vec3(0, 1, 0)};
        }
        return p;
    };
    static_assert(pipeline::HasLaneHullStage<shaders::TessellationQuadShader, shaders::VertexIn, N>);
    int culled = 0, near = 0, far = 0;
    for (const int count : {1, N - 1, N, N + 3, 3 * N + 5, 40 * N}) {
        std::vector<Patch> patches;
        for (int i = 0; i < count; ++i) patches.push_back(random_patch());
        if (patches.empty()) continue;
        using Output = shaders::TerrainTessellation::OutputPatch;
        std::vector<Factors> wide(patches.size() + 1);
        std::vector<Output> outputs(patches.size() + 1);
        std::memset(static_cast<void*>(wide.data()), 0x5a, wide.size() * sizeof(Factors));
        std::memset(static_cast<void*>(outputs.data()), 0x5a, outputs.size() * sizeof(Output));
        pipeline::run_hull_stage<shaders::TessellationQuadShader, shaders::VertexIn>(
            width, terrain, patches.size(), [&](std::size_t p, int i) -> const shaders::VertexIn& { return patches[p][std::size_t(i)]; },
            outputs.data(), wide.data());
        int mismatches = 0, hull_mismatches = 0;
        for (std::size_t i = 0; i < patches.size(); ++i) {
            const Factors one = terrain.patch_constants(patches[i]);
            mismatches += std::memcmp(&one, &wide[i], sizeof one) != 0;
            for (int c = 0; c < 4; ++c) {
                const shaders::VertexIn point = terrain.hull(patches[i], c);
                hull_mismatches += std::memcmp(&point, &outputs[i][std::size_t(c)], sizeof point) != 0;
            }
            culled += one.edges[0] == 0.0f;
            near += one.inside[0] == terrain.tessellation.near_factor;
            far += one.inside[0] == terrain.tessellation.far_factor;
        }
        INFO(count << " patches, lanes " << N);
        CHECK(mismatches == 0);
        CHECK(hull_mismatches == 0);
        // The last batch's padding lanes are not stored.
        const std::vector<unsigned char> untouched(sizeof(Output), 0x5a);
        CHECK(std::memcmp(&wide[patches.size()], untouched.data(), sizeof(Factors)) == 0);
        CHECK(std::memcmp(&outputs[patches.size()], untouched.data(), sizeof(Output)) == 0);
    }
    // Every kind of patch was met.
    CHECK(culled > 0);
    CHECK(near > 0);
    CHECK(far > 0);
}

/// The geometry stage of `shader` over `inputs` (K per primitive) on `width` lanes, its lists
/// and sizes byte-compared with the one-lane stage's (every slot, the unwritten ones included);
/// returns the list vertices emitted.
template <class Shader>
std::size_t check_geometry_lanes(const Shader& shader, pipeline::LaneWidth width,
                                 const std::vector<typename pipeline::GeometryTypes<Shader>::Input>& inputs) {
    using G = pipeline::GeometryTypes<Shader>;
    using Out = typename G::Out;
    static_assert(pipeline::HasLaneGeometryStage<Shader, 16>);
    constexpr std::size_t k = std::size_t(G::input_vertices);
    constexpr std::size_t capacity = G::Stream::capacity_for(Shader::max_vertex_count);
    const std::size_t count = inputs.size() / k;
    const auto run = [&](pipeline::LaneWidth w, std::vector<Out>& emitted, std::vector<std::uint32_t>& sizes) {
        emitted.resize(count * capacity + 1);
        sizes.assign(count + 1, 0xdeadu);
        std::memset(static_cast<void*>(emitted.data()), 0x5a, emitted.size() * sizeof(Out));
        pipeline::run_geometry_stage(
            w, shader, count, [&](std::size_t p, int j) -> const typename G::Input& { return inputs[p * k + std::size_t(j)]; },
            emitted.data(), sizes.data());
    };
    std::vector<Out> one, wide;
    std::vector<std::uint32_t> one_sizes, wide_sizes;
    run(pipeline::LaneWidth::one, one, one_sizes);
    run(width, wide, wide_sizes);
    INFO(pipeline::shader_name<Shader>() << ", lanes " << int(width) << ", " << count << " primitives");
    CHECK(one_sizes == wide_sizes);
    CHECK(std::memcmp(one.data(), wide.data(), one.size() * sizeof(Out)) == 0);
    std::size_t emitted = 0;
    for (std::size_t p = 0; p < count; ++p) emitted += one_sizes[p];
    return emitted;
}

/// A geometry stage over lanes whose branches are masks: a point with x > 0 emits a triangle,
/// one with y > 0 a second (a strip restarted only where x > 2), and one with z > 0 two more
/// vertices than its maxvertexcount of 5 allows.
struct MaskedStrips {
    static constexpr const char* name = "MaskedStrips";  ///< for the error message
    static constexpr int max_vertex_count = 5;  ///< [maxvertexcount(5)]
    template <class F>
    void geometry(const std::array<shaders::VertexInT<F>, 1>& point, pipeline::TriangleStream<shaders::VertexInT<F>>& out) const {
        const shaders::VertexInT<F>& p = point[0];
        for (int i = 0; i < 3; ++i) out.Append(p, p.position.x > 0.0f);
        out.RestartStrip(p.position.x > 2.0f);
        out.Append(p, p.position.y > 0.0f);
        out.Append(p, p.position.y > 0.0f);
        for (int i = 0; i < 2; ++i) out.Append(p, p.position.z > 0.0f);
    }
};

TEMPLATE_TEST_CASE_SIG("The geometry stages on lanes match their one-lane calls, masked appends and tails included",
                       "[lanes][shaders][geometry]", ((int N), N), 4, 8, 16) {
    const auto width = pipeline::LaneWidth(N);
    Floats f;
    // The snow: the canonical points, the camera at a point, straight above and below points.
    const scene::Camera camera;
    shaders::GeometryShader snow;
    snow.matrices.view = camera.view();
    snow.matrices.projection = camera.projection();
    snow.camera.camera_position = camera.position();
    std::vector<shaders::VertexIn> points;
    for (const scene::MeshVertex& v : scene::snow_mesh(0.0f).vertices) points.push_back(snow.vertex(v));
    points.resize(std::size_t(3 * N + 5));
    points[1].position = camera.position();
    points[std::size_t(N)].position = camera.position() + glm::vec3(0.0f, 3.0f, 0.0f);
    points[std::size_t(N) + 1].position = camera.position() - glm::vec3(0.0f, 2.0f, 0.0f);
    for (const std::size_t count : {std::size_t(1), std::size_t(N - 1), std::size_t(N), points.size()}) {
        const std::vector<shaders::VertexIn> some(points.begin(), points.begin() + std::ptrdiff_t(count));
        const std::size_t emitted = check_geometry_lanes(snow, width, some);
        // Six list vertices a billboard, none where the camera is at the point.
        CHECK(emitted == 6 * (count > 1 ? count - 1 : count));
    }
    // The terrain, both frames, on random triangles with zero-area ones and a zero fallback.
    shaders::TessellationQuadShader terrain;
    terrain.matrices.world = glm::mat4(1.0f, 0.1f, 0.0f, 0.0f, -0.2f, 0.9f, 0.3f, 0.0f, 0.0f, 0.1f, 1.1f, 0.0f, 0.5f,
                                       -1.0f, 2.0f, 1.0f);
    std::vector<shaders::TessellationQuadShader::DomainOut> corners(3 * std::size_t(2 * N + 3));
    for (auto& c : corners) {
        fill(c.position, f, -2.0f, 2.0f);
        fill(c.tex, f, 0.0f, 1.0f);
        fill(c.normal, f, -1.0f, 1.0f);
        fill(c.position3D, f, -2.0f, 2.0f);
        fill(c.light_view_position, f, -1.0f, 1.0f);
    }
    corners[4].position3D = corners[5].position3D = corners[3].position3D;  // triangle 1 has no area
    corners[7].position3D = corners[6].position3D;                          // nor triangle 2, nor normals
    corners[8].position3D = corners[6].position3D;
    corners[6].normal = corners[7].normal = corners[8].normal = glm::vec3(0.0f);
    corners[9].position3D = glm::vec3(0.0f);  // triangle 3 lies in the xz plane: its normal is +-y
    corners[10].position3D = glm::vec3(1.0f, 0.0f, 0.0f);
    corners[11].position3D = glm::vec3(0.0f, 0.0f, 1.0f);
    for (const auto rule : {shaders::TangentRule::Plane, shaders::TangentRule::Seed}) {
        terrain.tangent_rule = rule;
        CHECK(check_geometry_lanes(terrain, width, corners) == corners.size());
    }
    // Masked appends and restarts: each lane's strips are its own.
    MaskedStrips masked;
    std::vector<shaders::VertexIn> inputs(std::size_t(2 * N + 1));
    for (std::size_t i = 0; i < inputs.size(); ++i) {
        inputs[i] = {glm::vec3(float(i % 4), float(i % 3) - 1.0f, -1.0f), glm::vec2(float(i)), glm::vec3(0.0f)};
    }
    CHECK(check_geometry_lanes(masked, width, inputs) > 0);
    // An invocation past its maxvertexcount is an error naming the shader, on lanes as on one.
    inputs[std::size_t(N) + 1].position = glm::vec3(1.0f);  // 3 + 2 + 2 vertices
    std::vector<shaders::VertexIn> emitted(inputs.size() * 9);
    std::vector<std::uint32_t> sizes(inputs.size());
    const auto corner = [&](std::size_t p, int) -> const shaders::VertexIn& { return inputs[p]; };
    for (const auto w : {pipeline::LaneWidth::one, width}) {
        CHECK_THROWS_WITH(pipeline::run_geometry_stage(w, masked, inputs.size(), corner, emitted.data(), sizes.data()),
                          Catch::Contains("MaskedStrips") && Catch::Contains("maxvertexcount of 5"));
    }
}

/// The vertex stage of `shader` over vertices[shade[i]] on `width` lanes (2 threads, pieces of
/// vertices_per_chunk), byte-compared with one-lane calls; one slot past the end stays untouched.
template <class Shader>
void check_vertex_lanes(const Shader& shader, pipeline::LaneWidth width, const std::vector<scene::MeshVertex>& vertices,
                        const std::vector<std::uint32_t>& shade, raster::ThreadPool& pool) {
    static_assert(pipeline::HasLaneVertexStage<Shader, scene::MeshVertex, decltype(shader.vertex(vertices[0])), 16>);
    using VOut = decltype(shader.vertex(vertices[0]));
    std::vector<VOut> wide(shade.size() + 1);
    std::memset(static_cast<void*>(wide.data()), 0x5a, wide.size() * sizeof(VOut));
    pipeline::run_vertex_stage(width, pool, shader, std::span<const scene::MeshVertex>(vertices),
                               std::span<const std::uint32_t>(shade), wide.data());
    int mismatches = 0;
    for (std::size_t i = 0; i < shade.size(); ++i) {
        const VOut one = shader.vertex(vertices[shade[i]]);
        mismatches += std::memcmp(&one, &wide[i], sizeof one) != 0;
    }
    INFO(pipeline::shader_name<Shader>() << ", lanes " << int(width) << ", " << shade.size() << " vertices");
    CHECK(mismatches == 0);
    const std::vector<unsigned char> untouched(sizeof(VOut), 0x5a);
    CHECK(std::memcmp(&wide[shade.size()], untouched.data(), sizeof(VOut)) == 0);
}

TEMPLATE_TEST_CASE_SIG("Every vertex stage on lanes matches its one-lane calls, tail batches included",
                       "[lanes][shaders]", ((int N), N), 4, 8, 16) {
    const auto width = pipeline::LaneWidth(N);
    Floats f;
    std::vector<scene::MeshVertex> vertices(300);
    for (scene::MeshVertex& v : vertices) {
        v.position = {f.next(-5, 5), f.next(-5, 5), f.next(-5, 5)};
        v.tex = {f.next(-0.5f, 1.5f), f.next(-0.5f, 1.5f)};
        v.normal = {f.next(-1, 1), f.next(-1, 1), f.next(-1, 1)};
    }
    vertices[7].normal = glm::vec3(0.0f);  // world_normal's zero case
    const glm::mat4 world(0.9f, 0.1f, 0.0f, 0.0f, -0.2f, 1.1f, 0.3f, 0.0f, 0.1f, 0.0f, 0.8f, 0.0f, 0.5f, -1.0f, 2.0f, 1.0f);
    const glm::mat4 view(1.0f, 0.0f, 0.2f, 0.0f, 0.0f, 0.9f, 0.1f, 0.0f, -0.2f, 0.1f, 1.0f, 0.0f, 0.0f, -2.0f, -6.0f, 1.0f);
    const glm::mat4 projection(1.2f, 0.0f, 0.0f, 0.0f, 0.0f, 2.1f, 0.0f, 0.0f, 0.0f, 0.0f, 1.001f, 1.0f, 0.0f, 0.0f, -0.1f, 0.0f);
    const auto place = [&](auto& shader) {
        shader.matrices.world = world;
        shader.matrices.view = view;
        shader.matrices.projection = projection;
    };
    shaders::HorizontalBlurShader hblur;
    place(hblur);
    hblur.screen.screen_size = 1280.0f;
    shaders::VerticalBlurShader vblur;
    place(vblur);
    vblur.screen.screen_size = 719.0f;
    shaders::DepthBlurShader depth_blur;
    place(depth_blur);
    shaders::GeometryShader snow;
    shaders::LightShader light;
    place(light);
    light.camera.camera_position = {0.5f, 6.0f, -10.0f};
    shaders::ShadowShader cube;
    place(cube);
    cube.light_matrices.light_view = view;
    cube.light_matrices.light_projection = projection;
    cube.light_position.light_position = {1.0f, 4.0f, -2.0f};
    shaders::TextureShader texture;
    place(texture);
    shaders::TessellationQuadShader terrain;
    raster::ThreadPool pool(2);
    // Counts below, at and past the width, across a piece boundary, indices out of order.
    for (const std::size_t count : {std::size_t(1), std::size_t(N + 3), pipeline::vertices_per_chunk + 5}) {
        std::vector<std::uint32_t> shade(count);
        for (std::size_t i = 0; i < count; ++i) shade[i] = std::uint32_t((i * 37 + 11) % vertices.size());
        check_vertex_lanes(hblur, width, vertices, shade, pool);
        check_vertex_lanes(vblur, width, vertices, shade, pool);
        check_vertex_lanes(depth_blur, width, vertices, shade, pool);
        check_vertex_lanes(snow, width, vertices, shade, pool);
        check_vertex_lanes(light, width, vertices, shade, pool);
        check_vertex_lanes(cube, width, vertices, shade, pool);
        check_vertex_lanes(texture, width, vertices, shade, pool);
        check_vertex_lanes(terrain, width, vertices, shade, pool);
    }
}

TEMPLATE_TEST_CASE_SIG("Point samples at the pixels of side-by-side quads (a full-screen pass) match one lane",
                       "[lanes][texture]", ((int N), N), 4, 8, 16) {
    // At 16 lanes, four quads side by side read their two rows of texels whole (gather_texels);
    // at the right and bottom edges clamping repeats texels and the lanes gather one by one.
    const auto format = GENERATE(raster::Format::R32G32B32A32_FLOAT, raster::Format::R32_FLOAT,
                                 raster::Format::D32_FLOAT, raster::Format::R8G8B8A8_UNORM);
    const int w = 21, h = 6;
    const raster::Surface level = pattern(w, h, format == raster::Format::D32_FLOAT ? raster::Format::R32_FLOAT : format);
    raster::Surface target(w, h, format);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) target.store(x, y, level.load(x, y));
    const pipeline::TextureView view(target);
    const pipeline::SamplerState sampler = shaders::point_clamp_sampler();
    int whole = 0;
    for (int y0 = 0; y0 < h; y0 += 1) {
        for (int x0 = 0; x0 < w; x0 += 2) {
            LaneVec<2, Lanes<N>> uv;
            for (int i = 0; i < N; ++i) {  // lane 4 q + j: pixel (x0 + 2 q + (j & 1), y0 + (j >> 1))
                uv.x[i] = (float(x0 + 2 * (i / 4) + (i & 1)) + 0.5f) / float(w);
                uv.y[i] = (float(y0 + ((i >> 1) & 1)) + 0.5f) / float(h);
            }
            if constexpr (N == 16) {
                const bool inside = x0 + 8 <= w && y0 + 2 <= h;
                const auto index = pipeline::detail::point_texels<pipeline::TextureAddressMode::Clamp>(uv.y, h) * w +
                                   pipeline::detail::point_texels<pipeline::TextureAddressMode::Clamp>(uv.x, w);
                CHECK(pipeline::detail::side_by_side_quads(index, w) == inside);
                whole += inside ? 1 : 0;
            }
            const LaneVec<4, Lanes<N>> wide = view.SampleLevel(sampler, uv, 0.0f);
            for (int i = 0; i < N; ++i) {
                INFO("format " << raster::format_name(format) << ", quads at " << x0 << ", " << y0 << ", lane " << i);
                CHECK(same_bits(pipeline::lane(wide, i), view.SampleLevel(sampler, pipeline::lane(uv, i), 0.0f)));
            }
        }
    }
    if constexpr (N == 16) CHECK(whole == 7 * 5);  // x0 = 0 .. 12, y0 = 0 .. 4
}

TEMPLATE_TEST_CASE_SIG("Level-0 bilinear and point SampleLevel on lanes at extreme coordinates match one lane",
                       "[lanes][texture]", ((int N), N), 4, 8, 16) {
    const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
    const float extremes[] = {inf,     -inf,  nan,  1e30f, -1e30f, 8388608.5f, -8388607.5f, 16777216.0f,
                              -1e-30f, 1e-45f, 10.0f, -10.0f, 9.99f, 1.0f,       -0.0f,        0.5f};
    using pipeline::TextureAddressMode;
    for (const auto format : {raster::Format::R8_UNORM, raster::Format::R8G8B8A8_UNORM}) {
        const raster::Surface level = pattern(13, 7, format);
        const pipeline::TextureView view(level);
        for (const auto filter : {pipeline::Filter::MinMagMipLinear, pipeline::Filter::MinMagMipPoint}) {
            for (const auto address : {TextureAddressMode::Clamp, TextureAddressMode::Wrap}) {
                pipeline::SamplerState sampler;
                sampler.filter = filter;
                sampler.address_u = sampler.address_v = address;
                for (int shift = 0; shift < 16; ++shift) {
                    LaneVec<2, Lanes<N>> uv;
                    for (int i = 0; i < N; ++i) {
                        uv.x[i] = extremes[std::size_t(i + shift) % 16];
                        uv.y[i] = extremes[std::size_t(3 * i + shift + 5) % 16];
                    }
                    const LaneVec<4, Lanes<N>> wide = view.SampleLevel(sampler, uv, 0.0f);
                    for (int i = 0; i < N; ++i) {
                        INFO("format " << raster::format_name(format) << ", filter " << int(filter) << ", address "
                                       << int(address) << ", uv " << uv.x[i] << ", " << uv.y[i]);
                        CHECK(same_bits(pipeline::lane(wide, i), view.SampleLevel(sampler, pipeline::lane(uv, i), 0.0f)));
                    }
                }
            }
        }
    }
}

TEMPLATE_TEST_CASE_SIG("log2, exp2 and pow on lanes: one implementation, accurate, D3D11's special values",
                       "[lanes][hlsl]", ((int N), N), 4, 8, 16) {
    namespace hl = pipeline::hlsl;
    constexpr float inf = std::numeric_limits<float>::infinity();
    // Every lane of every width is the one-lane function (lane 0 of four lanes).
    Floats f;
    for (int round = 0; round < 200; ++round) {
        Lanes<N> x, y;
        for (int i = 0; i < N; ++i) {
            x[i] = std::ldexp(f.next(0.5f, 1.0f), int(f.next(-140.0f, 120.0f)));
            y[i] = f.next(-40.0f, 40.0f);
        }
        const Lanes<N> l = pipeline::log2(x), e = pipeline::exp2(y), p = pipeline::pow(x, Lanes<N>(0.125f));
        for (int i = 0; i < N; ++i) {
            INFO("x " << x[i] << ", y " << y[i]);
            CHECK(same_bits(l[i], hl::log2(x[i])));
            CHECK(same_bits(e[i], hl::exp2(y[i])));
            CHECK(same_bits(p[i], hl::pow(x[i], 0.125f)));
            // Within a few ulp of the C library's (in double).
            CHECK(std::abs(double(l[i]) - std::log2(double(x[i]))) <= 4e-7 * std::max(1.0, std::abs(std::log2(double(x[i])))));
            CHECK(std::abs(double(e[i]) - std::exp2(double(y[i]))) <= 3e-7 * std::exp2(double(y[i])));
        }
    }
    // Subnormal inputs and results.
    CHECK(hl::log2(std::ldexp(1.0f, -140)) == -140.0f);
    CHECK(hl::exp2(-140.0f) == std::ldexp(1.0f, -140));
    CHECK(hl::exp2(-149.0f) == std::ldexp(1.0f, -149));
    // Exact values and D3D11's special cases.
    for (int k = -126; k <= 127; ++k) {
        CHECK(hl::log2(std::ldexp(1.0f, k)) == float(k));
        CHECK(hl::exp2(float(k)) == std::ldexp(1.0f, k));
    }
    CHECK(hl::log2(0.0f) == -inf);
    CHECK(hl::log2(inf) == inf);
    CHECK(std::isnan(hl::log2(-1.0f)));
    CHECK(std::isnan(hl::log2(std::numeric_limits<float>::quiet_NaN())));
    CHECK(hl::exp2(-inf) == 0.0f);
    CHECK(hl::exp2(-200.0f) == 0.0f);
    CHECK(hl::exp2(inf) == inf);
    CHECK(hl::exp2(200.0f) == inf);
    CHECK(std::isnan(hl::exp2(std::numeric_limits<float>::quiet_NaN())));
    CHECK(hl::pow(0.0f, 32.0f) == 0.0f);
    CHECK(hl::pow(0.7f, 0.0f) == 1.0f);
    CHECK(hl::pow(1.0f, 37.5f) == 1.0f);
    CHECK(std::isnan(hl::pow(-2.0f, 2.0f)));  // GPU pow: exp2(2 log2(-2))
    CHECK(std::isnan(hl::pow(0.0f, 0.0f)));   // 0 x -inf
}

namespace {

/// A pixel-stage input over lanes for the mixed-batch test: SV_Position and a colour.
template <class F>
struct MixedIn {
    pipeline::Vec4<F> position;
    pipeline::Vec4<F> colour;
};

/// A pixel stage whose colour shows the lane's SV_IsFrontFace, SV_PrimitiveID and a derivative,
/// and which discards (late depth) where `Discards`: the lanes of one call come from several
/// primitives, and each must see its own.
template <bool Discards>
struct MixedShader {
    MixedIn<float> vertex(const MixedIn<float>& v) const { return v; }

    template <class F>
    static F id_fraction(const pipeline::PixelContext<MixedIn<F>>& c) {
        if constexpr (std::is_same_v<F, float>) {
            return float(c.primitive_id() % 7u) / 7.0f;
        } else {
            return F(__builtin_convertvector(c.primitive_id() % 7, typename F::Vector)) / 7.0f;
        }
    }

    template <class F>
    auto pixel(const MixedIn<F>& in, const pipeline::PixelContext<MixedIn<F>>& c) const {
        const F front = pipeline::select(c.is_front_face(), F(1.0f), F(0.0f));
        const pipeline::Vec4<F> colour(in.colour.x * 0.5f + front * 0.25f, id_fraction<F>(c),
                                       in.colour.z + c.ddx(&MixedIn<F>::colour).z * 8.0f, in.colour.w);
        if constexpr (Discards) {
            return pipeline::clip(in.colour.x - 0.25f, colour);
        } else {
            return colour;
        }
    }
};

/// `count` small triangles of both windings scattered over the viewport and past its edges,
/// overlapping, each with its own colours and depths.
std::vector<MixedIn<float>> small_triangles(int count) {
    Floats f;
    std::vector<MixedIn<float>> v;
    for (int t = 0; t < count; ++t) {
        const float cx = f.next(-0.1f, 1.1f), cy = f.next(-0.1f, 1.1f), size = f.next(0.02f, 0.2f);
        for (int k = 0; k < 3; ++k) {
            const float x = (cx + f.next(-size, size)) * 2.0f - 1.0f, y = (cy + f.next(-size, size)) * 2.0f - 1.0f;
            const float wc = f.next(0.5f, 2.0f);  // perspective: attributes divided by w
            v.push_back({{x * wc, y * wc, f.next(0.0f, 1.0f) * wc, wc},
                         {f.next(0.0f, 1.0f), f.next(0.0f, 1.0f), f.next(0.0f, 1.0f), f.next(0.2f, 0.9f)}});
        }
    }
    return v;
}

}  // namespace

TEMPLATE_TEST_CASE_SIG("Quads of many small primitives share lane calls: the bytes of one lane at every width",
                       "[lanes][draw]", ((bool Discards), Discards), false, true) {
    // 400 triangles, both windings, overlapping, blended in submission order, with and without
    // the depth test (early, or late after a discard).
    constexpr int w = 96, h = 80;
    const std::vector<MixedIn<float>> tris = small_triangles(400);
    int clockwise = 0;  // both windings are drawn (cull none): SV_IsFrontFace differs
    for (std::size_t i = 0; i < tris.size(); i += 3) {
        const glm::vec4 a = tris[i].position / tris[i].position.w, b = tris[i + 1].position / tris[i + 1].position.w,
                        c = tris[i + 2].position / tris[i + 2].position.w;
        clockwise += (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) < 0.0f;
    }
    CHECK(clockwise > 100);
    CHECK(clockwise < 300);
    for (const bool depth : {false, true}) {
        const auto render = [&](int threads, int lanes) {
            test::DrawTargets t(w, h, raster::Format::R32G32B32A32_FLOAT);
            t.state.rasterizer.cull = raster::CullMode::None;
            t.state.depth.enable = depth;
            t.state.blend = raster::BlendState::alpha();
            pipeline::Renderer renderer({threads, 16, lanes});
            renderer.draw(MixedShader<Discards>{}, std::span<const MixedIn<float>>(tris), t.state, t.targets);
            return std::vector<std::byte>(t.colour.bytes().begin(), t.colour.bytes().end());
        };
        const std::vector<std::byte> expected = render(1, 1);
        int covered = 0;  // most of the target is drawn, by several layers
        for (std::size_t i = 0; i < expected.size(); i += 16) {
            float alpha;
            std::memcpy(&alpha, &expected[i + 12], sizeof alpha);
            covered += alpha > 0.0f;
        }
        CHECK(covered > w * h / 2);
        for (const int lanes : {4, 8, 16, 0}) {
            for (const int threads : {1, 2}) {
                INFO((depth ? "depth, " : "no depth, ") << lanes << " lanes, " << threads << " threads");
                CHECK(render(threads, lanes) == expected);
            }
        }
    }
}

namespace {

/// An opaque pixel stage: its colour.
struct OpaqueShader {
    MixedIn<float> vertex(const MixedIn<float>& v) const { return v; }
    template <class F>
    pipeline::Vec4<F> pixel(const MixedIn<F>& in) const {
        return in.colour;
    }
};

/// A pixel stage that may discard: its colour where colour.x is at least 0.25, else nothing.
struct ClipShader {
    MixedIn<float> vertex(const MixedIn<float>& v) const { return v; }
    template <class F>
    auto pixel(const MixedIn<F>& in) const {
        return pipeline::clip(in.colour.x - 0.25f, in.colour);
    }
};

/// A vertex at NDC (x, y) and depth z: colour.x 0 on the viewport's left edge and 1 on its
/// right (the left quarter is discarded by ClipShader), colour.z `blue`.
MixedIn<float> clip_vertex(float x, float y, float z, float blue) {
    return {{x, y, z, 1.0f}, {(x + 1.0f) * 0.5f, 0.5f, blue, 1.0f}};
}

/// Two triangles over the whole viewport at depth z.
std::vector<MixedIn<float>> clip_quad(float z, float blue) {
    const auto v = [&](float x, float y) { return clip_vertex(x, y, z, blue); };
    return {v(-1, -1), v(-1, 1), v(1, 1), v(-1, -1), v(1, 1), v(1, -1)};
}

}  // namespace

TEST_CASE("A stage that may discard is not run where the depth test has failed for good, at every width",
          "[lanes][output-merger]") {
    // An opaque layer at depth 0.3, then ClipShader's layer with each comparison function. Where
    // the draw's writes can only make a failed pixel fail again (every function but NOT_EQUAL with
    // writes) it is rejected before the stage, so not shaded; the colours are those of the test
    // after the stage either way.
    using raster::Comparison;
    constexpr int w = 40, h = 24;
    struct Case {
        Comparison func;
        float z;
        bool write;
        std::uint64_t shaded;  // pixels the second draw's stage ran for
        bool drawn;            // whether the second layer shows where it is not discarded
    };
    const std::uint64_t all = std::uint64_t(w * h);
    const std::vector<Case> cases{
        {Comparison::Less, 0.5f, true, 0, false},        {Comparison::Less, 0.2f, true, all, true},
        {Comparison::LessEqual, 0.3f, true, all, true},  {Comparison::Greater, 0.2f, true, 0, false},
        {Comparison::GreaterEqual, 0.5f, true, all, true}, {Comparison::Equal, 0.3f, true, all, true},
        {Comparison::Equal, 0.5f, true, 0, false},       {Comparison::Never, 0.2f, true, 0, false},
        {Comparison::Always, 0.9f, true, all, true},     {Comparison::NotEqual, 0.3f, false, 0, false},
        {Comparison::NotEqual, 0.3f, true, all, false},  {Comparison::NotEqual, 0.5f, true, all, true}};
    for (const Case& c : cases) {
        for (const int lanes : {1, 4, 8, 16}) {
            INFO("func " << int(c.func) << " z " << c.z << " write " << c.write << ", " << lanes << " lanes");
            test::DrawTargets t(w, h, raster::Format::R32G32B32A32_FLOAT);
            pipeline::Renderer renderer({1, 16, lanes});
            const auto first = clip_quad(0.3f, 0.0f), second = clip_quad(c.z, 1.0f);
            renderer.draw(OpaqueShader{}, std::span<const MixedIn<float>>(first), t.state, t.targets);
            t.state.depth.func = c.func;
            t.state.depth.write = c.write;
            const pipeline::DrawStats stats =
                renderer.draw(ClipShader{}, std::span<const MixedIn<float>>(second), t.state, t.targets);
            CHECK(stats.pixels_shaded == c.shaded);
            // The right half: the second layer's blue where it passed, else the first's.
            CHECK(t.colour.load(w - 3, h / 2).z == (c.drawn ? 1.0f : 0.0f));
            CHECK(t.colour.load(1, h / 2).z == 0.0f);  // discarded: the first layer's
        }
    }
    // NOT_EQUAL with writes: a pixel that fails can pass once an earlier triangle of the same
    // draw has written it, even one whose quads still wait in the lane batch when the pixel is
    // rasterized, so it must reach the stage. Over the layer at 0.3, a small triangle at 0.6 then
    // the same at 0.3: three quads each, from pixel (36, 12), the second's blue wins.
    for (const int lanes : {1, 4, 8, 16}) {
        INFO(lanes << " lanes");
        test::DrawTargets t(w, h, raster::Format::R32G32B32A32_FLOAT);
        pipeline::Renderer renderer({1, 16, lanes});
        const auto first = clip_quad(0.3f, 0.0f);
        renderer.draw(OpaqueShader{}, std::span<const MixedIn<float>>(first), t.state, t.targets);
        t.state.depth.func = Comparison::NotEqual;
        t.state.rasterizer.cull = raster::CullMode::None;
        const auto ndc_x = [&](float px) { return px / float(w) * 2.0f - 1.0f; };
        const auto ndc_y = [&](float py) { return 1.0f - py / float(h) * 2.0f; };
        std::vector<MixedIn<float>> small;
        for (const auto& [z, blue] : {std::pair{0.6f, 0.5f}, std::pair{0.3f, 1.0f}}) {
            for (const auto& [px, py] : {std::pair{36.0f, 12.0f}, std::pair{40.0f, 12.0f}, std::pair{36.0f, 16.0f}}) {
                small.push_back(clip_vertex(ndc_x(px), ndc_y(py), z, blue));
            }
        }
        const pipeline::DrawStats stats =
            renderer.draw(ClipShader{}, std::span<const MixedIn<float>>(small), t.state, t.targets);
        CHECK(stats.pixels_shaded > 8u);
        for (const auto& [x, y] : {std::pair{36, 12}, std::pair{37, 13}, std::pair{38, 12}}) {
            CHECK(t.colour.load(x, y).z == 1.0f);
            CHECK(t.depth.load_depth(x, y) == 0.3f);
        }
    }
}

TEST_CASE("Renderer lanes: 0 is the CPU's native width, anything but 0, 1, 4, 8, 16 is refused", "[lanes]") {
    CHECK(pipeline::Renderer({1, 64, 0}).lanes() == pipeline::native_lane_width());
    CHECK(pipeline::Renderer({1, 64, 1}).lanes() == pipeline::LaneWidth::one);
    CHECK(pipeline::Renderer({1, 64, 16}).lanes() == pipeline::LaneWidth::sixteen);
    CHECK_THROWS_WITH(pipeline::Renderer({1, 64, 3}), Catch::Contains("lanes 3"));
    CHECK(pipeline::lane_width_native(pipeline::LaneWidth::four));
}

TEST_CASE("The frame is byte-identical for 1, 4, 8 and 16 lanes and 1, 2, 3 and 16 threads", "[lanes][frame]") {
    // The canonical frame at 320 x 180, and one from above with PCF and the snow falling.
    scene::FrameSettings canonical;
    canonical.width = 320;
    canonical.height = 180;
    scene::FrameSettings above = canonical;
    above.camera = scene::camera_from_pose("2,30,-2,10,-80");
    above.pcf = true;
    above.time = 1.5f;
    const scene::Assets assets = scene::default_assets();
    for (const scene::FrameSettings& s : {canonical, above}) {
        scene::FrameRenderer one_lane(1, assets, 1);
        const scene::Image8 expected = scene::to_image(one_lane.render(s));
        for (const int lanes : {1, 4, 8, 16, 0}) {
            for (const int threads : {1, 2, 3, 16}) {
                if (lanes == 1 && threads == 1) continue;
                if (threads == 3 && lanes != 0) continue;  // one odd thread count is enough
                scene::FrameRenderer renderer(threads, assets, lanes);
                INFO(lanes << " lanes, " << threads << " threads");
                CHECK(scene::to_image(renderer.render(s)) == expected);
            }
        }
    }
}
