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
    struct PixelIn {
        glm::vec4 position;        ///< SV_Position
        glm::vec2 tex;             ///< TEXCOORD0
        glm::vec3 normal;          ///< world space
        glm::vec3 world_position;  ///< for the point light's direction and distance
        glm::vec3 view_direction;  ///< camera - world position, not normalised
    };
    TESSERA_MEMBERS(PixelIn, position, tex, normal, world_position, view_direction)  // the names, for pixel history

    MatrixBuffer matrices;  ///< "Passed in: World, view and projection matrices"
    CameraBuffer camera;    ///< "Camera position"
    LightBuffer lights;     ///< the pixel shader's light buffer
    pipeline::TextureView texture;  ///< docs/scene.md: plain white (bind a white texture)
    /// The texture's: trilinear, wrap.
    pipeline::SamplerState sampler = trilinear_sampler(pipeline::TextureAddressMode::Wrap);

    /// The vertex shader: clip and world positions, the world normal and the view direction.
    template <MeshVertexLike V>
    PixelIn vertex(const V& in) const {
        PixelIn out;
        // "Sets the output position to the input position multiplied by the world, view and
        // projection matrices."
        const glm::vec4 world = matrices.world * glm::vec4(in.position, 1.0f);
        out.position = matrices.projection * (matrices.view * world);
        out.tex = in.tex;
        // "Multiplies the normal by the world matrix" (normalised, as the TextureShader does).
        out.normal = world_normal(matrices, in.normal);
        // "Sets the position of the vertex in world space to the input position multiplied by
        // the world matrix."
        out.world_position = glm::vec3(world);
        // "Find the view direction as the camera position minus the world space position."
        out.view_direction = camera.camera_position - out.world_position;
        return out;
    }

    /// What one light adds at a point: diffuse (before the texture) and specular.
    struct Contribution {
        glm::vec3 diffuse{0.0f};   ///< diffuse colour * intensity * attenuation, times the texture later
        glm::vec3 specular{0.0f};  ///< specular colour * pow(N . H, power) * attenuation, added after it
    };

    /// The loop body of the pixel shader for light i at world position p with unit normal n
    /// and unit view vector v.
    Contribution light_contribution(int i, const glm::vec3& p, const glm::vec3& n, const glm::vec3& v) const {
        using namespace pipeline::hlsl;
        const std::size_t l = std::size_t(i);
        // "Finds if the light is point or directional and finds the direction as either the
        // pixel position in world space minus the light's position or the light's direction."
        const bool point = lights.light_direction[l] == glm::vec3(0.0f);
        const glm::vec3 direction = point ? p - lights.light_position[l] : lights.light_direction[l];
        // "Takes the distance of the light direction."
        const float distance = length(direction);
        // "Takes that direction and checks in against the range the light will cover."
        if (point && !(distance <= lights.range[l])) return {};
        if (!(distance > 0.0f)) return {};
        const glm::vec3 to_light = -direction / distance;
        // "Sets the colour to the light colour multiplied by the light intensity."
        const float intensity = saturate(dot(n, to_light));
        if (!(intensity > 0.0f)) return {};
        // "Finds the attenuation value and multiplies the light value by it."
        const float attenuation = point ? point_light_attenuation(lights.attenuation[l], distance) : 1.0f;
        Contribution c;
        c.diffuse = lights.diffuse_colour[l] * (intensity * attenuation);
        // Blinn-Phong specular, of the specular colour, attenuated like the diffuse term.
        const glm::vec3 half_way = to_light + v;
        const float h2 = dot(half_way, half_way);
        if (h2 > 0.0f) {
            const float n_dot_h = saturate(dot(n, half_way * rsqrt(h2)));
            c.specular = lights.specular_colour * (pow(n_dot_h, lights.specular_power) * attenuation);
        }
        return c;
    }

    /// The pixel shader: ambient plus both lights' diffuse, times the texture (sampled with the
    /// quad's derivatives of tex), plus the specular; alpha is the texture's.
    glm::vec4 pixel(const PixelIn& in, const pipeline::PixelContext<PixelIn>& quad) const {
        using namespace pipeline::hlsl;
        // "Samples the texture to find the texture colour."
        const glm::vec4 texture_colour =
            texture.Sample(sampler, in.tex, quad.ddx(&PixelIn::tex), quad.ddy(&PixelIn::tex));
        const glm::vec3 n = unit_or_zero(in.normal);
        const glm::vec3 v = unit_or_zero(in.view_direction);
        // "Initialises to the ambient colour" (of both lights).
        glm::vec3 colour = lights.ambient_colour[0] + lights.ambient_colour[1];
        glm::vec3 specular(0.0f);
        // "Loops for two lights ... Adds the colour values from both lights to the output value."
        for (int i = 0; i < light_count; ++i) {
            const Contribution c = light_contribution(i, in.world_position, n, v);
            colour += c.diffuse;
            specular += c.specular;
        }
        // "Multiplies the output colour by the texture colour", then adds the specular.
        const glm::vec3 lit = saturate(saturate(colour) * glm::vec3(texture_colour) + specular);
        return glm::vec4(lit, texture_colour.w);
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
