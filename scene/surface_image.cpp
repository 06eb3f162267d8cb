#include "scene/surface_image.hpp"

#include <stdexcept>
#include <string>

namespace tessera::scene {

Image8 to_image(const raster::Surface& surface, int channels) {
    if (channels != 3 && channels != 4) {
        throw std::invalid_argument("image of " + std::to_string(channels) + " channels: 3 or 4 expected");
    }
    Image8 image{surface.width(), surface.height(), channels, {}};
    image.pixels.resize(std::size_t(image.width) * std::size_t(image.height) * std::size_t(channels));
    std::size_t i = 0;
    for (int y = 0; y < surface.height(); ++y) {
        for (int x = 0; x < surface.width(); ++x) {
            const glm::vec4 c = surface.load(x, y);
            for (int k = 0; k < channels; ++k) image.pixels[i++] = raster::float_to_unorm8(c[k]);
        }
    }
    return image;
}

}  // namespace tessera::scene
