// Fixed-function state of the rasterizer stage: viewport, scissor, fill and cull modes.
#pragma once

#include <cstdint>

namespace tessera::raster {

/// D3D11_VIEWPORT.
struct Viewport {
    float top_left_x = 0.0f;
    float top_left_y = 0.0f;
    float width = 0.0f;
    float height = 0.0f;
    float min_depth = 0.0f;
    float max_depth = 1.0f;
};

/// A pixel rectangle, right and bottom exclusive (D3D11_RECT).
struct Rect {
    int left = 0;
    int top = 0;
    int right = 0;
    int bottom = 0;
    bool empty() const { return right <= left || bottom <= top; }
};

inline Rect intersect(const Rect& a, const Rect& b) {
    return {a.left > b.left ? a.left : b.left, a.top > b.top ? a.top : b.top,
            a.right < b.right ? a.right : b.right, a.bottom < b.bottom ? a.bottom : b.bottom};
}

enum class FillMode : std::uint8_t { Solid, Wireframe };
enum class CullMode : std::uint8_t { None, Front, Back };

/// D3D11_RASTERIZER_DESC, less multisampling. Front faces are clockwise on screen unless
/// front_counter_clockwise.
struct RasterizerState {
    FillMode fill = FillMode::Solid;
    CullMode cull = CullMode::Back;
    bool front_counter_clockwise = false;
    bool scissor_enable = false;
    Rect scissor{};
};

/// Throws std::invalid_argument naming the bad field of a viewport (NaN, negative size, beyond
/// D3D11's bounds, depth range outside [0, 1] or inverted).
void validate(const Viewport& viewport);

/// The pixels a viewport covers, rounded outwards and clipped to a target of width x height.
Rect viewport_rect(const Viewport& viewport, int width, int height);

}  // namespace tessera::raster
