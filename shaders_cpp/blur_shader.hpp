// The depth-of-field blur shared by the seed's HorizontalBlurShader and VerticalBlurShader
// ("almost identical ... however it takes the colour values from the four texels above and
// below the current texel not left and right"): one implementation, parameterised by direction.
//
// docs/scene.md's numbers: 9 taps (4 each side); weights 1.0, 0.9, 0.55, 0.18, 0.1 for offsets 0..4,
// normalised to sum 1 over the 9 taps; a texel whose depth (from the depth pass) is below 0.95
// keeps its own colour; taps beyond the frame's edge clamp to the edge texel (point sampling
// with clamp addressing). Only the centre texel's depth gates the blur.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "pipeline/lanes.hpp"
#include "pipeline/texture.hpp"
#include "shaders_cpp/shader_common.hpp"

namespace tessera::shaders {

/// Which way a BlurShader takes its taps.
enum class BlurDirection {
    Horizontal,  ///< left and right of the texel (pass 4)
    Vertical     ///< above and below it (pass 5)
};

inline constexpr int blur_radius = 4;                 ///< taps each side of the texel
inline constexpr int blur_taps = 2 * blur_radius + 1;  ///< 9
/// docs/scene.md's weights for offsets 0..4 before normalisation.
inline constexpr std::array<float, blur_radius + 1> blur_raw_weights{1.0f, 0.9f, 0.55f, 0.18f, 0.1f};
/// The normalised weights for offsets 0..4: raw / (raw[0] + 2 (raw[1] + .. + raw[4])), so the
/// nine taps sum to 1 (within float rounding).
inline constexpr std::array<float, blur_radius + 1> blur_weights = [] {
    float total = blur_raw_weights[0];
    for (int i = 1; i <= blur_radius; ++i) total += 2.0f * blur_raw_weights[std::size_t(i)];
    std::array<float, blur_radius + 1> w{};
    for (int i = 0; i <= blur_radius; ++i) w[std::size_t(i)] = blur_raw_weights[std::size_t(i)] / total;
    return w;
}();

/// The 9-tap, depth-gated blur along Direction: the seed's HorizontalBlurShader and
/// VerticalBlurShader in one implementation (those two add the name and validate()).
template <BlurDirection Direction>
struct BlurShader {
    static constexpr BlurDirection direction = Direction;  ///< the template argument

    /// "Screen width" (horizontal) or the screen height (vertical): pixels along the blur.
    struct ScreenSizeBuffer {
        float screen_size = 0.0f;  ///< pixels; the taps are 1 / screen_size apart
    };

    /// The vertex stage's output and the pixel stage's input, over the lane type F: the position
    /// and the nine taps.
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;        ///< SV_Position
        pipeline::Vec2<F> tex[blur_taps];  ///< taps at offsets -4 .. +4 texels; tex[4] is the texel itself
    };
    using PixelIn = PixelInT<float>;  ///< one lane
    TESSERA_MEMBERS(PixelIn, position, tex)  // the names, for pixel history

    MatrixBuffer matrices;            ///< "Passed in: World, view and projection matrices"
    ScreenSizeBuffer screen;          ///< "Screen width" (or height): the texel size
    pipeline::TextureView texture;    ///< the scene (or the horizontal blur's result)
    pipeline::TextureView depth_map;  ///< the depth pass: z / w in x
    /// Point, clamp, fixed at compile time: each tap reads one whole texel, taps past the edge
    /// read the edge texel.
    PointClampSampler sampler;
    float depth_threshold = 0.95f;    ///< a centre depth below this keeps its own colour (docs/scene.md)

    /// The vertex shader: the clip position and the taps tex + k / screen_size, k = -4 .. 4.
    template <MeshVertexLanes V>
    PixelInT<VertexLane<V>> vertex(const V& in) const {
        using F = VertexLane<V>;
        using Vec2 = pipeline::Vec2<F>;
        PixelInT<F> out;
        // "Sets the output position to the input position multiplied by the world, view and
        // projection matrices."
        out.position = to_clip(matrices, pipeline::Vec3<F>(in.position));
        // "Finds the texel size."
        const float texel_size = 1.0f / screen.screen_size;
        // "Finds the texture coordinates of the nine pixels used in the blur by finding the
        // point 4 x texelsize to the left to 4 x texelsize to the right."
        for (int k = -blur_radius; k <= blur_radius; ++k) {
            const float offset = texel_size * float(k);
            out.tex[k + blur_radius] =
                Vec2(in.tex) + Vec2(Direction == BlurDirection::Horizontal ? glm::vec2(offset, 0.0f) : glm::vec2(0.0f, offset));
        }
        return out;
    }

    /// The pixel shader: the texel's own colour where the depth map is below depth_threshold,
    /// else the weighted sum of the nine taps; alpha 1.
    template <class F>
    pipeline::Vec4<F> pixel(const PixelInT<F>& in) const {
        // "Finds the depth position by sampling the depth texture."
        const F depth = depth_map.SampleLevel(sampler, in.tex[blur_radius], 0.0f).x;
        // "If the depth is less than 0.95 the weighting is set so it only takes colour from the
        // current texel (no blur)." (Per lane: a mask.)
        const pipeline::Mask<F> sharp = depth < depth_threshold;
        const pipeline::Vec4<F> centre = texture.SampleLevel(sampler, in.tex[blur_radius], 0.0f);
        pipeline::Vec4<F> colour = centre;
        if (!pipeline::all(sharp)) {
            // "If it is greater it sets the weights to take the other texels colour also
            // (weighting must add to 1 when done)."
            pipeline::Vec4<F> blurred(0.0f);
            for (int k = -blur_radius; k <= blur_radius; ++k) {
                const pipeline::Vec4<F> tap = k == 0 ? centre : texture.SampleLevel(sampler, in.tex[k + blur_radius], 0.0f);
                blurred += tap * blur_weights[std::size_t(k < 0 ? -k : k)];
            }
            colour = pipeline::select(sharp, centre, blurred);
        }
        // "Sets alpha to one."
        colour.w = 1.0f;
        return colour;
    }

    /// Throws std::invalid_argument naming the shader and the bad value: a screen size that is
    /// not positive and finite, non-finite matrices, an invalid sampler.
    void validate(std::string_view shader) const {
        detail::require(screen.screen_size > 0.0f && detail::finite(screen.screen_size), shader, "the screen size",
                        screen.screen_size, "must be positive and finite");
        detail::require_finite(shader, matrices);
        detail::require_sampler(shader, "the sampler", sampler);
    }
};

}  // namespace tessera::shaders
