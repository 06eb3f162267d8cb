// The shadow-map test of light 0, shared by the ShadowShader and the terrain's pixel shader.
//
// The seed's ShadowShader steps: "Find the projected coordinates of the shadow map. Samples the
// depth value from the depth map. Finds the depth of the light. Take the bias away from the
// depth of the light. If the depth value of the light is within the depth value sampled from
// the texture (and so the geometry is in light) ... If the geometry is outside the shadow's
// range, it assumes it is in light." Here the sampling and the comparison are one comparison
// sample (SampleCmpLevelZero, LESS: lit where depth - bias < stored depth); with a point
// comparison filter that is one texel's compare, with a linear one the bilinear-weighted 2 x 2
// percentage-closer filter of D3D11 (spec 7.18.15).
#pragma once

#include <string_view>
#include <type_traits>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "pipeline/sampler.hpp"
#include "pipeline/texture.hpp"
#include "raster/surface.hpp"
#include "shaders_cpp/shader_common.hpp"

namespace tessera::shaders {

/// The seed's "Light view and projection matrices": light 0's camera for the shadow map.
struct LightMatrixBuffer {
    glm::mat4 light_view{1.0f};        ///< world to light 0's view space (scene::light_view)
    glm::mat4 light_projection{1.0f};  ///< light 0's view to clip space (scene::light_projection)
};

/// Light-clip position of a world-space point: light_projection * light_view * (p, 1).
template <class V>
V to_light_clip(const LightMatrixBuffer& m, const V& world) {
    return m.light_projection * (m.light_view * world);
}

/// A point comparison sampler (one compare per lookup) with LESS: lit where reference < stored.
inline pipeline::SamplerState shadow_point_sampler() {
    pipeline::SamplerState s;
    s.filter = pipeline::Filter::ComparisonPoint;
    s.address_u = s.address_v = pipeline::TextureAddressMode::Clamp;
    s.comparison_func = pipeline::ComparisonFunc::Less;
    return s;
}
/// The 2 x 2 percentage-closer filter: bilinear-weighted compares of the four nearest texels.
inline pipeline::SamplerState shadow_pcf_sampler() {
    pipeline::SamplerState s = shadow_point_sampler();
    s.filter = pipeline::Filter::ComparisonLinear;
    return s;
}

/// Light 0's shadow map and how it is read.
struct ShadowMap {
    pipeline::TextureView depth;  ///< D32_FLOAT (or R32_FLOAT) depth of light 0; nothing bound: no shadows
    pipeline::SamplerState sampler = shadow_point_sampler();  ///< or shadow_pcf_sampler()
    float bias = 0.005f;          ///< "Sets up the bias of the shadow map": taken from the compared depth

    /// A light-clip position in the map: texture coordinates, the biased depth, and whether
    /// it is inside the map.
    template <class F>
    struct Projected {
        pipeline::Vec2<F> st;     ///< texture coordinates, v down
        F light_depth;            ///< ndc.z - bias
        pipeline::Mask<F> inside; ///< st and ndc.z in [0, 1] (false for NaN)
    };
    /// "Find the projected coordinates of the shadow map": NDC to texture space, v down. "If
    /// the geometry is outside the shadow's range, it assumes it is in light": outside (also
    /// NaN) is `inside` false. "Finds the depth of the light. Take the bias away from the depth
    /// of the light."
    template <class V, class F = std::decay_t<decltype(V::w)>>
    Projected<F> project(const V& light_clip) const {
        const pipeline::Vec3<F> ndc = pipeline::xyz(light_clip) / light_clip.w;
        const pipeline::Vec2<F> st(ndc.x * 0.5f + 0.5f, -ndc.y * 0.5f + 0.5f);
        const pipeline::Mask<F> inside = (st.x >= 0.0f) & (st.x <= 1.0f) & (st.y >= 0.0f) & (st.y <= 1.0f) &
                                         (ndc.z >= 0.0f) & (ndc.z <= 1.0f);
        return Projected<F>{st, ndc.z - bias, inside};
    }

    /// How much of light 0 reaches a point, from its light-clip position: 1 lit, 0 in shadow,
    /// between with PCF. Outside the map (texture coordinates outside [0, 1] or depth outside
    /// [0, 1]) counts as lit, and so does everything when no map is bound.
    float lit(const glm::vec4& light_clip) const {
        if (!depth.bound()) return 1.0f;
        const Projected<float> p = project(light_clip);
        if (!p.inside) return 1.0f;
        // "If the depth value of the light is within the depth value sampled from the texture".
        return depth.SampleCmpLevelZero(sampler, p.st, p.light_depth);
    }
    /// lit() for N lanes: each lane as lit(), the map sampled only for the lanes inside it.
    template <int N>
    pipeline::Lanes<N> lit(const pipeline::LaneVec<4, pipeline::Lanes<N>>& light_clip) const {
        using F = pipeline::Lanes<N>;
        if (!depth.bound()) return F(1.0f);
        const Projected<F> p = project(light_clip);
        if (!any(p.inside)) return F(1.0f);
        return select(p.inside, compare(p.st, p.light_depth, p.inside), F(1.0f));
    }

    /// The map's comparisons for N lanes (SampleCmpLevelZero of the lanes of `active`), by the
    /// compile-time kernel of the sampler's state where it is one of the two above (chosen once
    /// per call of N lanes, as llvmpipe picks a variant per sampler state), else the run-time one.
    template <int N>
    pipeline::Lanes<N> compare(const pipeline::LaneVec<2, pipeline::Lanes<N>>& st, pipeline::Lanes<N> reference,
                               pipeline::LaneMask<N> active) const {
        using pipeline::Filter;
        constexpr pipeline::TextureAddressMode clamp = pipeline::TextureAddressMode::Clamp;
        if (sampler.address_u == clamp && sampler.address_v == clamp) {
            if (sampler.filter == Filter::ComparisonPoint) {
                using Point = pipeline::FixedSampler<Filter::ComparisonPoint, clamp>;
                return depth.SampleCmpLevelZero(Point::from(sampler), st, reference, active);
            }
            if (sampler.filter == Filter::ComparisonLinear) {
                using Linear = pipeline::FixedSampler<Filter::ComparisonLinear, clamp>;
                return depth.SampleCmpLevelZero(Linear::from(sampler), st, reference, active);
            }
        }
        pipeline::Lanes<N> out;
        pipeline::detail::sample_cmp_level_zero_out_of_line<N>(depth, sampler, st, reference, active, out);
        return out;
    }

    /// Throws std::invalid_argument naming the shader and the bad value: a sampler that is
    /// not a valid comparison sampler, a non-finite bias, a bound map that is not one-channel
    /// float depth.
    void validate(std::string_view shader) const {
        try {
            pipeline::validate_comparison(sampler);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string(shader) + ": the shadow-map sampler: " + e.what());
        }
        detail::require_finite(shader, "the shadow bias", bias);
        if (depth.bound()) {
            const raster::Format f = depth.level(0).format();
            if (f != raster::Format::D32_FLOAT && f != raster::Format::R32_FLOAT) {
                throw std::invalid_argument(std::string(shader) + ": the shadow map's format is " +
                                            std::string(raster::format_name(f)) + ", must be D32_FLOAT or R32_FLOAT");
            }
        }
    }
};

}  // namespace tessera::shaders
