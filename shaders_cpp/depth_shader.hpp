// The seed's DepthShader: the depth pass of the heightmapped plane. "Using just a simple depth
// shader only found the depth values at the vertices and so a new shader was required which
// would go through a similar process to create a height mapped plane to find the correct depth
// values. The depth values are displayed as a greyscale colour value."
//
// Stages: vertex, hull + patch constants, domain (all shared with the TessellationQuadShader
// through TerrainTessellation), pixel. Used for the terrain in the shadow pass (with light 0's
// matrices; the tessellation factors still from the viewer's camera) and in the depth pass.
#pragma once

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "shaders_cpp/terrain_tessellation.hpp"

namespace tessera::shaders {

/// The seed's DepthShader: the tessellated, heightmapped terrain's z / w as grey (shadow and depth
/// passes). Its vertex, hull and patch-constant stages are TerrainTessellation's.
struct DepthShader : TerrainTessellation {
    static constexpr const char* name = "DepthShader";  ///< for error messages (pipeline::shader_name)

    /// The domain stage's output and the pixel stage's input, over the lane type F.
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;        ///< SV_Position
        pipeline::Vec4<F> depth_position;  ///< the clip-space position again, interpolated for z / w
    };
    using PixelIn = PixelInT<float>;  ///< one lane
    TESSERA_MEMBERS(PixelIn, position, depth_position)  // the names, for pixel history

    // Vertex shader: "Alters nothing" (TerrainTessellation::vertex).
    // Hull shader: "Same as TessellationQuadShader" (TerrainTessellation::hull, patch_constants).

    /// The domain shader: "Same as TessellationQuadShader": the same surface point; this pass
    /// needs only its clip-space position.
    /// One location, or N.
    template <pipeline::LaneVector<2> UV>
    PixelInT<pipeline::LaneOf<UV>> domain(const TessellationFactors&, const UV& uv, const OutputPatch& patch) const {
        const auto clip = surface_point(uv, patch).clip;
        return {clip, clip};
    }

    /// The pixel shader: depth_position.z / depth_position.w as grey, alpha 1.
    template <class F>
    pipeline::Vec4<F> pixel(const PixelInT<F>& in) const {
        // "Finds the depth value by dividing the z component of the pixel's position by the w
        // coordinate of the pixel's position. Set's the colour of the pixel to the depth position
        // in the x, y and z components and one in the w component."
        return depth_as_grey(in.depth_position);
    }

    /// Throws std::invalid_argument naming the bad value (TerrainTessellation::validate).
    void validate() const { TerrainTessellation::validate(name); }
};

}  // namespace tessera::shaders
