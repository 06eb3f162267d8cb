// Textures and texture sampling for the programmable pipeline, in D3D11's terms.
//
// Two types:
// - Texture2D owns a mip chain of raster::Surface (level 0 the image). Build it from a Surface
//   (it takes it) or from 8-bit pixels (1, 3 or 4 channels, as stb_image returns them), then
//   generate_mips() if it is to be sampled trilinearly.
// - TextureView borrows: a pointer to one Surface or to a Texture2D's chain, no copy. A render
//   target written by one pass is sampled by the next through a TextureView of that Surface.
//   Both Texture2D and raster::Surface convert to it implicitly (not from temporaries), so a
//   shader's constant struct holds `TextureView` members and any of the two can be assigned.
//   A default-constructed view is "nothing bound": Load, Sample* and SampleCmp* return 0, as
//   D3D11 returns for an empty slot. The viewed surfaces must outlive the view and keep their
//   size; Texture2D::generate_mips() invalidates views of that texture.
//
// Both types have the HLSL Texture2D methods (Load, GetDimensions, Sample, SampleLevel,
// SampleGrad, SampleCmp, SampleCmpLevelZero, CalculateLevelOfDetail), and the same exist as free
// functions taking the texture first: `Sample(tex, sampler, uv, ddx, ddy)`.
//
// Derivatives: HLSL's Sample and SampleCmp take their derivatives implicitly from the pixel
// quad. Here they are explicit: the pixel stage computes ddx(uv) and ddy(uv) over its 2 x 2 quad
// and the shader passes them on. SampleGrad is the same operation for derivatives the shader
// computes itself. Derivatives are in normalized texture coordinates per pixel. In a pixel
// stage that takes the PixelContext of pipeline.hpp:
//     glm::vec4 pixel(const PixelIn& in, const PixelContext<PixelIn>& quad) const {
//         return colour.Sample(wrap_trilinear, in.tex, quad.ddx(&PixelIn::tex), quad.ddy(&PixelIn::tex));
//     }
// with `pipeline::TextureView colour;` and `pipeline::SamplerState wrap_trilinear;` among the
// shader's constants.
//
// Sampling follows the D3D11.3 functional spec, section 7.18:
// - range reduction of u and v per address mode (7.18.6): wrap frac(u); mirror
//   signedFrac(u/2)*2; clamp, border, mirror once: clamp to [-10, 10];
// - point: texel floor(u * size) (7.18.7); linear: s = u * size - 0.5, texels floor(s) and
//   floor(s) + 1 with weights 1 - frac(s) and frac(s) (7.18.8);
// - address modes on the integer texel coordinates (7.18.9); border uses the border colour's
//   channels that the format has (UNORM formats clamp it to [0, 1]) and the format's defaults
//   (0, 0, 0, 1) for the others (7.18.9.1);
// - LOD (7.18.11): log2(max(|ddx * size|, |ddy * size|)) with the level-0 size, plus MipLODBias,
//   then max(MinLOD, min(MaxLOD, lod)) with D3D's NaN rules (NaN never propagates); magnifying
//   when that LOD <= 0 (the mag filter on level 0), else the min filter;
// - mip selection (7.18.10): mip point takes level floor(lod + 0.5), mip linear blends levels
//   floor(lod) and floor(lod) + 1 with weights 1 - frac(lod) and frac(lod); both clamped to the
//   chain;
// - comparison (sample_c, 22.4.19): each texel's x is compared as `reference {func} texel`
//   (1 passes, 0 fails; border texels use the border colour's x), then the 0/1 results are
//   filtered like colours. Point gives one compare, linear the bilinear-weighted 2 x 2 (PCF).
//   For UNORM formats the reference is first clamped to [0, 1] and quantized to 8 bits; for
//   float formats (R32_FLOAT, D32_FLOAT) it is compared as is.
// Arithmetic is float32 throughout. The spec's fixed-point steps ask for "at least" 16.8 texel
// coordinates and 8.8 LODs, so float32 (finer) conforms; NaN coordinates become 0, as the
// spec's float-to-fixed conversion does. Anisotropic filtering is not provided.
//
// Implementation: the LOD is computed inline here; the filtering is in texture.cpp, in kernels
// built per format and address-mode pair (both axes Wrap, both Clamp, or any other pair read
// from the sampler at run time), chosen by one table look-up per call. A kernel range-reduces
// the coordinates once for both levels of a trilinear sample, computes both levels' texel
// coordinates and weights in one 4-lane SIMD pass and converts UNORM8 texels four channels at a
// time; the arithmetic is the spec's in a fixed order, so the results are the same bits as the
// straightforward per-texel evaluation (NaN results aside: D3D11 leaves their sign open).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/sampler.hpp"
#include "pipeline/lane_math.hpp"
#include "pipeline/lanes.hpp"
#include "raster/surface.hpp"

namespace tessera::pipeline {

class TextureView;
class Texture2D;

namespace detail {

/// The HLSL Texture2D methods, shared by TextureView and Texture2D (both give a view()).
template <class Derived>
class TextureMethods {
public:
    /// HLSL Load(int3(x, y, mip)): the texel unfiltered. Out of range (x, y or mip) gives 0 in
    /// the format's channels and the defaults (0, 0, 0, 1) in the others, as D3D11's ld does.
    glm::vec4 Load(glm::ivec3 location) const noexcept;

    /// HLSL GetDimensions: size of level `mip` and the number of levels. For a mip out of
    /// range width and height are 0 and levels is still the count (D3D11 resinfo).
    void GetDimensions(int mip, int& width, int& height, int& levels) const noexcept;
    void GetDimensions(int& width, int& height) const noexcept;

    /// HLSL Sample with the quad's derivatives passed explicitly (see the file comment).
    glm::vec4 Sample(const SamplerState& sampler, glm::vec2 uv, glm::vec2 ddx_uv, glm::vec2 ddy_uv) const noexcept;
    /// HLSL SampleLevel: the LOD given (MipLODBias and MinLOD/MaxLOD still apply).
    glm::vec4 SampleLevel(const SamplerState& sampler, glm::vec2 uv, float lod) const noexcept;
    /// SampleLevel for N lanes: each lane as the one-lane SampleLevel, with the filter and
    /// address decisions made once for all N (same bits as N one-lane calls).
    template <int N>
    LaneVec<4, Lanes<N>> SampleLevel(const SamplerState& sampler, const LaneVec<2, Lanes<N>>& uv,
                                     float lod) const noexcept;
    /// Sample for N lanes (derivatives per lane): each lane as the one-lane Sample.
    template <int N>
    LaneVec<4, Lanes<N>> Sample(const SamplerState& sampler, const LaneVec<2, Lanes<N>>& uv,
                                const LaneVec<2, Lanes<N>>& ddx_uv, const LaneVec<2, Lanes<N>>& ddy_uv) const noexcept;
    /// HLSL SampleGrad: derivatives supplied by the shader.
    glm::vec4 SampleGrad(const SamplerState& sampler, glm::vec2 uv, glm::vec2 ddx_uv, glm::vec2 ddy_uv) const noexcept;
    /// HLSL SampleCmp: comparison filtering (PCF with a linear comparison filter), derivatives
    /// explicit as for Sample. Uses sampler.comparison_func whatever the filter's comparison bit.
    float SampleCmp(const SamplerState& sampler, glm::vec2 uv, float compare_value, glm::vec2 ddx_uv,
                    glm::vec2 ddy_uv) const noexcept;
    /// HLSL SampleCmpLevelZero: comparison filtering at LOD 0 (bias and clamps still apply).
    float SampleCmpLevelZero(const SamplerState& sampler, glm::vec2 uv, float compare_value) const noexcept;
    /// SampleCmpLevelZero for N lanes: the lanes of `active` as the one-lane call, the others 0.
    template <int N>
    Lanes<N> SampleCmpLevelZero(const SamplerState& sampler, const LaneVec<2, Lanes<N>>& uv, Lanes<N> compare_value,
                                LaneMask<N> active) const noexcept;

    /// SampleLevel for N lanes through a FixedSampler: the kernel is its type's, with no test of
    /// filter or address mode (both axes Clamp or both Wrap; level 0 magnified, or the only
    /// level, point or bilinear). Elsewhere (other address modes, a chain minified) as the
    /// SamplerState form, out of line. The same bits as N one-lane calls.
    template <Filter F, TextureAddressMode U, TextureAddressMode V, int N>
    LaneVec<4, Lanes<N>> SampleLevel(const FixedSampler<F, U, V>& sampler, const LaneVec<2, Lanes<N>>& uv,
                                     float lod) const noexcept;
    /// Sample for N lanes through a FixedSampler: as SampleLevel's, and a trilinear filter of an
    /// R8G8B8A8_UNORM chain, by the type's kernel.
    template <Filter F, TextureAddressMode U, TextureAddressMode V, int N>
    LaneVec<4, Lanes<N>> Sample(const FixedSampler<F, U, V>& sampler, const LaneVec<2, Lanes<N>>& uv,
                                const LaneVec<2, Lanes<N>>& ddx_uv, const LaneVec<2, Lanes<N>>& ddy_uv) const noexcept;
    /// SampleCmpLevelZero for N lanes through a FixedSampler: both axes Clamp, a float level 0,
    /// point or linear (PCF) by the type's kernel; elsewhere as the SamplerState form, out of line.
    template <Filter F, TextureAddressMode U, TextureAddressMode V, int N>
    Lanes<N> SampleCmpLevelZero(const FixedSampler<F, U, V>& sampler, const LaneVec<2, Lanes<N>>& uv,
                                Lanes<N> compare_value, LaneMask<N> active) const noexcept;

    /// HLSL CalculateLevelOfDetail with explicit derivatives: the LOD after bias and the
    /// sampler's clamps, then clamped to [0, mip_levels - 1]. 0 when nothing is bound.
    float CalculateLevelOfDetail(const SamplerState& sampler, glm::vec2 ddx_uv, glm::vec2 ddy_uv) const noexcept;
    /// HLSL CalculateLevelOfDetailUnclamped: log2 of the larger derivative length in texels of
    /// level 0, without bias or clamps (may be negative or -inf).
    float CalculateLevelOfDetailUnclamped(glm::vec2 ddx_uv, glm::vec2 ddy_uv) const noexcept;

private:
    TextureView self() const noexcept;
};

}  // namespace detail

/// A borrowed, read-only mip chain: nothing, one Surface, or a Texture2D's levels.
/// Two words; pass and store by value. It has the HLSL Texture2D methods (Load, GetDimensions,
/// Sample, SampleLevel, SampleGrad, SampleCmp, SampleCmpLevelZero, CalculateLevelOfDetail), as
/// the free functions Load(), Sample() and so on below, which call them.
class TextureView : public detail::TextureMethods<TextureView> {
public:
    /// Nothing bound: every load and sample returns 0.
    constexpr TextureView() noexcept = default;
    /// Views one surface as a one-level texture (an empty surface views as nothing bound).
    TextureView(const raster::Surface& surface) noexcept
        : levels_(surface.empty() ? nullptr : &surface), count_(surface.empty() ? 0 : 1) {}
    /// Views a texture's whole chain.
    TextureView(const Texture2D& texture) noexcept;
    // A view of a temporary would dangle.
    TextureView(const raster::Surface&&) = delete;
    TextureView(const Texture2D&&) = delete;
    /// Views a caller-owned chain. Throws std::invalid_argument unless every level is non-empty,
    /// of level 0's format, and of size max(1, size0 >> i), with at most a full chain of levels.
    explicit TextureView(std::span<const raster::Surface> chain);

    bool bound() const noexcept { return count_ > 0; }  ///< false: "nothing bound"
    int mip_levels() const noexcept { return count_; }  ///< 0 when nothing is bound
    /// Throws std::out_of_range for a level outside 0 .. mip_levels() - 1.
    const raster::Surface& level(int mip) const;
    /// The chain, level 0 first (empty when nothing is bound).
    std::span<const raster::Surface> levels() const noexcept { return {levels_, std::size_t(count_)}; }
    int width() const noexcept { return count_ > 0 ? levels_[0].width() : 0; }  ///< of level 0 (0 if none)
    int height() const noexcept { return count_ > 0 ? levels_[0].height() : 0; }  ///< of level 0 (0 if none)

    /// Itself: what the HLSL methods sample, as for Texture2D::view().
    TextureView view() const noexcept { return *this; }

private:
    const raster::Surface* levels_ = nullptr;
    int count_ = 0;
};

/// An owned mip chain of surfaces, all of one format; level 0 is the image. It has the HLSL
/// Texture2D methods, as TextureView has.
class Texture2D : public detail::TextureMethods<Texture2D> {
public:
    /// No levels: views of it are "nothing bound".
    Texture2D() = default;
    /// Takes `level0` as the only level. Throws std::invalid_argument if it is empty.
    explicit Texture2D(raster::Surface level0);
    /// 8-bit pixels, rows top to bottom, tightly packed: channels 1 gives R8_UNORM, 4 gives
    /// R8G8B8A8_UNORM, 3 (RGB) gives R8G8B8A8_UNORM with alpha 255 (1.0). Throws
    /// std::invalid_argument for another channel count, a bad size, or a pixel count that is
    /// not width * height * channels.
    Texture2D(std::span<const std::uint8_t> pixels, int width, int height, int channels);

    /// Replaces the levels after 0 with the full chain built from level 0, as D3D11
    /// GenerateMips: each level max(1, floor(size / 2)) per axis down to 1 x 1, each texel the
    /// bilinear (2 x 2 box) sample of the level above at the texel's centre, so odd sizes do not
    /// shift; the result is stored in the format (UNORM8 rounds to nearest). Throws
    /// std::logic_error on an empty texture and std::invalid_argument for D32_FLOAT (D3D11
    /// cannot GenerateMips on depth). Invalidates views of this texture.
    void generate_mips();

    bool empty() const noexcept { return levels_.empty(); }  ///< true when it has no levels
    int mip_levels() const noexcept { return int(levels_.size()); }  ///< 0 when empty
    /// Throws std::out_of_range for a level outside 0 .. mip_levels() - 1. Writing a level
    /// through the non-const form must keep its size and format.
    ///@{
    const raster::Surface& level(int mip) const;
    raster::Surface& level(int mip);
    ///@}
    int width() const noexcept { return levels_.empty() ? 0 : levels_[0].width(); }  ///< of level 0 (0 if empty)
    int height() const noexcept { return levels_.empty() ? 0 : levels_[0].height(); }  ///< of level 0 (0 if empty)
    /// Throws std::logic_error on an empty texture.
    raster::Format format() const;

    /// A view of the whole chain, valid until generate_mips() or destruction (not of a
    /// temporary, which would dangle).
    TextureView view() const& noexcept { return TextureView(*this); }
    TextureView view() const&& = delete;

private:
    friend class TextureView;
    std::vector<raster::Surface> levels_;
};

inline TextureView::TextureView(const Texture2D& texture) noexcept
    : levels_(texture.levels_.empty() ? nullptr : texture.levels_.data()), count_(int(texture.levels_.size())) {}

/// The number of levels of a full chain for a width x height level 0: 1 + floor(log2(max)).
int full_mip_count(int width, int height);

namespace detail {

using raster::Format;

/// D3D11 min and max (spec 3.1): a NaN operand gives the other operand.
inline float d3d_min(float a, float b) noexcept { return (a < b || b != b) ? a : b; }
inline float d3d_max(float a, float b) noexcept { return (a > b || b != b) ? a : b; }

/// d3d_min and d3d_max for N lanes.
template <int N>
inline Lanes<N> d3d_min(Lanes<N> a, Lanes<N> b) noexcept { return select((a < b) | (b != b), a, b); }
template <int N>
inline Lanes<N> d3d_max(Lanes<N> a, Lanes<N> b) noexcept { return select((a > b) | (b != b), a, b); }

/// Spec 7.18.11, isotropic, for N lanes: log2 of the larger derivative length in level-0
/// texels. log2(sqrt(m)) is log2(m) / 2 (m, a squared length, is not negative), so no square
/// root is taken; log2 is pipeline::log2, the one written for every width, so that one lane
/// and N give the same bits.
template <int N>
inline Lanes<N> lod_from_gradients(const LaneVec<2, Lanes<N>>& ddx_uv, const LaneVec<2, Lanes<N>>& ddy_uv, int width,
                                   int height) noexcept {
    const float sw = float(width);
    const float sh = float(height);
    const Lanes<N> dxu = ddx_uv.x * sw;
    const Lanes<N> dxv = ddx_uv.y * sh;
    const Lanes<N> dyu = ddy_uv.x * sw;
    const Lanes<N> dyv = ddy_uv.y * sh;
    const Lanes<N> length2_x = dxu * dxu + dxv * dxv;
    const Lanes<N> length2_y = dyu * dyu + dyv * dyv;
    return pipeline::log2(d3d_max(length2_x, length2_y)) * 0.5f;
}
/// lod_from_gradients for one lane: lane 0 of the four-lane form.
inline float lod_from_gradients(glm::vec2 ddx_uv, glm::vec2 ddy_uv, int width, int height) noexcept {
    return lod_from_gradients<4>(LaneVec<2, Lanes<4>>(ddx_uv), LaneVec<2, Lanes<4>>(ddy_uv), width, height)[0];
}

/// Spec 7.18.11: biasedLOD = LOD + MipLODBias; max(MinLOD, min(MaxLOD, biasedLOD)).
inline float bias_and_clamp_lod(float lod, const SamplerState& ss) noexcept {
    return d3d_max(ss.min_lod, d3d_min(ss.max_lod, lod + ss.mip_lod_bias));
}
/// bias_and_clamp_lod for N lanes.
template <int N>
inline Lanes<N> bias_and_clamp_lod(Lanes<N> lod, const SamplerState& ss) noexcept {
    return d3d_max(Lanes<N>(ss.min_lod), d3d_min(Lanes<N>(ss.max_lod), lod + ss.mip_lod_bias));
}

/// The sampling kernels (texture.cpp): filtering of a bound chain at an LOD that already has
/// bias and sampler clamps applied (spec 7.18.10), built for one format and address-mode pair,
/// of colours (Sample*) and of comparisons against a reference not yet quantized (SampleCmp*).
struct SamplingKernels {
    glm::vec4 (*sample)(const raster::Surface* levels, int count, const SamplerState& ss, glm::vec2 uv,
                        float lod) noexcept;
    float (*compare)(const raster::Surface* levels, int count, const SamplerState& ss, glm::vec2 uv, float reference,
                     float lod) noexcept;
};

/// The kernels by format (raster::Format's value) and address-mode pair: both axes Wrap, both
/// Clamp, or any other pair (the modes then read from the sampler).
extern const SamplingKernels sampling_kernels[5][3];

inline const SamplingKernels& kernels_for(Format format, const SamplerState& ss) noexcept {
    const int pair = ss.address_u != ss.address_v                 ? 2
                     : ss.address_u == TextureAddressMode::Wrap  ? 0
                     : ss.address_u == TextureAddressMode::Clamp ? 1
                                                                 : 2;
    return sampling_kernels[unsigned(format)][pair];
}

/// The texel along an axis of n texels that the point filter reads at normalized coordinate
/// u under Clamp or Wrap addressing (spec 7.18.6, 7.18.7, 7.18.9), with the kernels'
/// arithmetic (texture.cpp) step for step, so the same bits: range reduction, s = u * n with a
/// NaN taken as 0, floor, then the address mode.
template <TextureAddressMode Mode>
inline int point_texel(float u, int n) noexcept {
    static_assert(Mode == TextureAddressMode::Clamp || Mode == TextureAddressMode::Wrap);
    if constexpr (Mode == TextureAddressMode::Clamp) {
        u = u <= -10.0f ? -10.0f : (u >= 10.0f ? 10.0f : u);  // NaN stays NaN
    } else {
        u = (u < 0.0f ? -u : u) < 8388608.0f ? u - std::floor(u) : u - u;  // whole, infinite or NaN: 0 or NaN
    }
    float s = u * float(n);
    if (s != s) s = 0.0f;
    int t = int(s);
    if (float(t) > s) --t;  // floor: |s| <= 10 * 16384
    if constexpr (Mode == TextureAddressMode::Clamp) return t < 0 ? 0 : (t >= n ? n - 1 : t);
    else return t == n ? 0 : t;  // u in [0, 1]: t in [0, n]
}

/// Filters at an LOD with bias and clamps applied. Point filtering of one level in Clamp or
/// Wrap mode on both axes (render textures read 1:1 by full-screen passes) is done here,
/// inlined into the pixel stage; everything else goes to the format's kernel.
inline glm::vec4 sample_lod(TextureView tex, const SamplerState& ss, glm::vec2 uv, float clamped_lod) noexcept {
    if (!tex.bound()) return glm::vec4(0.0f);
    const raster::Surface* levels = tex.levels().data();
    const bool magnify = !(clamped_lod > 0.0f);
    const bool one_level = magnify || tex.mip_levels() == 1;  // level 0 is the one filtered
    const bool point = magnify ? !filter_mag_linear(ss.filter) : !filter_min_linear(ss.filter);
    if (one_level && point && ss.address_u == ss.address_v) {
        const raster::Surface& s = levels[0];
        if (ss.address_u == TextureAddressMode::Clamp) {
            return s.load(point_texel<TextureAddressMode::Clamp>(uv.x, s.width()),
                          point_texel<TextureAddressMode::Clamp>(uv.y, s.height()));
        }
        if (ss.address_u == TextureAddressMode::Wrap) {
            return s.load(point_texel<TextureAddressMode::Wrap>(uv.x, s.width()),
                          point_texel<TextureAddressMode::Wrap>(uv.y, s.height()));
        }
    }
    return kernels_for(levels[0].format(), ss).sample(levels, tex.mip_levels(), ss, uv, clamped_lod);
}

/// True when the LOD cannot change what a sample of `tex` returns: one level, and the same
/// filter for magnification and minification. Sample and SampleGrad then skip computing it.
inline bool lod_irrelevant(TextureView tex, const SamplerState& ss) noexcept {
    return tex.mip_levels() == 1 && filter_mag_linear(ss.filter) == filter_min_linear(ss.filter);
}

inline float sample_cmp_lod(TextureView tex, const SamplerState& ss, glm::vec2 uv, float reference,
                            float clamped_lod) noexcept {
    if (!tex.bound()) return 0.0f;
    const raster::Surface* levels = tex.levels().data();
    return kernels_for(levels[0].format(), ss).compare(levels, tex.mip_levels(), ss, uv, reference, clamped_lod);
}

inline glm::vec4 out_of_range_texel(Format format) noexcept {
    const bool one_channel = format == Format::R8_UNORM || format == Format::R32_FLOAT || format == Format::D32_FLOAT;
    return {0.0f, 0.0f, 0.0f, one_channel ? 1.0f : 0.0f};
}

template <class Derived>
inline TextureView TextureMethods<Derived>::self() const noexcept {
    return static_cast<const Derived&>(*this).view();
}

template <class Derived>
inline glm::vec4 TextureMethods<Derived>::Load(glm::ivec3 location) const noexcept {
    const TextureView tex = self();
    if (!tex.bound()) return glm::vec4(0.0f);
    const raster::Surface& level0 = tex.levels()[0];
    if (location.z < 0 || location.z >= tex.mip_levels()) return out_of_range_texel(level0.format());
    const raster::Surface& s = tex.levels()[std::size_t(location.z)];
    if (unsigned(location.x) >= unsigned(s.width()) || unsigned(location.y) >= unsigned(s.height())) {
        return out_of_range_texel(s.format());
    }
    return s.load(location.x, location.y);
}

template <class Derived>
inline void TextureMethods<Derived>::GetDimensions(int mip, int& width, int& height, int& levels) const noexcept {
    const TextureView tex = self();
    levels = tex.mip_levels();
    if (mip < 0 || mip >= levels) {
        width = 0;
        height = 0;
        return;
    }
    width = tex.levels()[std::size_t(mip)].width();
    height = tex.levels()[std::size_t(mip)].height();
}

template <class Derived>
inline void TextureMethods<Derived>::GetDimensions(int& width, int& height) const noexcept {
    int levels = 0;
    GetDimensions(0, width, height, levels);
}

template <class Derived>
inline glm::vec4 TextureMethods<Derived>::Sample(const SamplerState& sampler, glm::vec2 uv, glm::vec2 ddx_uv,
                                                 glm::vec2 ddy_uv) const noexcept {
    return SampleGrad(sampler, uv, ddx_uv, ddy_uv);
}

template <class Derived>
inline glm::vec4 TextureMethods<Derived>::SampleLevel(const SamplerState& sampler, glm::vec2 uv,
                                                      float lod) const noexcept {
    return sample_lod(self(), sampler, uv, bias_and_clamp_lod(lod, sampler));
}

/// reduce_range's Clamp (spec 7.18.6) for N lanes: u clamped to [-10, 10], a NaN staying NaN.
template <int N>
inline Lanes<N> clamp_range(Lanes<N> u) noexcept {
    return select(u <= -10.0f, Lanes<N>(-10.0f), select(u >= 10.0f, Lanes<N>(10.0f), u));
}

/// point_texel for N lanes at once: the same steps, lane by lane, in vector form.
template <TextureAddressMode Mode, int N>
inline typename LaneMask<N>::Vector point_texels(Lanes<N> u, int n) noexcept {
    static_assert(Mode == TextureAddressMode::Clamp || Mode == TextureAddressMode::Wrap);
    using Ints = typename LaneMask<N>::Vector;
    const auto floor_small = [](Lanes<N> x) {  // floor of |x| < 2^23, as point_texel's int steps
        const Ints t = __builtin_convertvector(x.v, Ints);
        const Lanes<N> f(__builtin_convertvector(t, typename Lanes<N>::Vector));
        return select(f > x, f - 1.0f, f);
    };
    if constexpr (Mode == TextureAddressMode::Clamp) {
        u = clamp_range(u);
    } else {
        const Lanes<N> magnitude = select(u < 0.0f, -u, u);
        const LaneMask<N> small = magnitude < 8388608.0f;
        u = select(small, u - floor_small(select(small, u, Lanes<N>(0.0f))), u - u);
    }
    Lanes<N> scaled = u * float(n);
    scaled = select(scaled != scaled, Lanes<N>(0.0f), scaled);
    Ints t = __builtin_convertvector(scaled.v, Ints);
    t += (__builtin_convertvector(t, typename Lanes<N>::Vector) > scaled.v);  // -1 where float(t) > s: floor
    if constexpr (Mode == TextureAddressMode::Clamp) {
        t = t < 0 ? Ints{} : t;
        return t >= n ? Ints{} + (n - 1) : t;
    } else {
        return t == n ? Ints{} : t;
    }
}

/// The 32-bit words at `base` + 4 at[i], one per lane, as floats' bits (a gather): built four
/// lanes at a time in registers and joined (join_quads), since an N-wide load of words stored
/// one by one would miss store-to-load forwarding.
template <int N>
inline Lanes<N> gather_word_bits(const std::byte* base, const std::int32_t (&at)[N]) noexcept {
    const auto word = [&](int i) {
        float w;
        std::memcpy(&w, base + std::size_t(at[i]) * 4, 4);
        return w;
    };
    Lanes<4> part[N / 4];
    for (int g = 0; g < N / 4; ++g) {
        part[g] = Lanes<4>(Lanes<4>::Vector{word(4 * g), word(4 * g + 1), word(4 * g + 2), word(4 * g + 3)});
    }
    return join_quads<N>(part);
}

/// The 32-bit words at `base` + 4 index, one per lane (a gather).
template <int N>
inline typename LaneMask<N>::Vector gather_words(const std::byte* base, typename LaneMask<N>::Vector index) noexcept {
    std::int32_t at[N];  // read as an array (see LaneMask::lanes)
    std::memcpy(at, &index, sizeof at);
    const Lanes<N> bits = gather_word_bits<N>(base, at);
    typename LaneMask<N>::Vector words;
    std::memcpy(&words, &bits.v, sizeof words);
    return words;
}

/// The 32-bit words at `base` + 4 index and the words after them, one pair per lane: two
/// gather_words of texels side by side, in half the loads (eight bytes a lane).
template <int N>
inline void gather_word_pairs(const std::byte* base, typename LaneMask<N>::Vector index,
                              typename LaneMask<N>::Vector& first, typename LaneMask<N>::Vector& second) noexcept {
    typedef long long Pairs __attribute__((vector_size(16)));  // two lanes' pairs
    std::int32_t at[N];  // read as an array (see LaneMask::lanes)
    std::memcpy(at, &index, sizeof at);
    Lanes<4> low[N / 4], high[N / 4];
    for (int g = 0; g < N / 4; ++g) {
        long long pair[4];
        for (int i = 0; i < 4; ++i) std::memcpy(&pair[i], base + std::size_t(at[4 * g + i]) * 4, 8);
        const Pairs a = {pair[0], pair[1]}, b = {pair[2], pair[3]};
        Lanes<4>::Vector wa, wb;  // the words, as floats' bits: shuffled, never computed with
        std::memcpy(&wa, &a, sizeof wa);
        std::memcpy(&wb, &b, sizeof wb);
        low[g] = Lanes<4>(__builtin_shufflevector(wa, wb, 0, 2, 4, 6));
        high[g] = Lanes<4>(__builtin_shufflevector(wa, wb, 1, 3, 5, 7));
    }
    const Lanes<N> l = join_quads<N>(low), h = join_quads<N>(high);
    std::memcpy(&first, &l.v, sizeof first);
    std::memcpy(&second, &h.v, sizeof second);
}

/// Whether 16 texel indices are four quads side by side, two rows of eight texels of a level
/// `width` wide (lane 4q + j at index[0] + 2q + (j & 1) + width (j >> 1)): a point sample at the
/// pixels of a full-screen pass, whose two rows of texels are then loaded whole.
inline bool side_by_side_quads(LaneMask<16>::Vector index, std::int32_t width) noexcept {
    using Ints = LaneMask<16>::Vector;
    const Ints across = {0, 1, 0, 1, 2, 3, 2, 3, 4, 5, 4, 5, 6, 7, 6, 7};
    const Ints down = {0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1};
    const Ints first = __builtin_shufflevector(index, index, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0);
    return LaneMask<16>{index != first + across + down * width}.bits() == 0u;
}

/// The lanes of side_by_side_quads' texels of four floats (R32G32B32A32_FLOAT), from the two
/// rows of eight starting at `first`, `pitch` bytes apart: four loads and eight shuffles for
/// what is sixteen loads and transposes otherwise.
inline LaneVec<4, Lanes<16>> load_side_by_side_quads4(const std::byte* first, std::size_t pitch) noexcept {
    using V = Lanes<16>::Vector;
    V a, b, c, d;  // texels 0-3 and 4-7 of the first row, then of the second
    std::memcpy(&a, first, sizeof a);
    std::memcpy(&b, first + sizeof a, sizeof b);
    std::memcpy(&c, first + pitch, sizeof c);
    std::memcpy(&d, first + pitch + sizeof c, sizeof d);
    // Channels 0 and 1 (then 2 and 3) of two quads: lane 8 k + 4 q + j is channel k of quad q's
    // lane j, the texel (j >> 1 ? second row : first row)[2 q + (j & 1)].
    const V xy_left = __builtin_shufflevector(a, c, 0, 4, 16, 20, 8, 12, 24, 28, 1, 5, 17, 21, 9, 13, 25, 29);
    const V zw_left = __builtin_shufflevector(a, c, 2, 6, 18, 22, 10, 14, 26, 30, 3, 7, 19, 23, 11, 15, 27, 31);
    const V xy_right = __builtin_shufflevector(b, d, 0, 4, 16, 20, 8, 12, 24, 28, 1, 5, 17, 21, 9, 13, 25, 29);
    const V zw_right = __builtin_shufflevector(b, d, 2, 6, 18, 22, 10, 14, 26, 30, 3, 7, 19, 23, 11, 15, 27, 31);
    LaneVec<4, Lanes<16>> out;
    out.x = Lanes<16>(__builtin_shufflevector(xy_left, xy_right, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23));
    out.y = Lanes<16>(__builtin_shufflevector(xy_left, xy_right, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31));
    out.z = Lanes<16>(__builtin_shufflevector(zw_left, zw_right, 0, 1, 2, 3, 4, 5, 6, 7, 16, 17, 18, 19, 20, 21, 22, 23));
    out.w = Lanes<16>(__builtin_shufflevector(zw_left, zw_right, 8, 9, 10, 11, 12, 13, 14, 15, 24, 25, 26, 27, 28, 29, 30, 31));
    return out;
}

/// The lanes of side_by_side_quads' 32-bit texels, from the two rows of eight starting at
/// `first`, `pitch` bytes apart: two loads and a shuffle.
inline Lanes<16> load_side_by_side_quads1(const std::byte* first, std::size_t pitch) noexcept {
    Lanes<8>::Vector top, bottom;
    std::memcpy(&top, first, sizeof top);
    std::memcpy(&bottom, first + pitch, sizeof bottom);
    return Lanes<16>(__builtin_shufflevector(top, bottom, 0, 1, 8, 9, 2, 3, 10, 11, 4, 5, 12, 13, 6, 7, 14, 15));
}

/// The texels of level `s` at texel indices y * width + x, one per lane (a gather), converted
/// as Surface::load converts them: the same bits.
template <int N>
inline LaneVec<4, Lanes<N>> gather_texels(const raster::Surface& s, typename LaneMask<N>::Vector index) noexcept {
    using Ints = typename LaneMask<N>::Vector;
    using Floats = typename Lanes<N>::Vector;
    const std::byte* base = s.bytes().data();
    const raster::Format format = s.format();
    if constexpr (N == 16) {
        // Every lane's texel read as the gather reads it, so the same bits.
        const bool floats4 = format == raster::Format::R32G32B32A32_FLOAT;
        const bool floats1 = format == raster::Format::R32_FLOAT || format == raster::Format::D32_FLOAT;
        if ((floats4 || floats1) && side_by_side_quads(index, s.width())) {
            const std::size_t bytes = floats4 ? 16 : 4;
            const std::byte* first = base + std::size_t(index[0]) * bytes;
            const std::size_t pitch = std::size_t(s.width()) * bytes;
            // A full-screen pass reads on along both rows, a batch of eight texels after another:
            // the texels 64 on are fetched now, ahead of the hardware's prefetcher, which starts
            // over at each row of a tile (a prefetch past the level's end is ignored; the address
            // computed as an integer, as it may lie past the level). The vertical blur, ten rows
            // a batch, gains most; 32 on gains less (docs/benchmarks.md).
            const std::uintptr_t ahead = reinterpret_cast<std::uintptr_t>(first) + 64 * bytes;
            __builtin_prefetch(reinterpret_cast<const void*>(ahead));
            __builtin_prefetch(reinterpret_cast<const void*>(ahead + pitch));
            if (floats4) return load_side_by_side_quads4(first, pitch);
            return {load_side_by_side_quads1(first, pitch), Lanes<16>(0.0f), Lanes<16>(0.0f), Lanes<16>(1.0f)};
        }
    }
    std::int32_t at[N];  // read as an array (see LaneMask::lanes)
    std::memcpy(at, &index, sizeof at);
    LaneVec<4, Lanes<N>> out{};  // (zeroed: GCC sees the switch below miss a format)
    switch (format) {
    case raster::Format::R32G32B32A32_FLOAT: {
        // Each quad's four texels transposed, the channels joined in registers (join_quads).
        Lanes<4> part[4][N / 4];
        for (int g = 0; g < N / 4; ++g) {
            Lanes<4>::Vector texel[4], channel[4];
            for (int i = 0; i < 4; ++i) std::memcpy(&texel[i], base + std::size_t(at[4 * g + i]) * 16, 16);
            transpose4(texel, channel);
            for (int c = 0; c < 4; ++c) part[c][g] = Lanes<4>(channel[c]);
        }
        for (int c = 0; c < 4; ++c) out[c] = join_quads<N>(part[c]);
        return out;
    }
    case raster::Format::R8G8B8A8_UNORM: {
        const Ints w = gather_words<N>(base, index);
        for (int c = 0; c < 4; ++c) {  // unorm8_to_float: value * (1 / 255)
            out[c] = Lanes<N>(__builtin_convertvector((w >> (8 * c)) & 255, Floats)) * (1.0f / 255.0f);
        }
        return out;
    }
    case raster::Format::R32_FLOAT:
    case raster::Format::D32_FLOAT:
        out.x = gather_word_bits<N>(base, at);
        break;
    case raster::Format::R8_UNORM: {
        Ints w;
        std::int32_t byte[N];
        for (int i = 0; i < N; ++i) byte[i] = std::int32_t(std::uint8_t(base[at[i]]));
        std::memcpy(&w, byte, sizeof w);
        out.x = Lanes<N>(__builtin_convertvector(w, Floats)) * (1.0f / 255.0f);
        break;
    }
    }
    out.y = Lanes<N>(0.0f);  // one-channel formats: D3D11's defaults
    out.z = Lanes<N>(0.0f);
    out.w = Lanes<N>(1.0f);
    return out;
}

/// Point samples of level 0 for N lanes in address mode Mode: texel coordinates as point_texel
/// computes them, then one gather.
template <TextureAddressMode Mode, int N>
inline LaneVec<4, Lanes<N>> point_samples(const raster::Surface& s, const LaneVec<2, Lanes<N>>& uv) noexcept {
    return gather_texels<N>(s, point_texels<Mode>(uv.y, s.height()) * s.width() + point_texels<Mode>(uv.x, s.width()));
}

/// One axis of a bilinear footprint for N lanes (spec 7.18.8, LevelFilter::bilinear): of the
/// range-reduced coordinate r on an axis of n texels, s = r n - 0.5 (NaN taken as 0, spec
/// 3.2.4.1), texels floor(s) and floor(s) + 1 addressed in Mode, and frac(s), the second's weight.
template <int N>
struct BilinearAxis {
    typename LaneMask<N>::Vector t0, t1;  ///< the texels floor(s) and floor(s) + 1, addressed
    Lanes<N> frac;                        ///< frac(s): the weight of t1 (t0's is 1 - frac)
};

template <TextureAddressMode Mode, int N>
inline BilinearAxis<N> bilinear_axis(Lanes<N> r, typename LaneMask<N>::Vector n) noexcept {
    static_assert(Mode == TextureAddressMode::Clamp || Mode == TextureAddressMode::Wrap);
    using F = Lanes<N>;
    using Ints = typename LaneMask<N>::Vector;
    using Floats = typename F::Vector;
    F s = r * F(__builtin_convertvector(n, Floats)) - 0.5f;
    s = select(s != s, F(0.0f), s);
    Ints t = __builtin_convertvector(s.v, Ints);
    t += __builtin_convertvector(t, Floats) > s.v;  // floor: -1 where truncation rounded up
    BilinearAxis<N> a;
    a.frac = s - F(__builtin_convertvector(t, Floats));
    if constexpr (Mode == TextureAddressMode::Wrap) {  // r in [0, 1]: t in [-1, n - 1]
        a.t1 = t + 1 == n ? Ints{} : t + 1;
        a.t0 = t < 0 ? n - 1 : t;
    } else {
        a.t1 = t + 1 < 0 ? Ints{} : (t + 1 >= n ? n - 1 : t + 1);
        a.t0 = t < 0 ? Ints{} : (t >= n ? n - 1 : t);
    }
    return a;
}

/// Range reduction (spec 7.18.6) of both coordinates for N lanes, as reduce_range (Clamp) and
/// wrap4 (Wrap) compute it: the same bits.
template <TextureAddressMode Mode, int N>
inline LaneVec<2, Lanes<N>> reduce_range_lanes(const LaneVec<2, Lanes<N>>& uv) noexcept {
    static_assert(Mode == TextureAddressMode::Clamp || Mode == TextureAddressMode::Wrap);
    using F = Lanes<N>;
    using Ints = typename LaneMask<N>::Vector;
    using Floats = typename F::Vector;
    LaneVec<2, F> r;
    for (int c = 0; c < 2; ++c) {
        const F u = uv[c];
        if constexpr (Mode == TextureAddressMode::Clamp) {
            r[c] = clamp_range(u);
        } else {
            // u - floor(u) where |u| < 2^23 (floor by truncation), else u - u.
            const LaneMask<N> small = select(u < 0.0f, -u, u) < 8388608.0f;
            const F x = select(small, u, F(0.0f));
            Ints t = __builtin_convertvector(x.v, Ints);
            t += __builtin_convertvector(t, Floats) > x.v;  // -1 where truncation rounded up
            r[c] = u - select(small, F(__builtin_convertvector(t, Floats)), u);
        }
    }
    return r;
}

/// Bilinear samples of one level for N lanes in address mode Mode on both axes: texture.cpp's
/// sample kernel at one level with a linear filter in vector form (spec 7.18.8: the 2 x 2 texels
/// of s = u size - 0.5 weighted, summed in the kernel's order; the same bits), any format.
template <TextureAddressMode Mode, int N>
inline LaneVec<4, Lanes<N>> bilinear_samples(const raster::Surface& level, const LaneVec<2, Lanes<N>>& uv) noexcept {
    using F = Lanes<N>;
    using Ints = typename LaneMask<N>::Vector;
    const int width = level.width();
    const LaneVec<2, F> r = reduce_range_lanes<Mode>(uv);
    const BilinearAxis<N> u = bilinear_axis<Mode, N>(r.x, Ints{} + width);
    const BilinearAxis<N> v = bilinear_axis<Mode, N>(r.y, Ints{} + level.height());
    const F wu0 = 1.0f - u.frac, wv0 = 1.0f - v.frac;
    const F weight[4] = {wu0 * wv0, wu0 * v.frac, u.frac * wv0, u.frac * v.frac};  // (x0,y0) (x0,y1) (x1,y0) (x1,y1)
    const Ints index[4] = {v.t0 * width + u.t0, v.t1 * width + u.t0, v.t0 * width + u.t1, v.t1 * width + u.t1};
    LaneVec<4, F> out = gather_texels<N>(level, index[0]);
    for (int c = 0; c < 4; ++c) out[c] = out[c] * weight[0];
    for (int k = 1; k < 4; ++k) {
        const LaneVec<4, F> texel = gather_texels<N>(level, index[k]);
        for (int c = 0; c < 4; ++c) out[c] = out[c] + texel[c] * weight[k];
    }
    return out;
}

/// Comparison samples of a one-channel float level (R32_FLOAT, D32_FLOAT) for N lanes, both
/// axes Clamp: texture.cpp's compare kernel at one level in vector form (spec 7.18.15; the same
/// operations in the same order, so the same bits). Point: the compare of texel floor(u size);
/// linear: the bilinear-weighted compares of the 2 x 2 texels of s = u size - 0.5. Every lane's
/// texels are inside the level (the clamp), whatever its coordinates.
template <bool Linear, int N>
inline Lanes<N> compare_samples_clamp(const raster::Surface& level, const LaneVec<2, Lanes<N>>& uv, Lanes<N> reference,
                                      ComparisonFunc func) noexcept {
    using F = Lanes<N>;
    using Ints = typename LaneMask<N>::Vector;
    const int width = level.width(), height = level.height();
    const auto compare_at = [&](Ints index) {  // 1 where `reference func texel`, else 0
        const F texel = gather_texels<N>(level, index).x;
        return select(compare_mask(func, reference, texel), F(1.0f), F(0.0f));
    };
    if constexpr (!Linear) {
        return compare_at(point_texels<TextureAddressMode::Clamp>(uv.y, height) * width +
                          point_texels<TextureAddressMode::Clamp>(uv.x, width));
    }
    const BilinearAxis<N> u = bilinear_axis<TextureAddressMode::Clamp, N>(clamp_range(uv.x), Ints{} + width);
    const BilinearAxis<N> v = bilinear_axis<TextureAddressMode::Clamp, N>(clamp_range(uv.y), Ints{} + height);
    const F wu0 = 1.0f - u.frac, wv0 = 1.0f - v.frac;
    // (x0, y0), (x0, y1), (x1, y0), (x1, y1), summed in the kernel's order.
    F out = compare_at(v.t0 * width + u.t0) * (wu0 * wv0);
    out = out + compare_at(v.t1 * width + u.t0) * (wu0 * v.frac);
    out = out + compare_at(v.t0 * width + u.t1) * (u.frac * wv0);
    return out + compare_at(v.t1 * width + u.t1) * (u.frac * v.frac);
}

/// Whether the lane sampler filters `tex` with `ss` in trilinear_samples: an R8G8B8A8_UNORM chain,
/// minification, magnification and mips linear, both axes Wrap or both Clamp.
inline bool lane_trilinear(TextureView tex, const SamplerState& ss) noexcept {
    return tex.bound() && tex.levels()[0].format() == raster::Format::R8G8B8A8_UNORM &&
           filter_min_linear(ss.filter) && filter_mag_linear(ss.filter) && filter_mip_linear(ss.filter) &&
           ss.address_u == ss.address_v &&
           (ss.address_u == TextureAddressMode::Wrap || ss.address_u == TextureAddressMode::Clamp);
}

/// Trilinear samples for N lanes of an R8G8B8A8_UNORM chain in address mode Mode on both axes,
/// each lane at its own LOD (bias and clamps applied): texture.cpp's sample kernel in vector form
/// (spec 7.18.6, 7.18.8, 7.18.10: the same operations in the same order, so the same bits), with
/// the four texels of each level gathered per lane.
template <TextureAddressMode Mode, int N>
inline LaneVec<4, Lanes<N>> trilinear_samples(TextureView tex, const LaneVec<2, Lanes<N>>& uv, Lanes<N> lod) noexcept {
    static_assert(Mode == TextureAddressMode::Clamp || Mode == TextureAddressMode::Wrap);
    using F = Lanes<N>;
    using Ints = typename LaneMask<N>::Vector;
    using Floats = typename F::Vector;
    const auto to_float = [](Ints i) { return F(__builtin_convertvector(i, Floats)); };
    // Mip selection (sample_at_lod): level 0 alone when magnifying (lod <= 0) or at one level;
    // at or past the last level, the last alone; else floor(lod) and the next, by frac(lod).
    const std::span<const raster::Surface> levels = tex.levels();
    const int last = int(levels.size()) - 1;
    const LaneMask<N> between = (lod > 0.0f) & (lod < float(last));
    const Ints whole = __builtin_convertvector(select(between, lod, F(0.0f)).v, Ints);  // lod > 0: int() is floor()
    const Ints level_a = last == 0 ? Ints{} : (((lod >= float(last)) & (lod > 0.0f)).v ? Ints{} + last : whole);
    const F w1 = select(between, lod - to_float(whole), F(0.0f));
    const Ints level_b = level_a - (w1 != F(0.0f)).v;  // the next level where it is blended (true is -1)
    const LaneVec<2, F> r = reduce_range_lanes<Mode>(uv);
    // One level's bilinear filter (spec 7.18.8, LevelFilter::bilinear): texels floor(s) and
    // floor(s) + 1 of s = u * size - 0.5, weighted 1 - frac(s) and frac(s). fetch(index, u,
    // words) reads the words of the four texels at indices y * width + x.
    const auto bilinear = [&](Ints width, Ints height, auto fetch) {
        const BilinearAxis<N> u = bilinear_axis<Mode, N>(r[0], width), v = bilinear_axis<Mode, N>(r[1], height);
        const F wu0 = 1.0f - u.frac, wv0 = 1.0f - v.frac, wu1 = u.frac, wv1 = v.frac;
        const F weight[4] = {wu0 * wv0, wu0 * wv1, wu1 * wv0, wu1 * wv1};  // (x0,y0) (x0,y1) (x1,y0) (x1,y1)
        const Ints index[4] = {v.t0 * width + u.t0, v.t1 * width + u.t0, v.t0 * width + u.t1, v.t1 * width + u.t1};
        Ints words[4];
        fetch(index, u, words);
        LaneVec<4, F> out;
        for (int k = 0; k < 4; ++k) {
            const Ints word = words[k];
            for (int c = 0; c < 4; ++c) {  // unorm8_to_float, then the weighted sum in the kernel's order
                const F texel = to_float((word >> (8 * c)) & 255) * (1.0f / 255.0f);
                out[c] = k == 0 ? texel * weight[0] : out[c] + texel * weight[k];
            }
        }
        return out;
    };
    const LaneMask<N> blend = w1 != F(0.0f);
    const auto mix = [&](const LaneVec<4, F>& a, const LaneVec<4, F>& b) {
        LaneVec<4, F> out;
        for (int c = 0; c < 4; ++c) out[c] = select(blend, a[c] * (1.0f - w1) + b[c] * w1, a[c]);
        return out;
    };
    // Where every live lane reads the same level (the usual case: the LOD changes slowly across
    // a few quads), the level's size and address are one for all lanes. The other lanes then
    // read texels inside those levels, whatever their own LOD, and their results are not used.
    const unsigned full = (1u << N) - 1u, live = live_lanes & full;
    std::int32_t la[N];
    std::memcpy(la, &level_a, sizeof la);
    const int first = la[live ? __builtin_ctz(live) : 0];
    if ((LaneMask<N>{level_a == first}.bits() | ~live | ~full) == ~0u) {
        const raster::Surface& a = levels[std::size_t(first)];
        const auto one_level = [&](const raster::Surface& s) {
            const std::byte* base = s.bytes().data();
            const auto fetch = [&](const Ints (&index)[4], const BilinearAxis<N>& u, Ints (&words)[4]) {
                if (LaneMask<N>{u.t1 == u.t0 + 1}.bits() == full) {  // no lane wraps or clamps across
                    gather_word_pairs<N>(base, index[0], words[0], words[2]);
                    gather_word_pairs<N>(base, index[1], words[1], words[3]);
                } else {
                    for (int k = 0; k < 4; ++k) words[k] = gather_words<N>(base, index[k]);
                }
            };
            return bilinear(Ints{} + s.width(), Ints{} + s.height(), fetch);
        };
        const LaneVec<4, F> out_a = one_level(a);
        if (!any(blend)) return out_a;
        return mix(out_a, one_level(levels[std::size_t(first < last ? first + 1 : last)]));
    }
    // Else each lane's sizes and addresses.
    std::int32_t lb[N], size[4][N];
    const std::byte* base[2][N];
    std::memcpy(lb, &level_b, sizeof lb);
    for (int i = 0; i < N; ++i) {
        const raster::Surface& a = levels[std::size_t(la[i])];
        const raster::Surface& b = levels[std::size_t(lb[i])];
        size[0][i] = a.width();
        size[1][i] = a.height();
        size[2][i] = b.width();
        size[3][i] = b.height();
        base[0][i] = a.bytes().data();
        base[1][i] = b.bytes().data();
    }
    const auto lane_levels = [&](int l) {
        Ints n[2];
        for (int c = 0; c < 2; ++c) std::memcpy(&n[c], size[2 * l + c], sizeof n[c]);
        const auto fetch_one = [&](Ints index) {
            std::int32_t at[N], word[N];
            std::memcpy(at, &index, sizeof at);
            for (int i = 0; i < N; ++i) std::memcpy(&word[i], base[l][i] + std::size_t(at[i]) * 4, 4);
            Ints w;
            std::memcpy(&w, word, sizeof w);
            return w;
        };
        return bilinear(n[0], n[1], [&](const Ints (&index)[4], const BilinearAxis<N>&, Ints (&words)[4]) {
            for (int k = 0; k < 4; ++k) words[k] = fetch_one(index[k]);
        });
    };
    const LaneVec<4, F> out_a = lane_levels(0);
    if (!any(blend)) return out_a;
    return mix(out_a, lane_levels(1));
}

template <class Derived>
template <int N>
inline LaneVec<4, Lanes<N>> TextureMethods<Derived>::SampleLevel(const SamplerState& sampler,
                                                                 const LaneVec<2, Lanes<N>>& uv,
                                                                 float lod) const noexcept {
    const TextureView tex = self();
    const float clamped = bias_and_clamp_lod(lod, sampler);
    // sample_lod's magnification (level 0, the mag filter), decided once for the N lanes.
    if (tex.bound() && !(clamped > 0.0f) && sampler.address_u == sampler.address_v) {
        const raster::Surface& level0 = tex.levels()[0];
        const bool linear = filter_mag_linear(sampler.filter);
        if (sampler.address_u == TextureAddressMode::Clamp) {
            return linear ? bilinear_samples<TextureAddressMode::Clamp>(level0, uv)
                          : point_samples<TextureAddressMode::Clamp>(level0, uv);
        }
        if (sampler.address_u == TextureAddressMode::Wrap) {
            return linear ? bilinear_samples<TextureAddressMode::Wrap>(level0, uv)
                          : point_samples<TextureAddressMode::Wrap>(level0, uv);
        }
    }
    LaneVec<4, Lanes<N>> out(0.0f);
    for (unsigned m = live_lanes & ((1u << N) - 1u); m; m &= m - 1) {
        const int i = __builtin_ctz(m);
        set_lane(out, i, sample_lod(tex, sampler, lane(uv, i), clamped));
    }
    return out;
}

template <class Derived>
template <int N>
inline LaneVec<4, Lanes<N>> TextureMethods<Derived>::Sample(const SamplerState& sampler, const LaneVec<2, Lanes<N>>& uv,
                                                            const LaneVec<2, Lanes<N>>& ddx_uv,
                                                            const LaneVec<2, Lanes<N>>& ddy_uv) const noexcept {
    const TextureView tex = self();
    // One level read the same at every LOD: SampleLevel's path, as the one-lane SampleGrad.
    if (tex.bound() && lod_irrelevant(tex, sampler)) {
        LaneVec<4, Lanes<N>> out(0.0f);
        const bool point = !filter_mag_linear(sampler.filter) && sampler.address_u == sampler.address_v;
        const raster::Surface& level0 = tex.levels()[0];
        if (point && sampler.address_u == TextureAddressMode::Clamp) return point_samples<TextureAddressMode::Clamp>(level0, uv);
        if (point && sampler.address_u == TextureAddressMode::Wrap) return point_samples<TextureAddressMode::Wrap>(level0, uv);
        for (unsigned m = live_lanes & ((1u << N) - 1u); m; m &= m - 1) {
            const int i = __builtin_ctz(m);
            set_lane(out, i, sample_lod(tex, sampler, lane(uv, i), 0.0f));
        }
        return out;
    }
    if (lane_trilinear(tex, sampler)) {
        const Lanes<N> lod = bias_and_clamp_lod(lod_from_gradients(ddx_uv, ddy_uv, tex.width(), tex.height()), sampler);
        if (sampler.address_u == TextureAddressMode::Wrap) return trilinear_samples<TextureAddressMode::Wrap, N>(tex, uv, lod);
        return trilinear_samples<TextureAddressMode::Clamp, N>(tex, uv, lod);
    }
    LaneVec<4, Lanes<N>> out(0.0f);
    for (unsigned m = live_lanes & ((1u << N) - 1u); m; m &= m - 1) {
        const int i = __builtin_ctz(m);
        set_lane(out, i, SampleGrad(sampler, lane(uv, i), lane(ddx_uv, i), lane(ddy_uv, i)));
    }
    return out;
}

template <class Derived>
template <int N>
inline Lanes<N> TextureMethods<Derived>::SampleCmpLevelZero(const SamplerState& sampler, const LaneVec<2, Lanes<N>>& uv,
                                                            Lanes<N> compare_value, LaneMask<N> active) const noexcept {
    const TextureView tex = self();
    const unsigned lanes = active.bits() & live_lanes;
    const float lod = bias_and_clamp_lod(0.0f, sampler);
    const bool magnify = !(lod > 0.0f);
    if (tex.bound() && (magnify || tex.mip_levels() == 1) && sampler.address_u == TextureAddressMode::Clamp &&
        sampler.address_v == TextureAddressMode::Clamp &&
        (tex.levels()[0].format() == raster::Format::R32_FLOAT || tex.levels()[0].format() == raster::Format::D32_FLOAT)) {
        // Level 0 alone (sample_at_lod): magnified, or the only level. Float formats compare
        // the reference unquantized.
        const bool linear = magnify ? filter_mag_linear(sampler.filter) : filter_min_linear(sampler.filter);
        const raster::Surface& level0 = tex.levels()[0];
        const Lanes<N> out = linear ? compare_samples_clamp<true, N>(level0, uv, compare_value, sampler.comparison_func)
                                    : compare_samples_clamp<false, N>(level0, uv, compare_value, sampler.comparison_func);
        return select(LaneMask<N>::from_bits(lanes), out, Lanes<N>(0.0f));
    }
    Lanes<N> out(0.0f);
    for (unsigned m = lanes; m; m &= m - 1) {
        const int i = __builtin_ctz(m);
        out[i] = SampleCmpLevelZero(sampler, lane(uv, i), compare_value[i]);
    }
    return out;
}

/// The SamplerState forms of the N-lane calls, not inlined: what a FixedSampler's call does
/// outside its kernels, kept out of the pixel stage's code (which the instruction cache holds).
template <int N>
[[gnu::noinline]] void sample_level_out_of_line(TextureView tex, const SamplerState& ss, const LaneVec<2, Lanes<N>>& uv,
                                                float lod, LaneVec<4, Lanes<N>>& out) noexcept {
    out = tex.SampleLevel(ss, uv, lod);
}
/// Sample's SamplerState form, not inlined (sample_level_out_of_line).
template <int N>
[[gnu::noinline]] void sample_out_of_line(TextureView tex, const SamplerState& ss, const LaneVec<2, Lanes<N>>& uv,
                                          const LaneVec<2, Lanes<N>>& ddx_uv, const LaneVec<2, Lanes<N>>& ddy_uv,
                                          LaneVec<4, Lanes<N>>& out) noexcept {
    out = tex.Sample(ss, uv, ddx_uv, ddy_uv);
}
/// SampleCmpLevelZero's SamplerState form, not inlined (sample_level_out_of_line).
template <int N>
[[gnu::noinline]] void sample_cmp_level_zero_out_of_line(TextureView tex, const SamplerState& ss,
                                                         const LaneVec<2, Lanes<N>>& uv, const Lanes<N>& compare_value,
                                                         const LaneMask<N>& active, Lanes<N>& out) noexcept {
    out = tex.SampleCmpLevelZero(ss, uv, compare_value, active);
}

/// Level 0 of `tex` (bound) filtered by Filter's magnification filter for N lanes, both axes
/// in Mode: what sample_lod gives there (the vector kernels, the same bits).
template <Filter Filter_, TextureAddressMode Mode, int N>
inline LaneVec<4, Lanes<N>> level0_samples(TextureView tex, const LaneVec<2, Lanes<N>>& uv) noexcept {
    if constexpr (filter_mag_linear(Filter_)) {
        return bilinear_samples<Mode>(tex.levels()[0], uv);
    } else {
        return point_samples<Mode>(tex.levels()[0], uv);
    }
}

/// Whether a FixedSampler's kernels cover its address modes: both Clamp or both Wrap.
template <TextureAddressMode U, TextureAddressMode V>
inline constexpr bool fixed_kernel_modes = U == V && (U == TextureAddressMode::Clamp || U == TextureAddressMode::Wrap);

template <class Derived>
template <Filter F, TextureAddressMode U, TextureAddressMode V, int N>
inline LaneVec<4, Lanes<N>> TextureMethods<Derived>::SampleLevel(const FixedSampler<F, U, V>& sampler,
                                                                 const LaneVec<2, Lanes<N>>& uv,
                                                                 float lod) const noexcept {
    const TextureView tex = self();
    if constexpr (fixed_kernel_modes<U, V>) {
        // sample_lod: magnified, level 0 by the mag filter; so too when minified if the chain
        // has one level and the min filter is the mag filter.
        const float clamped = bias_and_clamp_lod(lod, sampler);
        constexpr bool one_filter = filter_mag_linear(F) == filter_min_linear(F);
        if (tex.bound() && (!(clamped > 0.0f) || (one_filter && tex.mip_levels() == 1))) {
            return level0_samples<F, U, N>(tex, uv);
        }
    }
    LaneVec<4, Lanes<N>> out;
    sample_level_out_of_line<N>(tex, sampler, uv, lod, out);
    return out;
}

template <class Derived>
template <Filter F, TextureAddressMode U, TextureAddressMode V, int N>
inline LaneVec<4, Lanes<N>> TextureMethods<Derived>::Sample(const FixedSampler<F, U, V>& sampler,
                                                            const LaneVec<2, Lanes<N>>& uv,
                                                            const LaneVec<2, Lanes<N>>& ddx_uv,
                                                            const LaneVec<2, Lanes<N>>& ddy_uv) const noexcept {
    const TextureView tex = self();
    if constexpr (fixed_kernel_modes<U, V>) {
        if (tex.bound()) {
            // The SamplerState form's order: one level read the same at every LOD
            // (lod_irrelevant), then the trilinear kernel.
            if constexpr (filter_mag_linear(F) == filter_min_linear(F)) {
                if (tex.mip_levels() == 1) return level0_samples<F, U, N>(tex, uv);
            }
            if constexpr (filter_min_linear(F) && filter_mag_linear(F) && filter_mip_linear(F)) {
                if (tex.levels()[0].format() == raster::Format::R8G8B8A8_UNORM) {
                    const Lanes<N> lod =
                        bias_and_clamp_lod(lod_from_gradients(ddx_uv, ddy_uv, tex.width(), tex.height()), sampler);
                    return trilinear_samples<U, N>(tex, uv, lod);
                }
            }
        }
    }
    LaneVec<4, Lanes<N>> out;
    sample_out_of_line<N>(tex, sampler, uv, ddx_uv, ddy_uv, out);
    return out;
}

template <class Derived>
template <Filter F, TextureAddressMode U, TextureAddressMode V, int N>
inline Lanes<N> TextureMethods<Derived>::SampleCmpLevelZero(const FixedSampler<F, U, V>& sampler,
                                                            const LaneVec<2, Lanes<N>>& uv, Lanes<N> compare_value,
                                                            LaneMask<N> active) const noexcept {
    const TextureView tex = self();
    if constexpr (U == TextureAddressMode::Clamp && V == TextureAddressMode::Clamp) {
        // sample_at_lod at LOD 0 after bias and clamps: level 0 alone when magnified or the
        // only level, by the mag or the min filter; float formats compare the reference as is.
        const float lod = bias_and_clamp_lod(0.0f, sampler);
        const bool magnify = !(lod > 0.0f);
        if (tex.bound() && (magnify || tex.mip_levels() == 1) &&
            (tex.levels()[0].format() == raster::Format::R32_FLOAT ||
             tex.levels()[0].format() == raster::Format::D32_FLOAT)) {
            const raster::Surface& level0 = tex.levels()[0];
            const ComparisonFunc func = sampler.comparison_func;
            Lanes<N> out;
            if constexpr (filter_mag_linear(F) == filter_min_linear(F)) {
                out = compare_samples_clamp<filter_mag_linear(F), N>(level0, uv, compare_value, func);
            } else {
                out = magnify ? compare_samples_clamp<filter_mag_linear(F), N>(level0, uv, compare_value, func)
                              : compare_samples_clamp<filter_min_linear(F), N>(level0, uv, compare_value, func);
            }
            return select(LaneMask<N>::from_bits(active.bits() & live_lanes), out, Lanes<N>(0.0f));
        }
    }
    Lanes<N> out;
    sample_cmp_level_zero_out_of_line<N>(tex, sampler, uv, compare_value, active, out);
    return out;
}

template <class Derived>
inline glm::vec4 TextureMethods<Derived>::SampleGrad(const SamplerState& sampler, glm::vec2 uv, glm::vec2 ddx_uv,
                                                     glm::vec2 ddy_uv) const noexcept {
    const TextureView tex = self();
    if (!tex.bound()) return glm::vec4(0.0f);
    if (lod_irrelevant(tex, sampler)) return sample_lod(tex, sampler, uv, 0.0f);
    const float lod = lod_from_gradients(ddx_uv, ddy_uv, tex.width(), tex.height());
    return sample_lod(tex, sampler, uv, bias_and_clamp_lod(lod, sampler));
}

template <class Derived>
inline float TextureMethods<Derived>::SampleCmp(const SamplerState& sampler, glm::vec2 uv, float compare_value,
                                                glm::vec2 ddx_uv, glm::vec2 ddy_uv) const noexcept {
    const TextureView tex = self();
    if (!tex.bound()) return 0.0f;
    const float lod = lod_from_gradients(ddx_uv, ddy_uv, tex.width(), tex.height());
    return sample_cmp_lod(tex, sampler, uv, compare_value, bias_and_clamp_lod(lod, sampler));
}

template <class Derived>
inline float TextureMethods<Derived>::SampleCmpLevelZero(const SamplerState& sampler, glm::vec2 uv,
                                                         float compare_value) const noexcept {
    return sample_cmp_lod(self(), sampler, uv, compare_value, bias_and_clamp_lod(0.0f, sampler));
}

template <class Derived>
inline float TextureMethods<Derived>::CalculateLevelOfDetail(const SamplerState& sampler, glm::vec2 ddx_uv,
                                                             glm::vec2 ddy_uv) const noexcept {
    const TextureView tex = self();
    if (!tex.bound()) return 0.0f;
    const float lod =
        bias_and_clamp_lod(lod_from_gradients(ddx_uv, ddy_uv, tex.width(), tex.height()), sampler);
    return d3d_max(0.0f, d3d_min(float(tex.mip_levels() - 1), lod));
}

template <class Derived>
inline float TextureMethods<Derived>::CalculateLevelOfDetailUnclamped(glm::vec2 ddx_uv,
                                                                      glm::vec2 ddy_uv) const noexcept {
    const TextureView tex = self();
    if (!tex.bound()) return 0.0f;
    return lod_from_gradients(ddx_uv, ddy_uv, tex.width(), tex.height());
}

}  // namespace detail

// Free-function forms, texture first, as in `Sample(tex, sampler, uv, ddx_uv, ddy_uv)`.
// `tex` may be a TextureView, a Texture2D or a raster::Surface (not a temporary).

/// HLSL tex.Load(int3(x, y, mip)): the texel unfiltered; out of range gives 0 in the format's
/// channels and the defaults (0, 0, 0, 1) in the others, as D3D11's ld does.
inline glm::vec4 Load(const TextureView& tex, glm::ivec3 location) noexcept { return tex.Load(location); }

/// HLSL tex.Sample(sampler, uv), the quad's derivatives of uv passed explicitly.
inline glm::vec4 Sample(const TextureView& tex, const SamplerState& sampler, glm::vec2 uv, glm::vec2 ddx_uv,
                        glm::vec2 ddy_uv) noexcept {
    return tex.Sample(sampler, uv, ddx_uv, ddy_uv);
}

/// HLSL tex.SampleLevel(sampler, uv, lod): the LOD given (MipLODBias and MinLOD/MaxLOD still
/// apply).
inline glm::vec4 SampleLevel(const TextureView& tex, const SamplerState& sampler, glm::vec2 uv, float lod) noexcept {
    return tex.SampleLevel(sampler, uv, lod);
}

/// HLSL tex.SampleGrad(sampler, uv, ddx, ddy): derivatives the shader computed.
inline glm::vec4 SampleGrad(const TextureView& tex, const SamplerState& sampler, glm::vec2 uv, glm::vec2 ddx_uv,
                            glm::vec2 ddy_uv) noexcept {
    return tex.SampleGrad(sampler, uv, ddx_uv, ddy_uv);
}

/// HLSL tex.SampleCmp(sampler, uv, compare_value): 1 where `compare_value func texel` passes,
/// 0 where it fails, filtered (PCF with a linear comparison filter); derivatives explicit.
inline float SampleCmp(const TextureView& tex, const SamplerState& sampler, glm::vec2 uv, float compare_value,
                       glm::vec2 ddx_uv, glm::vec2 ddy_uv) noexcept {
    return tex.SampleCmp(sampler, uv, compare_value, ddx_uv, ddy_uv);
}

/// HLSL tex.SampleCmpLevelZero(sampler, uv, compare_value): SampleCmp at LOD 0 (bias and
/// clamps still apply).
inline float SampleCmpLevelZero(const TextureView& tex, const SamplerState& sampler, glm::vec2 uv,
                                float compare_value) noexcept {
    return tex.SampleCmpLevelZero(sampler, uv, compare_value);
}

}  // namespace tessera::pipeline
