// The seed's LightShader: "used to apply lighting calculations on objects ... this shader takes
// in more than one light for the calculation." The sphere, under light 0 (directional) and
// light 1 (point, with range and attenuation), plus the specular term the seed's author planned
// but could not make work ("it lit the entire sphere red, despite being set to white").
//
// Stages: vertex, pixel.
//
// The specular term is Blinn-Phong, pow(saturate(N . H), 32) with H = normalize(L + V), of a
// white specular colour of its own, added after the texture multiply: it is never multiplied
// by a light's diffuse colour or the texture, so a white light's highlight is white.
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string_view>

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/hlsl.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "shaders_cpp/shader_common.hpp"

namespace tessera::shaders {

/// The seed's LightShader: the sphere under both lights, with a Blinn-Phong specular term. Set
/// the constants, call validate(), then draw.
struct LightShader {
    static constexpr const char* name = "LightShader";  ///< for error messages (pipeline::shader_name)
    static constexpr int light_count = 2;  ///< "Loops for two lights": 0 directional, 1 point

    /// The pixel shader's "Passed in": 2 ambient colours, 2 diffuse colours, 2 light positions,
    /// 2 light directions; and what its steps use: each light's range and attenuation, and the
    /// specular colour and power. A light whose direction is (0, 0, 0) is a point light at its
    /// position, lit within `range` with attenuation 1 / (a.x + a.y d + a.z d^2); a directional
    /// light has neither range nor attenuation.
    struct LightBuffer {
        /// Per light; their sum is the ambient term.
        std::array<glm::vec3, light_count> ambient_colour{glm::vec3(0.0f), glm::vec3(0.0f)};
        /// Per light, times its intensity and attenuation.
        std::array<glm::vec3, light_count> diffuse_colour{glm::vec3(0.0f), glm::vec3(0.0f)};
        /// Per light, in world space: where a point light is.
        std::array<glm::vec3, light_count> light_position{glm::vec3(0.0f), glm::vec3(0.0f)};
        /// Per light, the way it travels; (0, 0, 0) makes it a point light.
        std::array<glm::vec3, light_count> light_direction{glm::vec3(0.0f, -1.0f, 0.0f), glm::vec3(0.0f, -1.0f, 0.0f)};
        /// Per point light: no light beyond this distance (infinite by default).
        std::array<float, light_count> range{std::numeric_limits<float>::infinity(),
                                             std::numeric_limits<float>::infinity()};
        /// Per point light: the constant, linear and quadratic terms (no attenuation by default).
        std::array<glm::vec3, light_count> attenuation{glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(1.0f, 0.0f, 0.0f)};
        glm::vec3 specular_colour{1.0f};  ///< docs/scene.md: white
        float specular_power = 32.0f;     ///< the Blinn-Phong exponent (docs/scene.md: 32)
    };

    /// The vertex stage's output and the pixel stage's input (the seed's PixelInputType).
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;        ///< SV_Position
        pipeline::Vec2<F> tex;             ///< TEXCOORD0
        pipeline::Vec3<F> normal;          ///< world space
        pipeline::Vec3<F> world_position;  ///< for the point light's direction and distance
        pipeline::Vec3<F> view_direction;  ///< camera - world position, not normalised
    };
    using PixelIn = PixelInT<float>;  ///< one lane
    TESSERA_MEMBERS(PixelIn, position, tex, normal, world_position, view_direction)  // the names, for pixel history

    MatrixBuffer matrices;  ///< "Passed in: World, view and projection matrices"
    CameraBuffer camera;    ///< "Camera position"
    LightBuffer lights;     ///< the pixel shader's light buffer
    pipeline::TextureView texture;  ///< docs/scene.md: plain white (bind a white texture)
    /// The texture's: trilinear, wrap (fixed at compile time).
    TrilinearSampler<pipeline::TextureAddressMode::Wrap> sampler;

    /// The vertex shader: clip and world positions, the world normal and the view direction.
    template <MeshVertexLanes V>
    PixelInT<VertexLane<V>> vertex(const V& in) const {
        using F = VertexLane<V>;
        PixelInT<F> out;
        // "Sets the output position to the input position multiplied by the world, view and
        // projection matrices."
        const pipeline::Vec4<F> world = matrices.world * point4(pipeline::Vec3<F>(in.position));
        out.position = matrices.projection * (matrices.view * world);
        out.tex = pipeline::Vec2<F>(in.tex);
        // "Multiplies the normal by the world matrix" (normalised, as the TextureShader does).
        out.normal = world_normal(matrices, pipeline::Vec3<F>(in.normal));
        // "Sets the position of the vertex in world space to the input position multiplied by
        // the world matrix."
        out.world_position = pipeline::Vec3<F>(world.x, world.y, world.z);
        // "Find the view direction as the camera position minus the world space position."
        out.view_direction = camera.camera_position - out.world_position;
        return out;
    }

    /// What one light adds at a point: diffuse (before the texture) and specular, over the lane
    /// type F.
    template <class F>
    struct Contribution {
        pipeline::Vec3<F> diffuse{0.0f};   ///< diffuse colour * intensity * attenuation, times the texture later
        pipeline::Vec3<F> specular{0.0f};  ///< specular colour * pow(N . H, power) * attenuation, added after it
    };

    /// The loop body of the pixel shader for light i at world position p with unit normal n
    /// and unit view vector v. A lane the light does not reach gets nothing.
    template <class F>
    Contribution<F> light_contribution(int i, const pipeline::Vec3<F>& p, const pipeline::Vec3<F>& n,
                                       const pipeline::Vec3<F>& v) const {
        using namespace pipeline::hlsl;
        using Vec3 = pipeline::Vec3<F>;
        const std::size_t l = std::size_t(i);
        // "Finds if the light is point or directional and finds the direction as either the
        // pixel position in world space minus the light's position or the light's direction."
        const bool point = lights.light_direction[l] == glm::vec3(0.0f);
        const Vec3 direction = point ? Vec3(p - lights.light_position[l]) : Vec3(lights.light_direction[l]);
        // "Takes the distance of the light direction."
        const F distance = length(direction);
        // "Takes that direction and checks in against the range the light will cover."
        pipeline::Mask<F> reached = distance > 0.0f;
        if (point) reached = reached & (distance <= lights.range[l]);
        if (!any(reached)) return {};
        const Vec3 to_light = -direction / distance;
        // "Sets the colour to the light colour multiplied by the light intensity."
        const F intensity = saturate(dot(n, to_light));
        reached = reached & (intensity > 0.0f);
        if (!any(reached)) return {};
        // "Finds the attenuation value and multiplies the light value by it."
        const F attenuation = point ? point_light_attenuation(lights.attenuation[l], distance) : F(1.0f);
        Contribution<F> c;
        c.diffuse = select(reached, Vec3(lights.diffuse_colour[l] * (intensity * attenuation)), Vec3(0.0f));
        // Blinn-Phong specular, of the specular colour, attenuated like the diffuse term.
        const Vec3 half_way = to_light + v;
        const F h2 = dot(half_way, half_way);
        const pipeline::Mask<F> highlight = reached & (h2 > 0.0f);
        if (any(highlight)) {
            const F n_dot_h = saturate(dot(n, half_way * rsqrt(h2)));
            c.specular = select(highlight, Vec3(lights.specular_colour * (pow(n_dot_h, lights.specular_power) * attenuation)),
                                Vec3(0.0f));
        }
        return c;
    }

    /// The pixel shader: ambient plus both lights' diffuse, times the texture (sampled with the
    /// quad's derivatives of tex), plus the specular; alpha is the texture's.
    template <class F>
    pipeline::Vec4<F> pixel(const PixelInT<F>& in, const pipeline::PixelContext<PixelInT<F>>& quad) const {
        using namespace pipeline::hlsl;
        using Vec3 = pipeline::Vec3<F>;
        // "Samples the texture to find the texture colour."
        const pipeline::Vec4<F> texture_colour =
            texture.Sample(sampler, in.tex, quad.ddx(&PixelInT<F>::tex), quad.ddy(&PixelInT<F>::tex));
        const Vec3 n = unit_or_zero(in.normal);
        const Vec3 v = unit_or_zero(in.view_direction);
        // "Initialises to the ambient colour" (of both lights).
        Vec3 colour(lights.ambient_colour[0] + lights.ambient_colour[1]);
        Vec3 specular(0.0f);
        // "Loops for two lights ... Adds the colour values from both lights to the output value."
        for (int i = 0; i < light_count; ++i) {
            const Contribution<F> c = light_contribution<F>(i, in.world_position, n, v);
            colour += c.diffuse;
            specular += c.specular;
        }
        // "Multiplies the output colour by the texture colour", then adds the specular.
        const Vec3 lit = saturate(saturate(colour) * xyz(texture_colour) + specular);
        return pipeline::Vec4<F>(lit.x, lit.y, lit.z, texture_colour.w);
    }

    /// Throws std::invalid_argument naming the bad value: non-finite matrices, camera or light
    /// values, a negative or NaN range, a point light's attenuation that is not positive at
    /// distance 0 or has a negative term, a negative specular power, an invalid sampler.
    void validate() const {
        detail::require_finite(name, matrices);
        detail::require_finite(name, "the camera position", camera.camera_position);
        for (std::size_t l = 0; l < std::size_t(light_count); ++l) {
            detail::require_finite(name, "an ambient colour", lights.ambient_colour[l]);
            detail::require_finite(name, "a diffuse colour", lights.diffuse_colour[l]);
            detail::require_finite(name, "a light position", lights.light_position[l]);
            detail::require_finite(name, "a light direction", lights.light_direction[l]);
            detail::require_point_light(name, lights.range[l], lights.attenuation[l]);
        }
        detail::require_finite(name, "the specular colour", lights.specular_colour);
        detail::require(lights.specular_power >= 0.0f && detail::finite(lights.specular_power), name,
                        "the specular power", lights.specular_power, "must be finite and >= 0");
        detail::require_sampler(name, "the sampler", sampler);
    }

};

}  // namespace tessera::shaders
