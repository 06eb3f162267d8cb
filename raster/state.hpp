// Fixed-function state of the rasterizer stage: viewport, scissor, fill and cull modes.
#pragma once

#include <cstdint>

/// The fixed-function back end: surfaces and formats, fixed point, clipping, setup, coverage,
/// tile bins, the output merger and the worker pool. It knows nothing of shaders: primitives
/// arrive as clip-space positions followed by flat arrays of attribute floats.
namespace tessera::raster {

/// D3D11_VIEWPORT.
struct Viewport {
    float top_left_x = 0.0f;  ///< left edge in render-target pixels
    float top_left_y = 0.0f;  ///< top edge in render-target pixels (y down)
    float width = 0.0f;       ///< in pixels
    float height = 0.0f;      ///< in pixels
    float min_depth = 0.0f;   ///< depth that clip-space z = 0 maps to, in [0, 1]
    float max_depth = 1.0f;   ///< depth that clip-space z = w maps to, in [0, 1]
};

/// A pixel rectangle, right and bottom exclusive (D3D11_RECT).
struct Rect {
    int left = 0;    ///< first column inside
    int top = 0;     ///< first row inside
    int right = 0;   ///< first column past the right edge
    int bottom = 0;  ///< first row past the bottom edge
    /// True when the rectangle holds no pixel (also when inverted).
    bool empty() const { return right <= left || bottom <= top; }
};

/// The pixels in both a and b (empty() when they do not overlap).
inline Rect intersect(const Rect& a, const Rect& b) {
    return {a.left > b.left ? a.left : b.left, a.top > b.top ? a.top : b.top,
            a.right < b.right ? a.right : b.right, a.bottom < b.bottom ? a.bottom : b.bottom};
}

/// D3D11_FILL_MODE: Wireframe draws a triangle's three edges as lines.
enum class FillMode : std::uint8_t { Solid, Wireframe };
/// D3D11_CULL_MODE: which facing of triangle is discarded at setup.
enum class CullMode : std::uint8_t { None, Front, Back };

/// D3D11_RASTERIZER_DESC, less multisampling. Front faces are clockwise on screen unless
/// front_counter_clockwise.
struct RasterizerState {
    FillMode fill = FillMode::Solid;      ///< FillMode
    CullMode cull = CullMode::Back;       ///< CullMode
    bool front_counter_clockwise = false; ///< front faces are counter-clockwise on screen
    bool scissor_enable = false;          ///< clip coverage to `scissor`
    Rect scissor{};                       ///< the scissor rectangle, used when scissor_enable
};

/// Throws std::invalid_argument naming the bad field of a viewport (NaN, negative size, beyond
/// D3D11's bounds, depth range outside [0, 1] or inverted).
void validate(const Viewport& viewport);

/// The pixels a viewport covers, rounded outwards and clipped to a target of width x height.
Rect viewport_rect(const Viewport& viewport, int width, int height);

}  // namespace tessera::raster
