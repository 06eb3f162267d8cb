// Dear ImGui's draw lists rendered by Tessera's own pipeline: textured, vertex-coloured
// triangles with alpha blending and a scissor rectangle per draw command, as a D3D11 renderer
// backend (imgui_impl_dx11) draws them on a GPU.
#pragma once

#include <cstddef>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "pipeline/pipeline.hpp"
#include "pipeline/sampler.hpp"
#include "pipeline/texture.hpp"
#include "raster/surface.hpp"

struct ImDrawData;

namespace tessera::apps {

/// Renders ImGui frames into a colour surface.
///
/// The constructor needs a current ImGui context (ImGui::CreateContext): it builds that
/// context's font atlas (GetTexDataAsRGBA32) into a Texture2D, sets the atlas's texture id to
/// it, and declares the renderer backend (ImGuiBackendFlags_RendererHasVtxOffset). The renderer
/// must outlive the frames drawn with that context and must not be moved while the context uses
/// it (its address is the font's texture id); it is neither copyable nor movable.
///
/// A draw command's TextureId is a `const pipeline::Texture2D*` (the font's is this renderer's
/// atlas); null means the font atlas.
class ImGuiRenderer {
public:
    /// threads: the pipeline's worker count (0: the hardware's concurrency). Throws
    /// std::logic_error without a current ImGui context or when it already has a renderer
    /// backend, std::runtime_error when the font atlas cannot be built.
    explicit ImGuiRenderer(int threads = 0);
    ~ImGuiRenderer();
    ImGuiRenderer(const ImGuiRenderer&) = delete;
    ImGuiRenderer& operator=(const ImGuiRenderer&) = delete;

    /// Draws `draw_data` (ImGui::GetDrawData() after ImGui::Render()) over `target`, the display
    /// rectangle (DisplayPos, DisplaySize) mapped onto the whole target: per vertex (pos, uv,
    /// colour RGBA8 as float4) -> per pixel atlas(uv) * colour on the pipeline's native lanes,
    /// blended src alpha / inv src alpha (pixels of alpha 0 leave the target's bytes as they
    /// were), no culling,
    /// no depth, each command scissored to its ClipRect (truncated to whole pixels and clamped to
    /// the target, as imgui_impl_dx11 does). Draw data of another display size is scaled onto the
    /// target; ImDrawData::FramebufferScale is not used. Null or empty draw
    /// data draws nothing. Throws std::invalid_argument for a depth target or a non-positive
    /// display size with draw lists to draw.
    void render(const ImDrawData* draw_data, raster::Surface& target);

    /// The font atlas as uploaded (R8G8B8A8_UNORM).
    const pipeline::Texture2D& font_texture() const { return font_; }

    /// Statistics of the last render(): draws issued and their pipeline counts.
    int last_draw_calls() const { return draw_calls_; }
    const pipeline::DrawStats& last_stats() const { return stats_; }

private:
    void* context_ = nullptr;  ///< the ImGuiContext this renderer is the backend of
    pipeline::Texture2D font_;
    pipeline::SamplerState sampler_;
    glm::vec2 white_uv_{0.0f};     ///< the atlas's white texel (ImFontAtlas::TexUvWhitePixel)
    glm::vec4 white_sample_{0.0f};  ///< the atlas sampled there, for the shapes drawn with it
    pipeline::Renderer renderer_;
    int draw_calls_ = 0;
    pipeline::DrawStats stats_;
};

}  // namespace tessera::apps
