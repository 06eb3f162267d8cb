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
#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "shaders_cpp/shader_common.hpp"

namespace tessera::shaders {

struct TextureShader {
    static constexpr const char* name = "TextureShader";

    struct PixelIn {
        glm::vec4 position;  ///< SV_Position
        glm::vec2 tex;
        glm::vec3 normal;
    };

    MatrixBuffer matrices;  ///< "Passed in: World, view and projection matrices"
    pipeline::TextureView texture;
    /// Render textures are point-sampled: drawn 1:1 on the full-screen quad, each pixel reads
    /// exactly its own texel.
    pipeline::SamplerState sampler = point_clamp_sampler();

    // Vertex shader.
    template <MeshVertexLike V>
    PixelIn vertex(const V& in) const {
        // "Sets the w component of the input position to make it four units for the matrix
        // calculations. Sets the output position to the input position multiplied by the world,
        // view and projection matrices."
        const glm::vec4 position = to_clip(matrices, in.position);
        // "Sets the output texture to the input texture."
        // "Sets the output normal to the input normal multiplied by the world matrix.
        // Normalises the output normal."
        return {position, in.tex, world_normal(matrices, in.normal)};
    }

    // Pixel shader: "Receives a texture and a sampler. Samples the colour of the texture at
    // this pixel. Returns the texture colour."
    glm::vec4 pixel(const PixelIn& in, const pipeline::PixelContext<PixelIn>& quad) const {
        return texture.Sample(sampler, in.tex, quad.ddx(&PixelIn::tex), quad.ddy(&PixelIn::tex));
    }

    /// Throws std::invalid_argument naming the bad value: non-finite matrices, invalid sampler.
    void validate() const {
        detail::require_finite(name, matrices);
        detail::require_sampler(name, "the sampler", sampler);
    }
};

}  // namespace tessera::shaders
