// What a draw is given besides the shader and its vertices: the bound targets and the
// fixed-function state (OMSetRenderTargets, IASetPrimitiveTopology, RSSetViewports, the
// rasterizer, depth and blend states).
#pragma once

#include <array>
#include <optional>

#include "pipeline/input_assembler.hpp"
#include "raster/output_merger.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"

namespace tessera::pipeline {

/// What OMSetRenderTargets binds: up to 8 colour targets and a depth buffer, and optionally the
/// values the draw clears them to first.
struct RenderTargets {
    std::array<raster::Surface*, raster::max_render_targets> color{};  ///< SV_Target0 .. 7; null: not bound
    raster::Surface* depth = nullptr;  ///< a D32_FLOAT surface, or null for no depth buffer
    /// A render pass's clear on load (D3D12's BeginRenderPass with a CLEAR beginning access):
    /// where set, the draw first stores the value into every texel of the bound target
    /// (Renderer::clear's bytes), each tile just before its primitives, by the thread that then
    /// draws there, so the tile's lines are in that thread's cache when the depth test and the
    /// writes reach them (a clear of the whole target beforehand leaves them in memory; llvmpipe
    /// bins its clears per tile too). A draw refused for its state, targets or input (it throws
    /// before its back end starts) clears nothing.
    std::array<std::optional<glm::vec4>, raster::max_render_targets> clear_color{};
    std::optional<float> clear_depth;  ///< the depth buffer's clear on load (see clear_color)

    /// Whether the draw clears any target first.
    bool clears() const {
        if (clear_depth) return true;
        for (const auto& c : clear_color) {
            if (c) return true;
        }
        return false;
    }
};

/// Stores the clear values of `targets` into the texels of `rect` of their targets (rect inside them).
void clear_tile(const RenderTargets& targets, const raster::Rect& rect);

/// The fixed-function state of a draw.
struct PipelineState {
    PrimitiveTopology topology{};         ///< IASetPrimitiveTopology: lists, strips or patch lists
    raster::Viewport viewport{};          ///< RSSetViewports (one viewport)
    raster::RasterizerState rasterizer{}; ///< culling, winding, scissor
    raster::DepthState depth{};           ///< depth test and writes
    raster::BlendState blend{};           ///< per-target blending and write masks
};

/// A viewport covering a whole target of width x height.
inline raster::Viewport full_viewport(int width, int height) {
    return {0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
}

}  // namespace tessera::pipeline
