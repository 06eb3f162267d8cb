#include "pipeline/texture.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tessera::pipeline {

namespace {

std::string size_text(int width, int height) { return std::to_string(width) + " x " + std::to_string(height); }

[[noreturn]] void throw_bad_level(int mip, int count) {
    throw std::out_of_range("mip level " + std::to_string(mip) + " is outside 0 .. " + std::to_string(count - 1) +
                            " (the texture has " + std::to_string(count) + " levels)");
}

/// One texel of the next level down: the bilinear sample of `src` at the centre of texel
/// (x, y) of a dst_w x dst_h level. Along an axis the centre (i + 0.5) / dst in normalized
/// coordinates is, in source texels less 0.5, ((2i + 1) * src - dst) / (2 * dst): exactly
/// 2i + 0.5 for an even source (the 2 x 2 box), and unshifted for an odd one.
glm::vec4 box_texel(const raster::Surface& src, int x, int y, int dst_w, int dst_h) {
    const int sw = src.width();
    const int sh = src.height();
    const float su = float((2 * x + 1) * sw - dst_w) / float(2 * dst_w);
    const float sv = float((2 * y + 1) * sh - dst_h) / float(2 * dst_h);
    const float fu = std::floor(su);
    const float fv = std::floor(sv);
    const float wu1 = su - fu;
    const float wv1 = sv - fv;
    const float wu0 = 1.0f - wu1;
    const float wv0 = 1.0f - wv1;
    const int x0 = std::clamp(int(fu), 0, sw - 1);
    const int x1 = std::clamp(int(fu) + 1, 0, sw - 1);
    const int y0 = std::clamp(int(fv), 0, sh - 1);
    const int y1 = std::clamp(int(fv) + 1, 0, sh - 1);
    return src.load(x0, y0) * (wu0 * wv0) + src.load(x0, y1) * (wu0 * wv1) + src.load(x1, y0) * (wu1 * wv0) +
           src.load(x1, y1) * (wu1 * wv1);
}

}  // namespace

int full_mip_count(int width, int height) {
    int size = std::max(width, height);
    int count = 1;
    while (size > 1) {
        size /= 2;
        ++count;
    }
    return count;
}

TextureView::TextureView(std::span<const raster::Surface> chain) {
    if (chain.empty()) return;
    const raster::Surface& level0 = chain[0];
    if (level0.empty()) throw std::invalid_argument("texture view: level 0 is an empty surface");
    const int full = full_mip_count(level0.width(), level0.height());
    if (int(chain.size()) > full) {
        throw std::invalid_argument("texture view: " + std::to_string(chain.size()) + " levels for a " +
                                    size_text(level0.width(), level0.height()) + " level 0, whose full chain has " +
                                    std::to_string(full));
    }
    for (std::size_t i = 1; i < chain.size(); ++i) {
        const raster::Surface& s = chain[i];
        const int w = std::max(1, level0.width() >> i);
        const int h = std::max(1, level0.height() >> i);
        if (s.width() != w || s.height() != h) {
            throw std::invalid_argument("texture view: level " + std::to_string(i) + " is " +
                                        size_text(s.width(), s.height()) + ", expected " + size_text(w, h));
        }
        if (s.format() != level0.format()) {
            throw std::invalid_argument("texture view: level " + std::to_string(i) + " is " +
                                        std::string(raster::format_name(s.format())) + ", level 0 is " +
                                        std::string(raster::format_name(level0.format())));
        }
    }
    levels_ = chain.data();
    count_ = int(chain.size());
}

const raster::Surface& TextureView::level(int mip) const {
    if (mip < 0 || mip >= count_) throw_bad_level(mip, count_);
    return levels_[mip];
}

Texture2D::Texture2D(raster::Surface level0) {
    if (level0.empty()) throw std::invalid_argument("Texture2D: level 0 is an empty surface");
    levels_.push_back(std::move(level0));
}

Texture2D::Texture2D(std::span<const std::uint8_t> pixels, int width, int height, int channels) {
    if (channels != 1 && channels != 3 && channels != 4) {
        throw std::invalid_argument("Texture2D: " + std::to_string(channels) +
                                    " channels per pixel; 8-bit pixels must have 1, 3 or 4");
    }
    raster::Surface surface(width, height, channels == 1 ? raster::Format::R8_UNORM : raster::Format::R8G8B8A8_UNORM);
    const std::size_t texels = std::size_t(width) * std::size_t(height);
    const std::size_t expected = texels * std::size_t(channels);
    if (pixels.size() != expected) {
        throw std::invalid_argument("Texture2D: " + std::to_string(pixels.size()) + " bytes of pixels for " +
                                    size_text(width, height) + " x " + std::to_string(channels) +
                                    " channels, expected " + std::to_string(expected));
    }
    std::byte* out = surface.bytes().data();
    if (channels == 3) {
        for (std::size_t i = 0; i < texels; ++i) {
            out[4 * i + 0] = std::byte(pixels[3 * i + 0]);
            out[4 * i + 1] = std::byte(pixels[3 * i + 1]);
            out[4 * i + 2] = std::byte(pixels[3 * i + 2]);
            out[4 * i + 3] = std::byte(255);
        }
    } else {
        std::memcpy(out, pixels.data(), expected);
    }
    levels_.push_back(std::move(surface));
}

const raster::Surface& Texture2D::level(int mip) const {
    if (mip < 0 || mip >= mip_levels()) throw_bad_level(mip, mip_levels());
    return levels_[std::size_t(mip)];
}

raster::Surface& Texture2D::level(int mip) {
    if (mip < 0 || mip >= mip_levels()) throw_bad_level(mip, mip_levels());
    return levels_[std::size_t(mip)];
}

raster::Format Texture2D::format() const {
    if (levels_.empty()) throw std::logic_error("Texture2D::format of an empty texture");
    return levels_[0].format();
}

void Texture2D::generate_mips() {
    if (levels_.empty()) throw std::logic_error("Texture2D::generate_mips on an empty texture");
    const raster::Format format = levels_[0].format();
    if (raster::is_depth_format(format)) {
        throw std::invalid_argument("Texture2D::generate_mips: format " + std::string(raster::format_name(format)) +
                                    " is a depth format, which D3D11 cannot generate mips for");
    }
    const int count = full_mip_count(levels_[0].width(), levels_[0].height());
    levels_.resize(1);
    levels_.reserve(std::size_t(count));
    for (int i = 1; i < count; ++i) {
        const raster::Surface& src = levels_[std::size_t(i - 1)];
        const int w = std::max(1, src.width() / 2);
        const int h = std::max(1, src.height() / 2);
        raster::Surface dst(w, h, format);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) dst.store(x, y, box_texel(src, x, y, w, h));
        }
        levels_.push_back(std::move(dst));  // capacity reserved: `src` stays valid
    }
}

// Sampling (spec 7.18). One kernel per format and address-mode pair and per what a texel is
// filtered as (the texel, or its comparison), found in sampling_kernels by detail::sample_lod
// and sample_cmp_lod (texture.hpp); inside, the helpers below are inlined and specialised, so
// no per-texel switch or call remains. The arithmetic is the spec's, in the order the earlier
// per-texel implementation used (the same operations on the same operands, lane by lane), so
// results are the same bits (NaN results aside, whose sign D3D11 leaves open).
namespace detail {

namespace {

#define TESSERA_SAMPLER_INLINE [[gnu::always_inline]] inline

inline float saturate01(float x) noexcept { return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f; }

/// A texel's four channels in one SIMD register (a GCC and Clang vector extension: SSE on
/// x86-64, NEON on ARM). Lane-wise + and * (a scalar operand applies to every lane) round
/// exactly as glm::vec4's per-channel arithmetic, so filtering in float4 gives the same bits.
using float4 = float __attribute__((vector_size(16)));

using int4 = std::int32_t __attribute__((vector_size(16)));

inline glm::vec4 to_vec4(float4 v) noexcept { return {v[0], v[1], v[2], v[3]}; }

/// Four UNORM8 bytes to float: float(b) * (1 / 255) each, as raster::unorm8_to_float.
TESSERA_SAMPLER_INLINE float4 unorm8x4_to_float4(const std::byte* p) noexcept {
#if defined(__SSE2__)
    std::int32_t bits;
    std::memcpy(&bits, p, sizeof bits);
    const __m128i zero = _mm_setzero_si128();
    const __m128i words = _mm_unpacklo_epi8(_mm_cvtsi32_si128(bits), zero);
    return _mm_cvtepi32_ps(_mm_unpacklo_epi16(words, zero)) * (1.0f / 255.0f);
#else
    using byte4 = std::uint8_t __attribute__((vector_size(4)));
    byte4 bytes;
    std::memcpy(&bytes, p, sizeof bytes);
    return __builtin_convertvector(bytes, float4) * (1.0f / 255.0f);
#endif
}

/// One texel of format F at address p, as Surface::load gives it (missing channels 0, alpha 1),
/// without the per-texel format switch.
template <Format F>
TESSERA_SAMPLER_INLINE float4 load_texel(const std::byte* p) noexcept {
    if constexpr (F == Format::R8_UNORM) {
        return float4{raster::unorm8_to_float(std::uint8_t(p[0])), 0.0f, 0.0f, 1.0f};
    } else if constexpr (F == Format::R8G8B8A8_UNORM) {
        return unorm8x4_to_float4(p);
    } else if constexpr (F == Format::R32_FLOAT || F == Format::D32_FLOAT) {
        float v;
        std::memcpy(&v, p, sizeof v);
        return float4{v, 0.0f, 0.0f, 1.0f};
    } else {
        float4 v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
}

/// The border colour as the filter sees it for format F (spec 7.18.9.1).
template <Format F>
float4 border_texel(const glm::vec4& c) noexcept {
    if constexpr (F == Format::R8_UNORM) {
        return float4{saturate01(c.x), 0.0f, 0.0f, 1.0f};
    } else if constexpr (F == Format::R8G8B8A8_UNORM) {
        return float4{saturate01(c.x), saturate01(c.y), saturate01(c.z), saturate01(c.w)};
    } else if constexpr (F == Format::R32_FLOAT || F == Format::D32_FLOAT) {
        return float4{c.x, 0.0f, 0.0f, 1.0f};
    } else {
        return float4{c.x, c.y, c.z, c.w};
    }
}

/// The comparison reference quantized to format F (sample_c, spec 22.4.19).
template <Format F>
float quantize_reference(float reference) noexcept {
    if constexpr (F == Format::R8_UNORM || F == Format::R8G8B8A8_UNORM) {
        return raster::unorm8_to_float(raster::float_to_unorm8(reference));
    } else {
        return reference;
    }
}

/// Spec 7.18.6: normalized coordinate range reduction per address mode.
TESSERA_SAMPLER_INLINE float reduce_range(float u, TextureAddressMode mode) noexcept {
    switch (mode) {
    case TextureAddressMode::Wrap: return u - std::floor(u);  // [0, 1]
    case TextureAddressMode::Mirror: {
        const float half = u * 0.5f;
        return (half - std::trunc(half)) * 2.0f;  // (-2, 2)
    }
    default: return u <= -10.0f ? -10.0f : (u >= 10.0f ? 10.0f : u);  // NaN stays NaN
    }
}

/// Texel-space coordinates s, four at a time: floor(s) as ints and frac(s) = s - floor(s), a
/// NaN lane taken as 0 first (spec 3.2.4.1: float to fixed point takes NaN to 0). The lanes
/// are range-reduced coordinates times a level size, so of magnitude below 10 * 16384 + 1 and
/// safe to convert to int.
struct TexelCoordinates {
    int4 floor;
    float4 frac;
};

TESSERA_SAMPLER_INLINE TexelCoordinates texel_coordinates(float4 s) noexcept {
    s = float4(int4(s) & (s == s));  // NaN -> +0 (vector casts reinterpret the bits)
    int4 t = __builtin_convertvector(s, int4);  // truncates towards 0
    t += __builtin_convertvector(t, float4) > s;  // true is -1: one less where truncation rounded up
    return {t, s - __builtin_convertvector(t, float4)};
}

/// Lane-wise mask ? a : b (masks are all ones or all zeros per lane, as comparisons give them).
TESSERA_SAMPLER_INLINE float4 select(int4 mask, float4 a, float4 b) noexcept {
    return float4((int4(a) & mask) | (int4(b) & ~mask));
}

/// reduce_range(u, Wrap) for four coordinates at once, lane by lane the same: u - floor(u).
/// A u of magnitude 2^23 or more is whole (floor(u) = u, and so for an infinity or a NaN, which
/// give NaN as std::floor does); the others convert to int exactly.
TESSERA_SAMPLER_INLINE float4 wrap4(float4 u) noexcept {
    const int4 small = float4(int4(u) & 0x7fffffff) < 8388608.0f;
    const float4 in_range = float4(int4(u) & small);
    int4 t = __builtin_convertvector(in_range, int4);  // truncates towards 0
    t += __builtin_convertvector(t, float4) > in_range;  // -1 where truncation rounded up
    return u - select(small, __builtin_convertvector(t, float4), u);
}

/// Spec 7.18.9: the address mode applied to integer texel coordinate t of an axis of n texels.
/// Returns the texel in [0, n), or -1 for the border colour.
TESSERA_SAMPLER_INLINE int address_texel(int t, int n, TextureAddressMode mode) noexcept {
    if (unsigned(t) < unsigned(n)) return t;
    switch (mode) {
    case TextureAddressMode::Wrap: {
        const int r = t % n;
        return r < 0 ? r + n : r;
    }
    case TextureAddressMode::Mirror: {
        if (t < 0) t = -t - 1;
        const bool flip = ((t / n) & 1) != 0;
        t %= n;
        return flip ? n - t - 1 : t;
    }
    case TextureAddressMode::Clamp: return t < 0 ? 0 : n - 1;
    case TextureAddressMode::MirrorOnce:
        if (t < 0) t = -t - 1;
        return t < n ? t : n - 1;
    case TextureAddressMode::Border: return -1;
    }
    return 0;
}

/// The kernels are built per address mode for the samplers that matter (both axes Wrap, or
/// both Clamp) and once more for any other pair, whose modes are read from the sampler.
constexpr TextureAddressMode runtime_address = TextureAddressMode(0);

/// One axis's address mode: M, or the sampler's `mode` when M is runtime_address.
template <TextureAddressMode M>
struct AddressAxis {
    TextureAddressMode mode;

    static constexpr bool may_border = M == runtime_address || M == TextureAddressMode::Border;

    /// address_texel(t, n) for the point filter's t = floor(u * n), u range-reduced: the same
    /// texel, leaving out the cases that the reduction rules out.
    TESSERA_SAMPLER_INLINE int texel(int t, int n) const noexcept {
        if constexpr (M == TextureAddressMode::Wrap) {
            return t == n ? 0 : t;  // u in [0, 1]: t in [0, n]
        } else if constexpr (M == TextureAddressMode::Clamp) {
            return std::min(std::max(t, 0), n - 1);
        } else {
            return address_texel(t, n, M == runtime_address ? mode : M);
        }
    }

    /// address_texel(t, n) and address_texel(t + 1, n) for the linear filter's
    /// t = floor(u * n - 0.5), u range-reduced.
    struct Pair {
        int t0, t1;
    };
    TESSERA_SAMPLER_INLINE Pair texels(int t, int n) const noexcept {
        if constexpr (M == TextureAddressMode::Wrap) {
            return {t < 0 ? n - 1 : t, t + 1 == n ? 0 : t + 1};  // u in [0, 1]: t in [-1, n - 1]
        } else {
            return {texel(t, n), texel(t + 1, n)};
        }
    }
};

/// What a texel is filtered as: the texel itself (Sample*) ...
struct Identity {
    TESSERA_SAMPLER_INLINE float4 operator()(float4 texel) const noexcept { return texel; }
};

/// ... or, for SampleCmp*, 1 where `reference {func} texel.x` holds, else 0, as raster::compare
/// decides it (by a mask rather than a switch per texel).
struct CompareTexel {
    static_assert(unsigned(ComparisonFunc::Never) == 0 && unsigned(ComparisonFunc::Less) == 1 &&
                      unsigned(ComparisonFunc::Equal) == 2 && unsigned(ComparisonFunc::LessEqual) == 3 &&
                      unsigned(ComparisonFunc::Greater) == 4 && unsigned(ComparisonFunc::NotEqual) == 5 &&
                      unsigned(ComparisonFunc::GreaterEqual) == 6 && unsigned(ComparisonFunc::Always) == 7,
                  "D3D11_COMPARISON_FUNC less 1 is a mask of <, ==, >");
    static constexpr unsigned unordered = 8;  ///< a NaN operand: passes for NotEqual and Always

    CompareTexel(float reference_, ComparisonFunc func) noexcept
        : reference(reference_),
          passes(unsigned(func) |
                 (func == ComparisonFunc::NotEqual || func == ComparisonFunc::Always ? unordered : 0u)) {}

    TESSERA_SAMPLER_INLINE float operator()(float4 texel) const noexcept {
        const float t = texel[0];
        const unsigned ordered =
            unsigned(reference < t) | unsigned(reference == t) << 1 | unsigned(reference > t) << 2;
        return (passes & (ordered != 0 ? ordered : unordered)) != 0 ? 1.0f : 0.0f;
    }

    float reference;
    unsigned passes;  ///< bit 0: passes where reference < texel; 1: ==; 2: >; 3: unordered
};

/// One mip level as the filter reads it.
struct Level {
    const std::byte* texels;
    int width;
    int height;

    TESSERA_SAMPLER_INLINE explicit Level(const raster::Surface& s) noexcept
        : texels(s.bytes().data()), width(s.width()), height(s.height()) {}
};

/// A sample's sampler-dependent state, computed once per call and shared by the one or two
/// levels it filters: the range-reduced coordinates (spec 7.18.6) and each axis's addressing.
template <Format F, TextureAddressMode MU, TextureAddressMode MV>
struct LevelFilter {
    static constexpr std::size_t texel_bytes = raster::bytes_per_texel(F);
    static constexpr bool may_border = AddressAxis<MU>::may_border || AddressAxis<MV>::may_border;

    /// The range-reduced (u, v, u, v), lane by lane as reduce_range gives it.
    TESSERA_SAMPLER_INLINE static float4 reduce(const SamplerState& ss, glm::vec2 uv) noexcept {
        if constexpr (MU == TextureAddressMode::Wrap && MV == TextureAddressMode::Wrap) {
            return wrap4(float4{uv.x, uv.y, uv.x, uv.y});
        } else {
            const float u = reduce_range(uv.x, MU == runtime_address ? ss.address_u : MU);
            const float v = reduce_range(uv.y, MV == runtime_address ? ss.address_v : MV);
            return float4{u, v, u, v};
        }
    }

    TESSERA_SAMPLER_INLINE LevelFilter(const SamplerState& ss, glm::vec2 uv) noexcept
        : sampler(ss), axis_u{ss.address_u}, axis_v{ss.address_v}, uvuv(reduce(ss, uv)) {}

    /// Texel (x, y) of `level`, x and y as the address modes give them (-1: the border).
    template <class Op>
    TESSERA_SAMPLER_INLINE auto tap(const Level& level, int x, int y, const Op& op) const noexcept {
        if constexpr (may_border) {
            if ((x | y) < 0) return op(border_texel<F>(sampler.border_color));
        }
        // Non-negative and below 16384 * 16384: unsigned arithmetic, zero-extended for free.
        const unsigned i = unsigned(y) * unsigned(level.width) + unsigned(x);
        return op(load_texel<F>(level.texels + std::size_t(i) * texel_bytes));
    }

    /// Spec 7.18.8: the 2 x 2 texels from texel (u0, v0) of `level`, with weights (of u0 + 1
    /// and v0 + 1 in `w1`, of u0 and v0 in `w0`) in lanes lu (u) and lu + 1 (v).
    template <int lu, class Op>
    TESSERA_SAMPLER_INLINE auto bilinear(const Level& level, int u0, int v0, float4 w0, float4 w1,
                                         const Op& op) const noexcept {
        const auto [x0, x1] = axis_u.texels(u0, level.width);
        const auto [y0, y1] = axis_v.texels(v0, level.height);
        // (wu0 wv0, wu0 wv1, wu1 wv0, wu1 wv1), the weights of (x0, y0), (x0, y1), (x1, y0), (x1, y1).
        const float4 w = __builtin_shufflevector(w0, w1, lu, lu, lu + 4, lu + 4) *
                         __builtin_shufflevector(w0, w1, lu + 1, lu + 5, lu + 1, lu + 5);
        return tap(level, x0, y0, op) * w[0] + tap(level, x0, y1, op) * w[1] + tap(level, x1, y0, op) * w[2] +
               tap(level, x1, y1, op) * w[3];
    }

    /// Filters level `a`, or blends levels `a` and `b` as a * (1 - w1) + b * w1 where w1 is not
    /// 0: point (spec 7.18.7, texel floor(u * size)) or bilinear (7.18.8: s = u * size - 0.5,
    /// texels floor(s) and floor(s) + 1 weighted 1 - frac(s) and frac(s)). The coordinates of
    /// both levels are computed together, lanes (u, v) of a, then of b.
    template <class Op>
    TESSERA_SAMPLER_INLINE auto filter(const raster::Surface& level_a, const raster::Surface& level_b, bool linear,
                                       float w1, const Op& op) const noexcept {
        const Level a(level_a);
        const Level b(level_b);
        const float4 size{float(a.width), float(a.height), float(b.width), float(b.height)};
        const float4 s = uvuv * size;
        const auto blend = [w1](auto sample_a, auto sample_b) { return sample_a * (1.0f - w1) + sample_b * w1; };
        if (!linear) {
            const int4 t = texel_coordinates(s).floor;
            const auto pa = tap(a, axis_u.texel(t[0], a.width), axis_v.texel(t[1], a.height), op);
            if (w1 == 0.0f) return pa;
            return blend(pa, tap(b, axis_u.texel(t[2], b.width), axis_v.texel(t[3], b.height), op));
        }
        const TexelCoordinates c = texel_coordinates(s - 0.5f);
        const float4 c0 = 1.0f - c.frac;
        const auto la = bilinear<0>(a, c.floor[0], c.floor[1], c0, c.frac, op);
        if (w1 == 0.0f) return la;
        return blend(la, bilinear<2>(b, c.floor[2], c.floor[3], c0, c.frac, op));
    }

    const SamplerState& sampler;
    AddressAxis<MU> axis_u;
    AddressAxis<MV> axis_v;
    float4 uvuv;
};

/// Filters at an LOD that already has bias and sampler clamps applied (spec 7.18.10):
/// magnification (LOD <= 0) filters level 0 with the mag filter; mip point takes level
/// floor(LOD + 0.5), mip linear blends floor(LOD) and floor(LOD) + 1 by frac(LOD).
template <Format F, TextureAddressMode MU, TextureAddressMode MV, class Op>
TESSERA_SAMPLER_INLINE auto sample_at_lod(const raster::Surface* levels, int count, const SamplerState& ss,
                                          glm::vec2 uv, float lod, const Op& op) noexcept {
    const LevelFilter<F, MU, MV> f(ss, uv);
    const bool magnify = !(lod > 0.0f);
    const bool linear = magnify ? filter_mag_linear(ss.filter) : filter_min_linear(ss.filter);
    // The level, and the weight of the next one (0 when only one is filtered).
    const int last = count - 1;
    int level = 0;
    float w1 = 0.0f;
    if (!magnify && last > 0) {
        if (!filter_mip_linear(ss.filter)) {
            const float nearest = lod + 0.5f;  // > 0.5, so int() is floor()
            level = nearest >= float(last) ? last : int(nearest);
        } else if (lod >= float(last)) {
            level = last;
        } else {
            level = int(lod);  // 0 < lod < last: int() is floor()
            w1 = lod - float(level);
        }
    }
    return f.filter(levels[level], levels[w1 == 0.0f ? level : level + 1], linear, w1, op);
}

template <Format F, TextureAddressMode MU, TextureAddressMode MV>
glm::vec4 sample_kernel(const raster::Surface* levels, int count, const SamplerState& ss, glm::vec2 uv,
                        float lod) noexcept {
    return to_vec4(sample_at_lod<F, MU, MV>(levels, count, ss, uv, lod, Identity{}));
}

template <Format F, TextureAddressMode MU, TextureAddressMode MV>
float compare_kernel(const raster::Surface* levels, int count, const SamplerState& ss, glm::vec2 uv, float reference,
                     float lod) noexcept {
    const CompareTexel op(quantize_reference<F>(reference), ss.comparison_func);
    return sample_at_lod<F, MU, MV>(levels, count, ss, uv, lod, op);
}

/// The kernels of format F (D32_FLOAT samples as R32_FLOAT) with both axes in address mode M.
template <Format F, TextureAddressMode M, Format G = F == Format::D32_FLOAT ? Format::R32_FLOAT : F>
constexpr SamplingKernels kernels{sample_kernel<G, M, M>, compare_kernel<G, M, M>};

#undef TESSERA_SAMPLER_INLINE

}  // namespace

static_assert(unsigned(Format::R8_UNORM) == 0 && unsigned(Format::R8G8B8A8_UNORM) == 1 &&
              unsigned(Format::R32_FLOAT) == 2 && unsigned(Format::R32G32B32A32_FLOAT) == 3 &&
              unsigned(Format::D32_FLOAT) == 4);

using Mode = TextureAddressMode;
constinit const SamplingKernels sampling_kernels[5][3] = {
    {kernels<Format::R8_UNORM, Mode::Wrap>, kernels<Format::R8_UNORM, Mode::Clamp>,
     kernels<Format::R8_UNORM, runtime_address>},
    {kernels<Format::R8G8B8A8_UNORM, Mode::Wrap>, kernels<Format::R8G8B8A8_UNORM, Mode::Clamp>,
     kernels<Format::R8G8B8A8_UNORM, runtime_address>},
    {kernels<Format::R32_FLOAT, Mode::Wrap>, kernels<Format::R32_FLOAT, Mode::Clamp>,
     kernels<Format::R32_FLOAT, runtime_address>},
    {kernels<Format::R32G32B32A32_FLOAT, Mode::Wrap>, kernels<Format::R32G32B32A32_FLOAT, Mode::Clamp>,
     kernels<Format::R32G32B32A32_FLOAT, runtime_address>},
    {kernels<Format::D32_FLOAT, Mode::Wrap>, kernels<Format::D32_FLOAT, Mode::Clamp>,
     kernels<Format::D32_FLOAT, runtime_address>},
};

}  // namespace detail

}  // namespace tessera::pipeline
