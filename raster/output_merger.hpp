// The output merger: depth test and write, blending and write masks (D3D11 15.x, 17.x).
#pragma once

#include <array>
#include <cstdint>

#include <glm/vec4.hpp>

#include "raster/comparison.hpp"
#include "raster/surface.hpp"

namespace tessera::raster {

/// D3D11_DEPTH_STENCIL_DESC's depth part (no stencil).
struct DepthState {
    bool enable = true;  ///< test (and write) depth at all
    bool write = true;  ///< D3D11_DEPTH_WRITE_MASK_ALL
    Comparison func = Comparison::Less;  ///< passes when `new func stored`
};

/// D3D11_BLEND, less the dual-source factors.
enum class Blend : std::uint8_t {
    Zero, One, SrcColor, InvSrcColor, SrcAlpha, InvSrcAlpha, DestAlpha, InvDestAlpha,
    DestColor, InvDestColor, SrcAlphaSat, BlendFactor, InvBlendFactor,
};
/// D3D11_BLEND_OP: how the weighted source and destination combine.
enum class BlendOp : std::uint8_t { Add, Subtract, RevSubtract, Min, Max };

/// D3D11_COLOR_WRITE_ENABLE: the bits of TargetBlend::write_mask, one per channel.
enum ColorWrite : std::uint8_t { WriteRed = 1, WriteGreen = 2, WriteBlue = 4, WriteAlpha = 8, WriteAll = 15 };

/// D3D11_RENDER_TARGET_BLEND_DESC.
struct TargetBlend {
    bool enable = false;  ///< blend; false writes the source as it is
    /// Colour factors: of the source (the pixel stage's output) and of the destination (the target).
    ///@{
    Blend src = Blend::One, dest = Blend::Zero;
    ///@}
    BlendOp op = BlendOp::Add;  ///< combines the weighted colours
    /// Alpha factors, as src and dest for the alpha channel.
    ///@{
    Blend src_alpha = Blend::One, dest_alpha = Blend::Zero;
    ///@}
    BlendOp op_alpha = BlendOp::Add;  ///< combines the weighted alphas
    std::uint8_t write_mask = WriteAll;  ///< ColorWrite bits of the channels written
};

/// D3D11_SIMULTANEOUS_RENDER_TARGET_COUNT.
inline constexpr int max_render_targets = 8;

/// D3D11_BLEND_DESC plus the blend factor of OMSetBlendState.
struct BlendState {
    bool independent = false;  ///< false: every target uses targets[0]
    std::array<TargetBlend, max_render_targets> targets{};  ///< per render target
    glm::vec4 factor{1.0f};  ///< the constant of Blend::BlendFactor and Blend::InvBlendFactor

    /// The blend of render target i, honouring `independent`.
    const TargetBlend& target(int i) const { return targets[independent ? std::size_t(i) : 0]; }

    /// No blending: the source replaces the destination.
    static BlendState opaque() { return {}; }
    /// src * srcAlpha + dest * (1 - srcAlpha), alpha likewise.
    static BlendState alpha();
    /// src + dest.
    static BlendState additive();
};

/// D3D11's blend equation for one target; for UNORM targets src and dest are clamped to [0, 1]
/// first, as the hardware does.
glm::vec4 blend(const TargetBlend& state, glm::vec4 src, glm::vec4 dest, const glm::vec4& factor, Format format);

/// Blends (when enabled) and writes one pixel under the write mask.
inline void merge_pixel(Surface& target, int x, int y, const TargetBlend& state, const glm::vec4& src,
                        const glm::vec4& factor) {
    if (!state.enable && state.write_mask == WriteAll) {
        target.store(x, y, src);
        return;
    }
    const glm::vec4 dest = target.load(x, y);
    glm::vec4 value = state.enable ? blend(state, src, dest, factor, target.format()) : src;
    for (int c = 0; c < 4; ++c) {
        if (!(state.write_mask & (1u << c))) value[c] = dest[c];
    }
    target.store(x, y, value);
}

}  // namespace tessera::raster
