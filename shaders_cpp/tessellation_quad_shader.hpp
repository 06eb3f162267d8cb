// The seed's TessellationQuadShader: the heightmapped, distance-tessellated, normal-mapped
// terrain. "The heightmap is sampled and the position of every vertex on the plane is offset by
// the colour value of the heightmap multiplied by a modifier. The four edges and the centre of
// every quad making up the plane are tessellated more when the player is close to them and
// less when the player is farther away. The heightmap is textured and lit using a normal map."
//
// Stages: vertex, hull + patch constants, domain (shared with the DepthShader, in
// terrain_tessellation.hpp), geometry (face normal and tangent frame), pixel (normal-mapped
// lighting from one light, directional or point, with light 0's shadow map).
//
// What the seed's author could not make work, and how it works here:
// - The point light: the pixel stage receives the true world-space position (Position3D) from
//   the domain stage through the geometry stage, interpolated perspective-correctly, and the
//   light's range and attenuation apply (the frame can light the terrain with light 1).
// - The normal map: it holds the heightfield's whole normal in the frame of the undisplaced
//   plane (docs/scene.md), so the geometry stage hands on that frame, taken through the world
//   matrix: the mapped normal is then the surface's own, smooth across triangles and the same
//   for any tessellation factor. The seed's frame (face normal, binormal = normal x up) counts
//   the slope twice, once in the face and again in the map, and changes from triangle to
//   triangle: that was its failure. It is kept as TangentRule::Seed, to show it side by side.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/hlsl.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/stages.hpp"
#include "pipeline/texture.hpp"
#include "shaders_cpp/shader_common.hpp"
#include "shaders_cpp/shadow_map.hpp"
#include "shaders_cpp/terrain_tessellation.hpp"

namespace tessera::shaders {

/// The frame the geometry stage gives the pixel stage for the normal map.
enum class TangentRule : std::uint8_t {
    /// The undisplaced plane's frame through the world matrix (tangent +x, normal +y, binormal
    /// +z for an identity world): the frame the normal map is encoded in. The default.
    Plane,
    /// The seed's: the face normal, binormal = normalize(normal x (0, 1, 0)), tangent = normal x
    /// binormal. It shows the seed's faceted lighting.
    Seed,
};

/// An orthonormal frame on a face (or N faces: F the lane type).
template <class F>
struct TangentFrameT {
    pipeline::Vec3<F> normal;    ///< unit: the normal map's y
    pipeline::Vec3<F> tangent;   ///< unit: the normal map's x
    pipeline::Vec3<F> binormal;  ///< unit: the normal map's z
};
using TangentFrame = TangentFrameT<float>;  ///< one face

/// The unit normal of the triangle p0 p1 p2 (or N triangles), cross(p1 - p0, p2 - p1) normalised
/// ("finds the vector representing the line between the first and second vertex ... and the
/// second and third vertex ... the normal of the triangle by finding the cross product"); for a
/// zero-area triangle `fallback` normalised, and (0, 1, 0) if that is zero too.
template <pipeline::LaneVector<3> V>
V face_normal(const std::array<V, 3>& p, const V& fallback) {
    using namespace pipeline::hlsl;
    using F = pipeline::LaneOf<V>;
    constexpr float tiny = 1e-30f;
    const V face = cross(V(p[1] - p[0]), V(p[2] - p[1]));
    const F face2 = dot(face, face), fallback2 = dot(fallback, fallback);
    const pipeline::Mask<F> has_face = face2 > tiny;
    const V from_fallback = select(fallback2 > tiny, V(fallback * rsqrt(fallback2)), V(glm::vec3(0.0f, 1.0f, 0.0f)));
    return select(has_face, V(face * rsqrt(face2)), from_fallback);
}

/// TangentRule::Plane: tangent = normalize(world * +x), binormal = normalize(world * +z), normal
/// = normalize(binormal x tangent), which is world * +y for a rotation with uniform scale and
/// stays perpendicular to the plane under any scale. Exactly +x, +y, +z for an identity world.
inline TangentFrame plane_tangent_frame(const glm::mat4& world) {
    using namespace pipeline::hlsl;
    const glm::mat3 m(world);
    const glm::vec3 tangent = unit_or_zero(m * glm::vec3(1.0f, 0.0f, 0.0f));
    const glm::vec3 binormal = unit_or_zero(m * glm::vec3(0.0f, 0.0f, 1.0f));
    return {unit_or_zero(cross(binormal, tangent)), tangent, binormal};
}

/// TangentRule::Seed for the triangle p0 p1 p2 (or N triangles): the face normal (face_normal),
/// then "finds the binormal by taking the cross product of the normal and of the up vector
/// (0,1,0)" (normalised; +z where the normal is parallel to up) and "the tangent by taking the
/// cross product of the normal and of the binormal". Never NaN for finite input.
template <pipeline::LaneVector<3> V>
TangentFrameT<pipeline::LaneOf<V>> seed_tangent_frame(const std::array<V, 3>& p, const V& fallback) {
    using namespace pipeline::hlsl;
    const V normal = face_normal(p, fallback);
    const V across = cross(normal, V(glm::vec3(0.0f, 1.0f, 0.0f)));
    const auto b2 = dot(across, across);
    const V binormal = select(b2 > 1e-30f, V(across * rsqrt(b2)), V(glm::vec3(0.0f, 0.0f, 1.0f)));
    // Both are unit and orthogonal, so the tangent is unit too.
    return {normal, cross(normal, binormal), binormal};
}

/// The seed's TessellationQuadShader: the terrain, tessellated by distance, displaced by the
/// heightmap, normal-mapped and lit by one light with light 0's shadows. Its vertex, hull and
/// patch-constant stages are TerrainTessellation's.
struct TessellationQuadShader : TerrainTessellation {
    static constexpr const char* name = "TessellationQuadShader";  ///< for error messages (pipeline::shader_name)
    static constexpr int max_vertex_count = 3;  ///< [maxvertexcount(3)]: each triangle, with its face frame

    /// The pixel shader's "Passed in": light ambient colour, diffuse colour, position,
    /// direction. A direction of (0, 0, 0) makes it a point light at `light_position`, lit
    /// within `range` with attenuation 1 / (a.x + a.y d + a.z d^2) (LightShader's rule).
    struct LightBuffer {
        glm::vec3 ambient_colour{0.0f};                ///< the colour without light, also in shadow
        glm::vec3 diffuse_colour{1.0f};                ///< times the intensity and the shadow test
        glm::vec3 light_position{0.0f};                ///< world space; used when the direction is (0, 0, 0)
        glm::vec3 light_direction{0.0f, -1.0f, 0.0f};  ///< the way the light travels
        float range = std::numeric_limits<float>::infinity();  ///< a point light's reach, world units
        glm::vec3 attenuation{1.0f, 0.0f, 0.0f};       ///< a point light's constant, linear, quadratic terms
    };

    /// The domain stage's output and the geometry stage's input, over the lane type F.
    template <class F>
    struct DomainOutT {
        pipeline::Vec4<F> position;             ///< SV_Position (clip space)
        pipeline::Vec2<F> tex;                  ///< TEXCOORD0, the plane's (0, 0) .. (1, 1)
        pipeline::Vec3<F> normal;               ///< world space; the geometry stage replaces it
        pipeline::Vec3<F> position3D;           ///< world space
        pipeline::Vec4<F> light_view_position;  ///< light 0's clip space, for the shadow map
    };
    using DomainOut = DomainOutT<float>;  ///< one lane
    /// The geometry stage's output and the pixel stage's input: DomainOut with the face frame,
    /// over the lane type F.
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;             ///< SV_Position
        pipeline::Vec2<F> tex;                  ///< TEXCOORD0
        pipeline::Vec3<F> normal;               ///< the normal map's y direction (TangentFrame)
        pipeline::Vec3<F> tangent;              ///< the normal map's x direction
        pipeline::Vec3<F> binormal;             ///< the normal map's z direction
        pipeline::Vec3<F> position3D;           ///< world space, for the point light
        pipeline::Vec4<F> light_view_position;  ///< light 0's clip space, for the shadow map
    };
    using PixelIn = PixelInT<float>;  ///< one lane
    TESSERA_MEMBERS(PixelIn, position, tex, normal, tangent, binormal, position3D, light_view_position)  // the names, for pixel history

    // Constants (matrices, tessellation, heightmap: in TerrainTessellation).
    LightBuffer light;                 ///< the pixel shader's light buffer
    LightMatrixBuffer light_matrices;  ///< light 0's, for the shadow map
    ShadowMap shadow;                  ///< nothing bound: no shadows
    pipeline::TextureView normal_map;  ///< tangent-space normals, sampled at tex
    pipeline::TextureView texture;     ///< the colour texture, sampled at tex * texture_repeat
    /// The normal map's: trilinear, clamp (fixed at compile time).
    TrilinearSampler<pipeline::TextureAddressMode::Clamp> normal_sampler;
    /// The colour texture's: trilinear, wrap, as it repeats (fixed at compile time).
    TrilinearSampler<pipeline::TextureAddressMode::Wrap> texture_sampler;
    float texture_repeat = 8.0f;  ///< the colour texture repeats this many times across the plane
    TangentRule tangent_rule = TangentRule::Plane;  ///< the geometry stage's frame

    /// The domain shader (one location, or N): the shared surface point, plus light 0's
    /// clip-space position.
    template <pipeline::LaneVector<2> UV>
    DomainOutT<pipeline::LaneOf<UV>> domain(const TessellationFactors&, const UV& uv, const OutputPatch& patch) const {
        using F = pipeline::LaneOf<UV>;
        const TerrainPointT<F> p = surface_point(uv, patch);
        return {p.clip, p.tex, p.normal, p.world,
                to_light_clip(light_matrices, point4(p.world))};
    }

    /// The geometry shader (one triangle or N): each triangle unchanged, with the normal map's
    /// frame (tangent_rule).
    template <class F>
    void geometry(const std::array<DomainOutT<F>, 3>& tri, pipeline::TriangleStream<PixelInT<F>>& out) const {
        using Vec3 = pipeline::Vec3<F>;
        TangentFrameT<F> frame;
        if (tangent_rule == TangentRule::Plane) {
            const TangentFrame plane = plane_tangent_frame(matrices.world);
            frame = {Vec3(plane.normal), Vec3(plane.tangent), Vec3(plane.binormal)};
        } else {
            frame = seed_tangent_frame<Vec3>({tri[0].position3D, tri[1].position3D, tri[2].position3D},
                                             Vec3(tri[0].normal + tri[1].normal + tri[2].normal));
        }
        // "Streams the output position, texture, colour and position3D of the three vertices.
        // These are the same as the input."
        for (const DomainOutT<F>& v : tri) {
            out.Append({v.position, v.tex, frame.normal, frame.tangent, frame.binormal, v.position3D,
                        v.light_view_position});
        }
        out.RestartStrip();
    }

    /// The pixel stage's intermediate values, which pixel history and the buffer views show,
    /// over the lane type F.
    template <class F>
    struct TermsT {
        pipeline::Vec4<F> texture_colour;  ///< the repeated colour texture
        pipeline::Vec3<F> normal;          ///< the normal-mapped shading normal, unit
        pipeline::Vec3<F> to_light;        ///< unit, towards the light (0 for a point light at the pixel)
        F n_dot_l;                         ///< the intensity, saturate(dot(normal, to_light))
        F attenuation;                     ///< a point light's by distance and range, else 1
        F shadow;                          ///< light 0's shadow factor: 1 lit, 0 in shadow
    };
    using Terms = TermsT<float>;  ///< one lane
    TESSERA_MEMBERS(Terms, texture_colour, normal, to_light, n_dot_l, attenuation, shadow)  // the names, for pixel history

    /// The pixel shader: the normal-mapped normal lit by the light (shadowed by light 0's map),
    /// times the repeated colour texture; alpha is the texture's.
    template <class F>
    pipeline::Vec4<F> pixel(const PixelInT<F>& in, const pipeline::PixelContext<PixelInT<F>>& quad) const {
        using namespace pipeline::hlsl;
        using Vec3 = pipeline::Vec3<F>;
        const TermsT<F> t = terms(in, quad);
        // "Sets the colour to the ambient light value."
        Vec3 colour(light.ambient_colour);
        // "If light intensity is greater than zero, the diffuse colour multiplied by the light
        // intensity and adds it to the colour of the pixel, then clamps this between 0 and 1":
        // only as far as light 0's shadow map says the pixel is lit (docs/scene.md).
        const pipeline::Mask<F> lit_by_light = t.n_dot_l > 0.0f;
        if (any(lit_by_light)) {
            const Vec3 lit = Vec3(colour + light.diffuse_colour * (t.n_dot_l * t.shadow * t.attenuation));
            colour = select(lit_by_light, saturate(lit), colour);
        }
        // "Multiplies to colour by the texture colour."
        const Vec3 shaded = colour * xyz(t.texture_colour);
        return pipeline::Vec4<F>(shaded.x, shaded.y, shaded.z, t.texture_colour.w);
    }

    /// The pixel shader's steps up to the lighting sum: the textures, the normal, the light's
    /// direction, intensity and attenuation, and the shadow test.
    template <class F>
    TermsT<F> terms(const PixelInT<F>& in, const pipeline::PixelContext<PixelInT<F>>& quad) const {
        using namespace pipeline::hlsl;
        using Vec2 = pipeline::Vec2<F>;
        using Vec3 = pipeline::Vec3<F>;
        using Vec4 = pipeline::Vec4<F>;
        const Vec2 ddx_tex = quad.ddx(&PixelInT<F>::tex);
        const Vec2 ddy_tex = quad.ddy(&PixelInT<F>::tex);
        // "Samples the texture to find the colour of this pixel" (repeated across the plane:
        // the derivatives of tex * repeat are repeat times those of tex).
        const Vec4 texture_colour = texture.Sample(texture_sampler, in.tex * texture_repeat, ddx_tex * texture_repeat,
                                                   ddy_tex * texture_repeat);
        // "Samples the normal map to find the value the correct normal at that pixel."
        const Vec4 bump_map = normal_map.Sample(normal_sampler, in.tex, ddx_tex, ddy_tex);
        // "Multiplies the normal by two and minuses one ... between -1 and 1."
        const Vec3 bump = xyz(bump_map) * 2.0f - 1.0f;
        // "Finds the correct normal by multiplying the normal map's x value by the tangent, the
        // y value by the normal and the z value by the binormal."
        Vec3 normal = bump.x * in.tangent + bump.y * in.normal + bump.z * in.binormal;
        const F n2 = dot(normal, normal);
        normal = select(n2 > 0.0f, Vec3(normal * rsqrt(n2)), in.normal);
        // "Checks if the light direction is set to (0,0,0) (meaning that it is a point light).
        // If it is, sets the light direction as the negative of the pixel position minus the
        // light position. If it is not, takes the negative of the light's direction."
        const bool point = light.light_direction == glm::vec3(0.0f);
        const Vec3 light_dir = point ? Vec3(-(in.position3D - light.light_position)) : Vec3(-light.light_direction);
        // "Normalises the light direction vector." (A point light exactly at the pixel lights
        // nothing rather than giving NaN.)
        const Vec3 to_light = unit_or_zero(light_dir);
        // A point light reaches `range` and fades with distance, as in the LightShader.
        F attenuation(1.0f);
        if (point) {
            const F d = length(light_dir);
            attenuation = select(d <= light.range, point_light_attenuation(light.attenuation, d), F(0.0f));
        }
        // "Finds the intensity of the light": saturate(dot(normal, light direction)), or zero.
        const F intensity = max(saturate(dot(normal, to_light)), F(0.0f));
        return {texture_colour, normal, to_light, intensity, attenuation, shadow.lit(in.light_view_position)};
    }

    /// Throws std::invalid_argument naming the bad value (see TerrainTessellation::validate,
    /// ShadowMap::validate), a non-finite light or texture repeat, or an invalid sampler.
    void validate() const {
        TerrainTessellation::validate(name);
        shadow.validate(name);
        detail::require_finite(name, "the ambient colour", light.ambient_colour);
        detail::require_finite(name, "the diffuse colour", light.diffuse_colour);
        detail::require_finite(name, "the light position", light.light_position);
        detail::require_finite(name, "the light direction", light.light_direction);
        detail::require_point_light(name, light.range, light.attenuation);
        detail::require_finite(name, "the light view matrix", light_matrices.light_view);
        detail::require_finite(name, "the light projection matrix", light_matrices.light_projection);
        detail::require_finite(name, "the texture repeat", texture_repeat);
        detail::require_sampler(name, "the normal-map sampler", normal_sampler);
        detail::require_sampler(name, "the texture sampler", texture_sampler);
    }
};

}  // namespace tessera::shaders
