#include "apps/imgui_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <imgui.h>

#include "pipeline/lanes.hpp"

namespace tessera::apps {

namespace {

/// The shader of imgui_impl_dx11: an orthographic projection of the display rectangle, the
/// vertex colour unpacked from RGBA8, and texture(uv) * colour per pixel. Its pixel stage is
/// written over the lane type, so the back end runs it on the CPU's native lanes.
struct ImGuiShader {
    template <class F>
    struct PixelInT {
        pipeline::Vec4<F> position;  // SV_Position
        pipeline::Vec2<F> uv;
        pipeline::Vec4<F> colour;
    };
    using PixelIn = PixelInT<float>;

    glm::vec2 scale{1.0f};   ///< clip.xy = pos * scale + offset
    glm::vec2 offset{0.0f};
    pipeline::TextureView texture;
    pipeline::SamplerState sampler;
    /// A uv whose sample is known, and that sample: ImGui draws every untextured shape (window
    /// backgrounds, frames, lines) with all three vertices at the font atlas's white texel, so
    /// that uv arrives at every pixel exactly (a plane of three equal values) and its sample,
    /// a function of uv alone, is the same value. NaN (no such uv) for other textures.
    glm::vec2 known_uv{std::numeric_limits<float>::quiet_NaN()};
    glm::vec4 known_sample{0.0f};

    PixelIn vertex(const ImDrawVert& v) const {
        constexpr float k = 1.0f / 255.0f;
        const ImU32 c = v.col;
        return {glm::vec4(v.pos.x * scale.x + offset.x, v.pos.y * scale.y + offset.y, 0.0f, 1.0f),
                glm::vec2(v.uv.x, v.uv.y),
                glm::vec4(float((c >> IM_COL32_R_SHIFT) & 0xFFu) * k, float((c >> IM_COL32_G_SHIFT) & 0xFFu) * k,
                          float((c >> IM_COL32_B_SHIFT) & 0xFFu) * k, float((c >> IM_COL32_A_SHIFT) & 0xFFu) * k)};
    }
    /// No discard: a pixel of alpha 0 blended src alpha / inv src alpha leaves the target's bytes
    /// as they are (src * 0 + dest * 1 is dest, stored back as the byte it was read from), so
    /// the lane stage, which cannot discard, gives the same image.
    template <class F>
    pipeline::Vec4<F> pixel(const PixelInT<F>& in) const {
        if (pipeline::all(in.uv.x == F(known_uv.x)) && pipeline::all(in.uv.y == F(known_uv.y))) {
            return pipeline::Vec4<F>(known_sample) * in.colour;
        }
        return texture.SampleLevel(sampler, in.uv, 0.0f) * in.colour;
    }
};

static_assert(std::is_trivially_copyable_v<ImDrawVert>);

static_assert(sizeof(ImDrawIdx) == 2 || sizeof(ImDrawIdx) == 4, "ImDrawIdx must be 16 or 32 bits");
using Index = std::conditional_t<sizeof(ImDrawIdx) == 2, std::uint16_t, std::uint32_t>;

pipeline::IndexBuffer index_buffer(const ImVector<ImDrawIdx>& indices) {
    return std::span<const Index>(reinterpret_cast<const Index*>(indices.Data), std::size_t(indices.Size));
}

}  // namespace

ImGuiRenderer::ImGuiRenderer(int threads) : renderer_(pipeline::RendererOptions{threads}) {
    if (!ImGui::GetCurrentContext()) {
        throw std::logic_error("ImGuiRenderer needs a current ImGui context (call ImGui::CreateContext first)");
    }
    ImGuiIO& io = ImGui::GetIO();
    if (io.BackendRendererUserData) {
        throw std::logic_error("this ImGui context already has a renderer backend");
    }
    unsigned char* pixels = nullptr;
    int width = 0, height = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
    if (!pixels || width <= 0 || height <= 0) throw std::runtime_error("ImGui's font atlas could not be built");
    font_ = pipeline::Texture2D(std::span<const std::uint8_t>(pixels, std::size_t(width) * std::size_t(height) * 4),
                                width, height, 4);
    sampler_.filter = pipeline::Filter::Linear;  // imgui_impl_dx11 samples bilinearly
    sampler_.address_u = sampler_.address_v = pipeline::TextureAddressMode::Clamp;
    pipeline::validate(sampler_);
    white_uv_ = glm::vec2(io.Fonts->TexUvWhitePixel.x, io.Fonts->TexUvWhitePixel.y);
    white_sample_ = font_.SampleLevel(sampler_, white_uv_, 0.0f);

    io.Fonts->SetTexID(static_cast<ImTextureID>(&font_));
    io.BackendRendererUserData = this;
    io.BackendRendererName = "tessera";
    io.BackendFlags |= ImGuiBackendFlags_RendererHasVtxOffset;
    context_ = ImGui::GetCurrentContext();
}

ImGuiRenderer::~ImGuiRenderer() {
    // Detach from the context if it is still the current one; a destroyed context needs nothing.
    if (ImGui::GetCurrentContext() != context_ || !context_) return;
    ImGuiIO& io = ImGui::GetIO();
    if (io.BackendRendererUserData != this) return;
    io.BackendRendererUserData = nullptr;
    io.BackendRendererName = nullptr;
    io.BackendFlags &= ~ImGuiBackendFlags_RendererHasVtxOffset;
    io.Fonts->SetTexID(nullptr);
}

void ImGuiRenderer::render(const ImDrawData* draw_data, raster::Surface& target) {
    draw_calls_ = 0;
    stats_ = {};
    if (!draw_data || draw_data->CmdListsCount == 0 || draw_data->TotalIdxCount == 0) return;
    if (target.empty() || raster::is_depth_format(target.format())) {
        throw std::invalid_argument("ImGuiRenderer::render: the target must be a non-empty colour surface, not " +
                                    std::string(target.empty() ? "an empty one" : raster::format_name(target.format())));
    }
    const ImVec2 pos = draw_data->DisplayPos, size = draw_data->DisplaySize;
    if (!(size.x > 0.0f && size.y > 0.0f) || !std::isfinite(size.x) || !std::isfinite(size.y) ||
        !std::isfinite(pos.x) || !std::isfinite(pos.y)) {
        throw std::invalid_argument("ImGuiRenderer::render: display size " + std::to_string(size.x) + " x " +
                                    std::to_string(size.y) + " at (" + std::to_string(pos.x) + ", " +
                                    std::to_string(pos.y) + ") is not a positive, finite rectangle");
    }

    const int width = target.width(), height = target.height();
    ImGuiShader shader;
    shader.scale = {2.0f / size.x, -2.0f / size.y};
    shader.offset = {-1.0f - 2.0f * pos.x / size.x, 1.0f + 2.0f * pos.y / size.y};
    shader.sampler = sampler_;
    // Display coordinates to target pixels, for the scissor rectangles.
    const float sx = float(width) / size.x, sy = float(height) / size.y;

    pipeline::PipelineState state;
    state.topology = {pipeline::Topology::TriangleList, 0};
    state.viewport = pipeline::full_viewport(width, height);
    state.rasterizer.cull = raster::CullMode::None;
    state.rasterizer.scissor_enable = true;
    state.depth.enable = false;
    state.depth.write = false;
    state.blend = raster::BlendState::alpha();
    pipeline::RenderTargets targets;
    targets.color[0] = &target;

    for (int n = 0; n < draw_data->CmdListsCount; ++n) {
        const ImDrawList* list = draw_data->CmdLists[n];
        const std::span<const ImDrawVert> vertices(list->VtxBuffer.Data, std::size_t(list->VtxBuffer.Size));
        const pipeline::IndexBuffer indices = index_buffer(list->IdxBuffer);
        for (int c = 0; c < list->CmdBuffer.Size; ++c) {
            const ImDrawCmd& cmd = list->CmdBuffer[c];
            if (cmd.UserCallback) {
                // Our state is set per draw, so a reset needs nothing.
                if (cmd.UserCallback != ImDrawCallback_ResetRenderState) cmd.UserCallback(list, &cmd);
                continue;
            }
            if (cmd.ElemCount == 0) continue;
            // Clip rectangle to pixels, clamped to the target; truncated as imgui_impl_dx11 does.
            const auto to_pixels = [](float v, float lo, float scale, int limit) {
                const float p = (v - lo) * scale;
                return p <= 0.0f ? 0 : (p >= float(limit) ? limit : int(p));
            };
            raster::Rect scissor{to_pixels(cmd.ClipRect.x, pos.x, sx, width), to_pixels(cmd.ClipRect.y, pos.y, sy, height),
                                 to_pixels(cmd.ClipRect.z, pos.x, sx, width), to_pixels(cmd.ClipRect.w, pos.y, sy, height)};
            if (scissor.empty()) continue;
            state.rasterizer.scissor = scissor;
            const auto* texture = static_cast<const pipeline::Texture2D*>(cmd.GetTexID());
            const bool font = !texture || texture == &font_;
            shader.texture = font ? pipeline::TextureView(font_) : pipeline::TextureView(*texture);
            shader.known_uv = font ? white_uv_ : glm::vec2(std::numeric_limits<float>::quiet_NaN());
            shader.known_sample = font ? white_sample_ : glm::vec4(0.0f);
            stats_ += renderer_.draw(shader, vertices, indices,
                                     pipeline::DrawArgs{cmd.ElemCount, cmd.IdxOffset, std::int32_t(cmd.VtxOffset)},
                                     state, targets);
            ++draw_calls_;
        }
    }
}

}  // namespace tessera::apps
