// The viewer's pixel-history panel and its marker (Dear ImGui; built with the viewer).
#pragma once

#include "raster/surface.hpp"
#include "scene/pixel_history.hpp"

namespace tessera::apps {

/// A window "Pixel history" with one collapsible node per pass, its draws and fragments, the
/// winning fragment highlighted and the pixel stage's members with their values.
void history_panel(const scene::PixelHistory& history);

/// A cross in yellow with a black rim at (x, y) of an R8G8B8A8 image, its centre left clear.
void draw_marker(raster::Surface& image, int x, int y);

}  // namespace tessera::apps
