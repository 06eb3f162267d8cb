// Pixel history: the frame rendered once more with capture on at one pixel, and, pass by pass,
// every fragment that reached it (pipeline/capture.hpp), the values of the bound targets after
// each pass, the terrain patch behind a terrain fragment and the texels the sampling passes read.
// What `tessera inspect` prints and the viewer's pixel panel shows.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "pipeline/capture.hpp"
#include "scene/frame.hpp"

namespace tessera::scene {

/// What FrameRenderer::render records while a FrameCapture is set (FrameRenderer::set_capture).
struct FrameCapture {
    /// One pass of the frame: its name, the pixel it was captured at and its draws.
    struct Pass {
        std::string name;           ///< "shadow", "depth", "scene", ...
        ///@{
        /// The pixel in the pass's targets.
        int x = 0, y = 0;
        ///@}
        bool captured = false;      ///< false: the pass ran without capture
        ///@{
        /// Its draws: pixel.draws[first .. end).
        std::size_t first = 0, end = 0;
        ///@}
    };
    ///@{
    /// The frame's pixel.
    int x = 0, y = 0;
    ///@}
    std::optional<glm::ivec2> shadow_texel; ///< where the shadow pass is captured; nullopt: not captured
    bool frame_passes = true;               ///< whether the passes other than "shadow" are captured
    pipeline::PixelCapture pixel;           ///< what the renderer records
    std::vector<Pass> passes;               ///< in order

    /// Called by the frame before and after each pass.
    ///@{
    void begin_pass(const char* name);
    void end_pass();
    ///@}
};

/// The terrain patch behind a terrain fragment.
struct TerrainPatch {
    std::uint32_t index = 0;      ///< the patch (SV_PrimitiveID)
    float edges[4] = {};          ///< SV_TessFactor: u = 0, v = 0, u = 1, v = 1
    float inside[2] = {};         ///< SV_InsideTessFactor
    bool found = false;           ///< whether the triangle was found among the patch's
    glm::vec2 domain[3] = {};     ///< SV_DomainLocation of the triangle's three vertices
};

/// A texel a pass read for a fragment.
struct TexelRead {
    std::string texture;  ///< the target it belongs to ("scene texture", "shadow map", ...)
    ///@{
    /// Texel coordinates (mip 0).
    int x = 0, y = 0;
    ///@}
    glm::vec4 value{0.0f};  ///< as the texture stores it
};

/// One fragment of a pass's history.
struct HistoryFragment {
    pipeline::FragmentRecord record;      ///< what the back end did
    std::optional<TerrainPatch> patch;    ///< terrain fragments
    std::vector<TexelRead> texels;        ///< the texels its pixel stage read, where known
    bool winner = false;                  ///< the last fragment that wrote the pixel in its pass
};

/// One draw of a pass's history.
struct HistoryDraw {
    std::string shader;                       ///< the shader's name
    std::vector<HistoryFragment> fragments;   ///< in the order the back end met them
};

/// A bound target's value at the pixel after a pass.
struct TargetValue {
    std::string name;    ///< "scene texture", "depth buffer", "shadow map", ...
    std::string format;  ///< raster::format_name
    glm::vec4 value{0.0f};  ///< as stored: UNORM targets in 0 .. 1, depth in x
};

/// One pass of the history.
struct HistoryPass {
    std::string name;            ///< the pass
    ///@{
    /// The pixel in its targets (the shadow pass: the shadow-map texel).
    int x = 0, y = 0;
    ///@}
    bool captured = false;       ///< false: not captured (the shadow pass when no fragment looked it up)
    std::vector<HistoryDraw> draws;    ///< the pass's draws, in order
    std::vector<TargetValue> targets;  ///< after the pass
};

/// The history of one pixel of a frame.
struct PixelHistory {
    ///@{
    /// The pixel.
    int x = 0, y = 0;
    ///@}
    ///@{
    /// The frame's size.
    int width = 0, height = 0;
    ///@}
    std::vector<HistoryPass> passes;  ///< the frame's passes, in order
    glm::vec4 final_value{0.0f};  ///< the back buffer's bytes at the pixel, 0 .. 255 (what the PNG holds)
};

/// Renders `settings` with capture at pixel (x, y) and returns its history. The shadow pass is
/// captured at the shadow-map texel that the scene pass's last writer looked up, which takes a
/// second frame. Throws std::invalid_argument for a pixel outside the frame or bad settings.
PixelHistory inspect_pixel(FrameRenderer& renderer, const FrameSettings& settings, int x, int y);

}  // namespace tessera::scene
