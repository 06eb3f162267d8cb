// The seed's VerticalBlurShader: "almost identical to the horizontal blur shader, however it
// takes the colour values from the four texels above and below the current texel not left and
// right." Pass 5.
//
// Stages: vertex, pixel; the implementation is BlurShader (blur_shader.hpp), shared with the
// HorizontalBlurShader. `screen.screen_size` is the screen height.
#pragma once

#include "shaders_cpp/blur_shader.hpp"

namespace tessera::shaders {

/// The seed's VerticalBlurShader: the depth-of-field blur along y (pass 5); see BlurShader.
struct VerticalBlurShader : BlurShader<BlurDirection::Vertical> {
    static constexpr const char* name = "VerticalBlurShader";  ///< for error messages (pipeline::shader_name)
    /// Throws std::invalid_argument naming the shader and the bad value (BlurShader::validate).
    void validate() const { BlurShader::validate(name); }
};

}  // namespace tessera::shaders
