// The seed's HorizontalBlurShader: "the horizontal component of the Gaussian blur that is used
// in the depth blur. It takes the texel colour for the four texels to the left and the right of
// the current texel and blends their colours together." Pass 4.
//
// Stages: vertex, pixel; the implementation is BlurShader (blur_shader.hpp), shared with the
// VerticalBlurShader. `screen.screen_size` is the seed's "Screen width".
#pragma once

#include "shaders_cpp/blur_shader.hpp"

namespace tessera::shaders {

/// The seed's HorizontalBlurShader: the depth-of-field blur along x (pass 4); see BlurShader.
struct HorizontalBlurShader : BlurShader<BlurDirection::Horizontal> {
    static constexpr const char* name = "HorizontalBlurShader";  ///< for error messages (pipeline::shader_name)
    /// Throws std::invalid_argument naming the shader and the bad value (BlurShader::validate).
    void validate() const { BlurShader::validate(name); }
};

}  // namespace tessera::shaders
