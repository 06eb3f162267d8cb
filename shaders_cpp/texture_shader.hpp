// The seed's TextureShader: "a simple shader which is used to apply a render texture to an
// orthomesh when post processing". Pass 6 draws the blurred (or the plain) scene texture on a
// full-screen orthographic quad into the back buffer.
//
// Stages: vertex, pixel.
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/hlsl.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "shaders_cpp/shader_common.hpp"

namespace tessera::shaders {

/// The seed's TextureShader: a render texture on the full-screen quad (pass 6).
struct TextureShader {
    static constexpr const char* name = "TextureShader";  ///< for error messages (pipeline::shader_name)

    /// The vertex stage's output and the pixel stage's input, over the lane type F.
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;  ///< SV_Position
        pipeline::Vec2<F> tex;       ///< TEXCOORD0: where the render texture is read
        pipeline::Vec3<F> normal;    ///< world space (the seed passes it on; the pixel stage does not read it)
    };
    using PixelIn = PixelInT<float>;  ///< one lane
    TESSERA_MEMBERS(PixelIn, position, tex, normal)  // the names, for pixel history

    MatrixBuffer matrices;  ///< "Passed in: World, view and projection matrices"
    pipeline::TextureView texture;  ///< the render texture shown: the blurred or the plain scene
    /// Render textures are point-sampled (fixed at compile time): drawn 1:1 on the full-screen
    /// quad, each pixel reads exactly its own texel.
    PointClampSampler sampler;

    /// The vertex shader: the clip position, the texture coordinate and the world normal.
    template <MeshVertexLanes V>
    PixelInT<VertexLane<V>> vertex(const V& in) const {
        using F = VertexLane<V>;
        // "Sets the w component of the input position to make it four units for the matrix
        // calculations. Sets the output position to the input position multiplied by the world,
        // view and projection matrices."
        const pipeline::Vec4<F> position = to_clip(matrices, pipeline::Vec3<F>(in.position));
        // "Sets the output texture to the input texture."
        // "Sets the output normal to the input normal multiplied by the world matrix.
        // Normalises the output normal."
        return {position, pipeline::Vec2<F>(in.tex), world_normal(matrices, pipeline::Vec3<F>(in.normal))};
    }

    /// The pixel shader: "Receives a texture and a sampler. Samples the colour of the texture at
    /// this pixel. Returns the texture colour."
    template <class F>
    pipeline::Vec4<F> pixel(const PixelInT<F>& in, const pipeline::PixelContext<PixelInT<F>>& quad) const {
        return texture.Sample(sampler, in.tex, quad.ddx(&PixelInT<F>::tex), quad.ddy(&PixelInT<F>::tex));
    }

    /// Throws std::invalid_argument naming the bad value: non-finite matrices, invalid sampler.
    void validate() const {
        detail::require_finite(name, matrices);
        detail::require_sampler(name, "the sampler", sampler);
    }
};

}  // namespace tessera::shaders
