// The seed's ShadowShader: "creates a shadow map and then checks what can and cannot be seen
// from the light that will be generating the shadows. Anything that is not seen but is still
// inside the shadow volume will be rendered in darkness." The cube, receiving light 0's shadows.
//
// Stages: vertex, pixel. The shadow-map test is ShadowMap (shadow_map.hpp), shared with the
// terrain. What the seed could not make work, working here: the shadow map is light 0's depth
// rendered by the DepthShader / DepthBlurShader with light 0's matrices; a point behind an
// occluder gets the ambient colour only; a depth bias of 0.005 keeps a lit surface from
// shadowing itself; a 2 x 2 percentage-closer filter is an option (shadow_pcf_sampler()).
#pragma once

#include <string_view>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/hlsl.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "shaders_cpp/shader_common.hpp"
#include "shaders_cpp/shadow_map.hpp"

namespace tessera::shaders {

/// The seed's ShadowShader: the cube, lit by light 0 where light 0's shadow map sees it and by
/// the ambient colour only where it does not. TextureSampler: the texture's sampler, fixed at
/// compile time by default (ShadowShader); pipeline::SamplerState makes it run-time state.
template <class TextureSampler = TrilinearSampler<pipeline::TextureAddressMode::Wrap>>
struct ShadowShaderWith {
    static constexpr const char* name = "ShadowShader";  ///< for error messages (pipeline::shader_name)

    /// The vertex shader's "Light position".
    struct LightPositionBuffer {
        glm::vec3 light_position{0.0f};  ///< world space: the light vector when the direction is (0, 0, 0)
    };
    /// The pixel shader's "Light ambient colour, Light diffuse colour", and the light's
    /// direction: light 0 is directional, so the light vector is -light_direction; a direction
    /// of (0, 0, 0) uses the seed's per-vertex "light position minus vertex position" instead.
    struct LightBuffer {
        glm::vec3 ambient_colour{0.0f};                ///< added everywhere, also in shadow
        glm::vec3 diffuse_colour{1.0f};                ///< times the intensity where lit
        glm::vec3 light_direction{0.0f, -1.0f, 0.0f};  ///< the way the light travels
    };

    /// The vertex stage's output and the pixel stage's input, over the lane type F.
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;             ///< SV_Position
        pipeline::Vec2<F> tex;                  ///< TEXCOORD0
        pipeline::Vec3<F> normal;               ///< world space
        pipeline::Vec4<F> light_view_position;  ///< light 0's clip space
        pipeline::Vec3<F> light_pos;            ///< light position - world position
    };
    using PixelIn = PixelInT<float>;  ///< one lane
    TESSERA_MEMBERS(PixelIn, position, tex, normal, light_view_position, light_pos)  // the names, for pixel history

    MatrixBuffer matrices;             ///< "World, view and projection matrices"
    LightMatrixBuffer light_matrices;  ///< "Light view and projection matrices"
    LightPositionBuffer light_position;  ///< the vertex shader's light buffer
    LightBuffer light;                 ///< the pixel shader's light buffer
    ShadowMap shadow;                  ///< light 0's map, sampler and bias; nothing bound: all lit
    pipeline::TextureView texture;  ///< docs/scene.md: plain white (bind a white texture)
    /// The texture's: trilinear, wrap.
    TextureSampler sampler{};

    /// The vertex shader: clip position, light 0's clip position, world normal, light vector.
    template <MeshVertexLanes V>
    PixelInT<VertexLane<V>> vertex(const V& in) const {
        using F = VertexLane<V>;
        PixelInT<F> out;
        const pipeline::Vec4<F> world = matrices.world * point4(pipeline::Vec3<F>(in.position));
        // "Sets the output position to the input position multiplied by the world, view and
        // projection matrices."
        out.position = matrices.projection * (matrices.view * world);
        // "Sets the light view position to the input position multiplied by the world, (light)
        // view and projection matrices."
        out.light_view_position = to_light_clip(light_matrices, world);
        out.tex = pipeline::Vec2<F>(in.tex);
        // "Multiplies the normal by the world matrix" (normalised).
        out.normal = world_normal(matrices, pipeline::Vec3<F>(in.normal));
        // "Sets the position of the vertex in world space ... Sets the light's position to the
        // passed in light position minus the vertex position in world space."
        out.light_pos = pipeline::Vec3<F>(light_position.light_position) - pipeline::Vec3<F>(world.x, world.y, world.z);
        return out;
    }

    /// The pixel shader: ambient, plus light 0's diffuse as far as the shadow map lets it through,
    /// saturated, times the texture; alpha is the texture's.
    template <class F>
    pipeline::Vec4<F> pixel(const PixelInT<F>& in, const pipeline::PixelContext<PixelInT<F>>& quad) const {
        using namespace pipeline::hlsl;
        using Vec3 = pipeline::Vec3<F>;
        // "Sets up the bias of the shadow map" (shadow.bias). "Sets the colour to the ambient
        // colour of the light."
        Vec3 colour(light.ambient_colour);
        // "Find the projected coordinates ... Samples the depth value ... Take the bias away
        // ... If the depth value of the light is within the depth value sampled from the
        // texture (and so the geometry is in light)", and "if the geometry is outside the
        // shadow's range, it assumes it is in light": ShadowMap::lit.
        const F lit = shadow.lit(in.light_view_position);
        const pipeline::Mask<F> in_light = lit > 0.0f;
        if (any(in_light)) {
            // "Find the light intensity."
            const Vec3 to_light =
                light.light_direction == glm::vec3(0.0f) ? unit_or_zero(in.light_pos) : Vec3(-light.light_direction);
            const F intensity = saturate(dot(unit_or_zero(in.normal), to_light));
            // "Check if it is greater than zero. Add the light's colour multiplied by the light
            // intensity to the output colour."
            const Vec3 added = select(intensity > 0.0f, Vec3(colour + light.diffuse_colour * (intensity * lit)), colour);
            // "Saturates the output colour."
            colour = select(in_light, saturate(added), colour);
        }
        // "Samples the texture colour from the texture and multiplies it by the output colour."
        const pipeline::Vec4<F> texture_colour =
            texture.Sample(sampler, in.tex, quad.ddx(&PixelInT<F>::tex), quad.ddy(&PixelInT<F>::tex));
        const Vec3 shaded = colour * xyz(texture_colour);
        return pipeline::Vec4<F>(shaded.x, shaded.y, shaded.z, texture_colour.w);
    }

    /// Throws std::invalid_argument naming the bad value: non-finite matrices or light values,
    /// an invalid sampler, a bad shadow map (ShadowMap::validate).
    void validate() const {
        detail::require_finite(name, matrices);
        detail::require_finite(name, "the light view matrix", light_matrices.light_view);
        detail::require_finite(name, "the light projection matrix", light_matrices.light_projection);
        detail::require_finite(name, "the light position", light_position.light_position);
        detail::require_finite(name, "the ambient colour", light.ambient_colour);
        detail::require_finite(name, "the diffuse colour", light.diffuse_colour);
        detail::require_finite(name, "the light direction", light.light_direction);
        detail::require_sampler(name, "the sampler", sampler);
        shadow.validate(name);
    }

};

/// The scene's cube: its texture's sampler trilinear, wrap, fixed at compile time.
using ShadowShader = ShadowShaderWith<>;

}  // namespace tessera::shaders
