#include "pipeline/pipeline.hpp"

namespace tessera::pipeline {

DrawStats& DrawStats::operator+=(const DrawStats& o) {
    vertices_shaded += o.vertices_shaded;
    primitives += o.primitives;
    patches_culled += o.patches_culled;
    domain_points += o.domain_points;
    geometry_out += o.geometry_out;
    non_finite += o.non_finite;
    clipped_away += o.clipped_away;
    culled += o.culled;
    rasterized += o.rasterized;
    pixels_shaded += o.pixels_shaded;
    return *this;
}

std::pair<int, int> validate_targets(const RenderTargets& targets) {
    int width = 0, height = 0;
    const auto check = [&](const raster::Surface& s, const std::string& slot) {
        if (s.empty()) throw std::invalid_argument(slot + " is an empty surface");
        if (width == 0) {
            width = s.width();
            height = s.height();
        } else if (s.width() != width || s.height() != height) {
            throw std::invalid_argument(slot + " is " + std::to_string(s.width()) + " x " + std::to_string(s.height()) +
                                        " but the other bound targets are " + std::to_string(width) + " x " +
                                        std::to_string(height));
        }
    };
    for (std::size_t i = 0; i < targets.color.size(); ++i) {
        if (!targets.color[i]) continue;
        const std::string slot = "render target " + std::to_string(i);
        if (raster::is_depth_format(targets.color[i]->format())) {
            throw std::invalid_argument(slot + " has the depth format " +
                                        std::string(raster::format_name(targets.color[i]->format())));
        }
        check(*targets.color[i], slot);
    }
    if (targets.depth) {
        if (targets.depth->format() != raster::Format::D32_FLOAT) {
            throw std::invalid_argument("depth buffer has format " +
                                        std::string(raster::format_name(targets.depth->format())) +
                                        ", not D32_FLOAT");
        }
        check(*targets.depth, "depth buffer");
    }
    if (width == 0) throw std::invalid_argument("no render target or depth buffer is bound");
    return {width, height};
}

}  // namespace tessera::pipeline
