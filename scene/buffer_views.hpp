// Buffer views: an intermediate target of the frame, or a diagnostic of the terrain's shading,
// in place of the frame (`tessera render --view NAME`, the viewer's panel).
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "scene/frame.hpp"
#include "scene/png_io.hpp"

namespace tessera::scene {

/// What a buffer view shows.
enum class BufferView {
    Frame,           ///< the frame (the back buffer)
    ShadowMap,       ///< pass 1's 2048 x 2048 depth, its range mapped to black .. white
    Depth,           ///< pass 2's z / w texture, its range mapped (needs depth of field)
    Scene,           ///< pass 3's scene texture
    HorizontalBlur,  ///< pass 4's result (needs depth of field)
    Normal,          ///< the terrain's normal-mapped shading normal, n * 0.5 + 0.5
    Tangent,         ///< the terrain's tangent, as the normal
    Binormal,        ///< the terrain's binormal, as the normal
    NDotL,           ///< the terrain's N . L (the light's intensity), grey
    Shadow,          ///< the terrain's shadow factor: white lit, black in shadow
    Tessellation,    ///< a heat map of each terrain patch's largest factor: blue 1 .. red 64
    Wireframe,       ///< the terrain's triangles in yellow over the lit frame
};

/// The views' names as --view takes them, in BufferView's order ("frame", "shadow-map", ...).
std::span<const std::string_view> buffer_view_names();
/// The view of that name; nullopt for an unknown name.
std::optional<BufferView> parse_buffer_view(std::string_view name);
/// The view's name.
std::string_view buffer_view_name(BufferView view);

/// Renders the frame and returns the view as RGBA bytes: the frame's size, the shadow map's for
/// ShadowMap. Throws std::invalid_argument for a view the settings do not draw (Depth and
/// HorizontalBlur without depth of field) or bad settings.
Image8 render_view(FrameRenderer& renderer, const FrameSettings& settings, BufferView view);

/// A depth surface (D32 or R32F) as grey RGBA: its values below 1 (the clear value) mapped from
/// their minimum (white) to their maximum (black), cleared texels black, so that a narrow range is
/// visible.
Image8 depth_image(const raster::Surface& depth);

}  // namespace tessera::scene
