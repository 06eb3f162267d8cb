// The seed's DepthBlurShader: "a simpler version of the depth shader that does not need to
// offset vertices by a height map or tessellate as it is not used for finding the depth of the
// height map, only the other objects in the scene." Depth of the sphere and the cube in the
// shadow pass and the depth pass.
//
// Stages: vertex, pixel.
#pragma once

#include <glm/vec4.hpp>

#include "shaders_cpp/shader_common.hpp"

namespace tessera::shaders {

/// The seed's DepthBlurShader: z / w of the sphere and the cube as grey (shadow and depth passes).
struct DepthBlurShader {
    static constexpr const char* name = "DepthBlurShader";  ///< for error messages (pipeline::shader_name)

    /// The vertex stage's output and the pixel stage's input, over the lane type F.
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;        ///< SV_Position
        pipeline::Vec4<F> depth_position;  ///< the clip position again: SV_Position arrives in pixels
    };
    using PixelIn = PixelInT<float>;  ///< one lane
    TESSERA_MEMBERS(PixelIn, position, depth_position)  // the names, for pixel history

    MatrixBuffer matrices;  ///< "Passed in: World, view and projection matrices"

    /// The vertex shader: the clip position, twice.
    template <MeshVertexLanes V>
    PixelInT<VertexLane<V>> vertex(const V& in) const {
        // "Sets the output position to the input position multiplied by the world, view and
        // projection matrices."
        const auto position = to_clip(matrices, pipeline::Vec3<VertexLane<V>>(in.position));
        // "Sets the depth position to the output position."
        return {position, position};
    }

    /// The pixel shader: depth_position.z / depth_position.w as grey, alpha 1.
    template <class F>
    pipeline::Vec4<F> pixel(const PixelInT<F>& in) const {
        // "Finds the depth value as the depth position's z component divided by the w component.
        // Returns the depth value as a colour."
        return depth_as_grey(in.depth_position);
    }

    /// Throws std::invalid_argument for a non-finite matrix.
    void validate() const { detail::require_finite(name, matrices); }
};

}  // namespace tessera::shaders
