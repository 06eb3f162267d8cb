// Sampler state in D3D11's terms (D3D11_SAMPLER_DESC, D3D11.3 functional spec 7.18.3).
//
// A SamplerState is a plain struct, set on a shader's constants before a draw and read-only
// during it. Its defaults are D3D11's default sampler: MIN_MAG_MIP_LINEAR, CLAMP, bias 0,
// comparison NEVER, border (1, 1, 1, 1), LOD range [-FLT_MAX, FLT_MAX].
// The sampling itself (Sample, SampleLevel, SampleGrad, SampleCmp, ...) is in texture.hpp.
#pragma once

#include <cfloat>
#include <cstdint>

#include <glm/vec4.hpp>

#include "raster/comparison.hpp"

namespace tessera::pipeline {

/// D3D11_FILTER, with D3D11's bit encoding: bit 0 mip linear, bit 2 mag linear, bit 4 min linear,
/// bit 7 comparison. Anisotropic and min/max reduction filters are not provided.
enum class Filter : std::uint8_t {
    MinMagMipPoint = 0x00,
    MinMagPointMipLinear = 0x01,
    MinPointMagLinearMipPoint = 0x04,
    MinPointMagMipLinear = 0x05,
    MinLinearMagMipPoint = 0x10,
    MinLinearMagPointMipLinear = 0x11,
    MinMagLinearMipPoint = 0x14,
    MinMagMipLinear = 0x15,
    ComparisonMinMagMipPoint = 0x80,
    ComparisonMinMagPointMipLinear = 0x81,
    ComparisonMinPointMagLinearMipPoint = 0x84,
    ComparisonMinPointMagMipLinear = 0x85,
    ComparisonMinLinearMagMipPoint = 0x90,
    ComparisonMinLinearMagPointMipLinear = 0x91,
    ComparisonMinMagLinearMipPoint = 0x94,
    ComparisonMinMagMipLinear = 0x95,

    // Short names for the common ones.
    Point = MinMagMipPoint,                          ///< nearest texel, nearest mip
    Linear = MinMagLinearMipPoint,                   ///< bilinear, nearest mip
    Trilinear = MinMagMipLinear,                     ///< bilinear, blend of two mips
    ComparisonPoint = ComparisonMinMagMipPoint,      ///< one compare (shadow map, no PCF)
    ComparisonLinear = ComparisonMinMagLinearMipPoint,  ///< bilinear-weighted 2 x 2 compares (PCF)
    ComparisonTrilinear = ComparisonMinMagMipLinear,  ///< PCF blended across two mips
};

/// True when the filter blends two mip levels (bit 0).
constexpr bool filter_mip_linear(Filter f) { return (unsigned(f) & 0x01u) != 0; }
/// True when magnification is bilinear (bit 2).
constexpr bool filter_mag_linear(Filter f) { return (unsigned(f) & 0x04u) != 0; }
/// True when minification is bilinear (bit 4).
constexpr bool filter_min_linear(Filter f) { return (unsigned(f) & 0x10u) != 0; }
/// True for the Comparison* filters (bit 7), those of SampleCmp.
constexpr bool filter_is_comparison(Filter f) { return (unsigned(f) & 0x80u) != 0; }

/// D3D11_TEXTURE_ADDRESS_MODE, with D3D11's values.
enum class TextureAddressMode : std::uint8_t {
    Wrap = 1,
    Mirror = 2,
    Clamp = 3,
    Border = 4,
    MirrorOnce = 5,
};

/// D3D11_COMPARISON_FUNC, shared with the depth test. For comparison sampling the test is
/// `reference {func} texel.x` (raster::compare(func, reference, texel)), e.g. LessEqual passes
/// (gives 1) where reference <= texel; with NaN every comparison fails except NotEqual.
using ComparisonFunc = raster::Comparison;

/// D3D11_SAMPLER_DESC without AddressW and MaxAnisotropy (Texture2D only, no anisotropy).
/// A comparison sampler (HLSL SamplerComparisonState) is one whose filter is a Comparison*
/// filter; SampleCmp* use `comparison_func`, the other Sample* functions ignore it.
struct SamplerState {
    Filter filter = Filter::MinMagMipLinear;  ///< minification, magnification and mip filters
    TextureAddressMode address_u = TextureAddressMode::Clamp;  ///< addressing of u outside [0, 1]
    TextureAddressMode address_v = TextureAddressMode::Clamp;  ///< addressing of v outside [0, 1]
    float mip_lod_bias = 0.0f;  ///< added to the LOD; valid range [-16, 15.99]
    ComparisonFunc comparison_func = ComparisonFunc::Never;  ///< the SampleCmp test (ComparisonFunc)
    glm::vec4 border_color{1.0f, 1.0f, 1.0f, 1.0f};  ///< RGBA; only the format's channels are used
    float min_lod = -FLT_MAX;  ///< LOD clamp; if min_lod > max_lod, min_lod wins (spec 7.18.11)
    float max_lod = FLT_MAX;   ///< LOD clamp, the upper end

    /// True for a comparison sampler (SamplerComparisonState).
    constexpr bool is_comparison() const { return filter_is_comparison(filter); }
};

/// A sampler whose filter and address modes are fixed at compile time: a shader's own sampler
/// (HLSL's sampler declared with its state), as the blurs' point / clamp and the terrain's
/// trilinear / wrap. The N-lane sampling functions take their kernel from its type, with no
/// run-time test of filter or address mode; the rest of D3D11_SAMPLER_DESC (bias, LOD clamps,
/// comparison function, border) is data, as in SamplerState. It converts to the SamplerState it
/// stands for, which the one-lane calls and validate() take: the same bits either way.
template <Filter F, TextureAddressMode U, TextureAddressMode V = U>
struct FixedSampler {
    static constexpr Filter filter = F;                ///< the template argument
    static constexpr TextureAddressMode address_u = U;  ///< the template argument
    static constexpr TextureAddressMode address_v = V;  ///< the template argument
    float mip_lod_bias = 0.0f;  ///< as SamplerState::mip_lod_bias
    ComparisonFunc comparison_func = ComparisonFunc::Never;  ///< as SamplerState::comparison_func
    glm::vec4 border_color{1.0f, 1.0f, 1.0f, 1.0f};  ///< as SamplerState::border_color
    float min_lod = -FLT_MAX;  ///< as SamplerState::min_lod
    float max_lod = FLT_MAX;   ///< as SamplerState::max_lod

    /// The same state with the filter and address modes as data.
    constexpr SamplerState state() const {
        return SamplerState{F, U, V, mip_lod_bias, comparison_func, border_color, min_lod, max_lod};
    }
    /// state(): a FixedSampler goes wherever a SamplerState does.
    constexpr operator SamplerState() const { return state(); }
    /// True for a comparison sampler (SamplerComparisonState).
    static constexpr bool is_comparison() { return filter_is_comparison(F); }
    /// `s` with its filter and address modes taken as this type's (the caller has checked them).
    static constexpr FixedSampler from(const SamplerState& s) {
        return FixedSampler{s.mip_lod_bias, s.comparison_func, s.border_color, s.min_lod, s.max_lod};
    }
};

/// Throws std::invalid_argument naming the bad member and value: an enum value outside its
/// enumeration, a NaN MinLOD or MaxLOD, a MipLODBias outside [-16, 15.99]. The sampling
/// functions do not validate (they run per pixel); call this before a draw starts.
void validate(const SamplerState& sampler);

/// validate(), and also requires a Comparison* filter (HLSL SamplerComparisonState).
void validate_comparison(const SamplerState& sampler);

}  // namespace tessera::pipeline
