// The seed's GeometryShader: the snow. "It renders the point mesh containing ten thousand
// points, each rendering a billboarded quad with a texture of a snowflake."
//
// Stages: vertex, geometry (point -> camera-facing 0.2 x 0.2 quad), pixel (snowflake texture,
// alpha below 0.5 clipped). GeometryDepthShader is the same with a pixel stage that writes
// z / w, for the depth pass (docs/scene.md: the snow enters the depth pass as its billboards).
#pragma once

#include <array>
#include <optional>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/hlsl.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/stages.hpp"
#include "pipeline/texture.hpp"
#include "shaders_cpp/shader_common.hpp"

namespace tessera::shaders {

/// A billboard's corners in world space, in strip order top-left, top-right, bottom-left,
/// bottom-right as seen from the camera, with their texture coordinates (0, 0) .. (1, 1).
struct Billboard {
    std::array<glm::vec3, 4> corners;  ///< world space, in strip order
    /// The corners' texture coordinates, the same for every billboard.
    static constexpr std::array<glm::vec2, 4> tex{glm::vec2(0.0f, 0.0f), glm::vec2(1.0f, 0.0f), glm::vec2(0.0f, 1.0f),
                                                  glm::vec2(1.0f, 1.0f)};
};

/// The billboards of one point or N (V a 3-vector of one lane or N), and where they exist.
template <class V>
struct BillboardLanes {
    std::array<V, 4> corners;                   ///< world space, in strip order (Billboard's)
    pipeline::Mask<pipeline::LaneOf<V>> made;  ///< false where the camera is at the point; those corners are finite but meaningless
};

/// The seed's billboard of `point` facing `camera`, on one lane or N. Where the camera is at the
/// point there is none (`made` false): that lane computes on a stand-in direction, so no NaN.
/// Where the camera is straight above or below the point (forward parallel to up), the right
/// vector is taken from forward x (0, 0, 1) instead of leaving it NaN.
template <pipeline::LaneVector<3> V>
BillboardLanes<V> billboard_lanes(const V& point, const V& camera) {
    using namespace pipeline::hlsl;
    using F = pipeline::LaneOf<V>;
    // "Finds the forward vector relative to where the quad should point by taking the camera's
    // position away from the position of the point and normalizing the result."
    const V towards = point - camera;
    const F f2 = dot(towards, towards);
    const pipeline::Mask<F> made = f2 > 0.0f;
    const V forward = select(made, V(towards * rsqrt(select(made, f2, F(1.0f)))), V(glm::vec3(0.0f, 0.0f, 1.0f)));
    // "Finds the right vector ... by taking the cross product of the forward vector and the
    // global up vector (0,1,0) and normalizing the result. Divides the right vector by ten to
    // make a small quad."
    const V across = cross(forward, V(glm::vec3(0.0f, 1.0f, 0.0f)));
    V right = select(dot(across, across) > 1e-12f, across, V(cross(forward, V(glm::vec3(0.0f, 0.0f, 1.0f)))));
    right = V(normalize(right) / 10.0f);
    // "Finds the up vector ... by taking the cross product of the forward vector and the right
    // vector and normalizing the result. Divides the up vector by ten to make a small quad."
    const V up = V(normalize(cross(forward, right)) / 10.0f);
    // "Defines the four corners of the quad by taking the point position and either adding or
    // subtracting the up and right vector." In a left-handed world `right` points to the
    // viewer's left and `up` down, so p + right - up is the top-left corner.
    return {{V(point + right - up), V(point - right - up), V(point + right + up), V(point - right + up)}, made};
}

/// The seed's billboard of `point` facing `camera` (billboard_lanes on one lane). Returns
/// nullopt when the camera is at the point.
inline std::optional<Billboard> billboard(const glm::vec3& point, const glm::vec3& camera) {
    const BillboardLanes<glm::vec3> quad = billboard_lanes(point, camera);
    if (!quad.made) return std::nullopt;
    return Billboard{quad.corners};
}

/// The seed's GeometryShader: every snow point becomes a camera-facing, snowflake-textured quad
/// whose texels of alpha below 0.5 are discarded. SnowflakeSampler: the snowflake's sampler,
/// fixed at compile time by default (GeometryShader); pipeline::SamplerState makes it run-time
/// state.
template <class SnowflakeSampler = TrilinearSampler<pipeline::TextureAddressMode::Clamp>>
struct GeometryShaderWith {
    static constexpr const char* name = "GeometryShader";  ///< for error messages (pipeline::shader_name)
    static constexpr int max_vertex_count = 4;  ///< [maxvertexcount(4)]: one 4-vertex strip per point

    /// The geometry stage's output and the pixel stage's input, over the lane type F.
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;        ///< SV_Position
        pipeline::Vec2<F> tex;             ///< TEXCOORD0, (0, 0) .. (1, 1) across the billboard
        pipeline::Vec4<F> depth_position;  ///< for GeometryDepthShader's z / w
    };
    using PixelIn = PixelInT<float>;  ///< one lane
    TESSERA_MEMBERS(PixelIn, position, tex, depth_position)  // the names, for pixel history

    MatrixBuffer matrices;  ///< "Passed in: World, view and projection matrices"
    CameraBuffer camera;    ///< "Camera position"
    pipeline::TextureView texture;  ///< the snowflake
    /// The snowflake's: trilinear, clamp.
    SnowflakeSampler sampler{};

    /// The vertex shader: "Alters nothing but is a necessary part of the shader pipeline."
    template <MeshVertexLanes V>
    VertexInT<VertexLane<V>> vertex(const V& in) const {
        using F = VertexLane<V>;
        return {pipeline::Vec3<F>(in.position), pipeline::Vec2<F>(in.tex), pipeline::Vec3<F>(in.normal)};
    }

    /// The geometry shader (one point or N): "Receives the camera's position through a vector",
    /// builds the billboard (see billboard_lanes()), then "multiplies these position values by
    /// the world, view and projection matrices and streams the output". A point without a
    /// billboard emits nothing (the mask of Append).
    template <class F>
    void geometry(const std::array<VertexInT<F>, 1>& point, pipeline::TriangleStream<PixelInT<F>>& out) const {
        const auto quad = billboard_lanes(point[0].position, pipeline::Vec3<F>(camera.camera_position));
        for (int i = 0; i < 4; ++i) {
            const pipeline::Vec4<F> position = to_clip(matrices, quad.corners[std::size_t(i)]);
            out.Append({position, pipeline::Vec2<F>(Billboard::tex[std::size_t(i)]), position}, quad.made);
        }
        out.RestartStrip();
    }

    /// The pixel shader: the snowflake's colour, discarded where its alpha is below 0.5, as
    /// HLSL's clip (std::nullopt on one lane).
    template <class F>
    pipeline::Discardable<pipeline::Vec4<F>, F> pixel(const PixelInT<F>& in,
                                                      const pipeline::PixelContext<PixelInT<F>>& quad) const {
        const pipeline::Vec4<F> colour = snowflake(in, quad);
        // "Clips the texture colour if the alpha value is below 0.5."
        return pipeline::clip(colour.w - 0.5f, colour);
    }

    /// "Samples the texture and sets the output colour to the colour from the texture."
    template <class F>
    pipeline::Vec4<F> snowflake(const PixelInT<F>& in, const pipeline::PixelContext<PixelInT<F>>& quad) const {
        return texture.Sample(sampler, in.tex, quad.ddx(&PixelInT<F>::tex), quad.ddy(&PixelInT<F>::tex));
    }

    /// Throws std::invalid_argument naming the bad value: non-finite matrices or camera, an
    /// invalid sampler.
    void validate() const {
        detail::require_finite(name, matrices);
        detail::require_finite(name, "the camera position", camera.camera_position);
        detail::require_sampler(name, "the snowflake sampler", sampler);
    }
};

/// The scene's snow: the snowflake's sampler trilinear, clamp, fixed at compile time.
using GeometryShader = GeometryShaderWith<>;

/// The snow in the depth pass: GeometryShader's vertex and geometry stages and alpha clip,
/// writing z / w as grey like the DepthShader.
struct GeometryDepthShader : GeometryShader {
    static constexpr const char* name = "GeometryDepthShader";  ///< for error messages (pipeline::shader_name)

    /// The pixel shader: GeometryShader's alpha clip, then depth_position.z / w as grey.
    template <class F>
    pipeline::Discardable<pipeline::Vec4<F>, F> pixel(const PixelInT<F>& in,
                                                      const pipeline::PixelContext<PixelInT<F>>& quad) const {
        return pipeline::clip(snowflake(in, quad).w - 0.5f, depth_as_grey(in.depth_position));
    }
};

}  // namespace tessera::shaders
