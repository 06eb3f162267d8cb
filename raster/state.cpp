#include "raster/state.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "raster/fixed_point.hpp"

namespace tessera::raster {

namespace {
void require(bool ok, const char* field, float value, const char* why) {
    if (!ok) throw std::invalid_argument(std::string("viewport ") + field + " = " + std::to_string(value) + ": " + why);
}
}  // namespace

void validate(const Viewport& v) {
    require(std::isfinite(v.top_left_x) && v.top_left_x >= -viewport_bounds - 1 && v.top_left_x <= viewport_bounds,
            "TopLeftX", v.top_left_x, "must be finite and within D3D11's viewport bounds");
    require(std::isfinite(v.top_left_y) && v.top_left_y >= -viewport_bounds - 1 && v.top_left_y <= viewport_bounds,
            "TopLeftY", v.top_left_y, "must be finite and within D3D11's viewport bounds");
    require(std::isfinite(v.width) && v.width > 0.0f && v.top_left_x + v.width <= viewport_bounds, "Width", v.width,
            "must be positive and keep the viewport within D3D11's bounds");
    require(std::isfinite(v.height) && v.height > 0.0f && v.top_left_y + v.height <= viewport_bounds, "Height",
            v.height, "must be positive and keep the viewport within D3D11's bounds");
    require(v.min_depth >= 0.0f && v.min_depth <= 1.0f, "MinDepth", v.min_depth, "must lie in [0, 1]");
    require(v.max_depth >= 0.0f && v.max_depth <= 1.0f, "MaxDepth", v.max_depth, "must lie in [0, 1]");
    require(v.min_depth <= v.max_depth, "MinDepth", v.min_depth, "must not exceed MaxDepth");
}

Rect viewport_rect(const Viewport& v, int width, int height) {
    Rect r{int(std::floor(v.top_left_x)), int(std::floor(v.top_left_y)), int(std::ceil(v.top_left_x + v.width)),
           int(std::ceil(v.top_left_y + v.height))};
    return intersect(r, Rect{0, 0, width, height});
}

}  // namespace tessera::raster
