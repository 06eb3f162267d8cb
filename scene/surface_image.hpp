// Rendered surfaces to 8-bit images, for PNG output and image comparisons.
#pragma once

#include "raster/surface.hpp"
#include "scene/png_io.hpp"

namespace tessera::scene {

/// RGB (channels 3) or RGBA (4) bytes of a colour surface, converted with D3D11's FLOAT ->
/// UNORM rule (clamp, round to nearest) where the surface is not already 8-bit.
Image8 to_image(const raster::Surface& surface, int channels = 3);

}  // namespace tessera::scene
