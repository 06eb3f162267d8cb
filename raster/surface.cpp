#include "raster/surface.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace tessera::raster {

std::string_view format_name(Format format) {
    switch (format) {
    case Format::R8_UNORM: return "R8_UNORM";
    case Format::R8G8B8A8_UNORM: return "R8G8B8A8_UNORM";
    case Format::R32_FLOAT: return "R32_FLOAT";
    case Format::R32G32B32A32_FLOAT: return "R32G32B32A32_FLOAT";
    case Format::D32_FLOAT: return "D32_FLOAT";
    }
    return "unknown";
}

std::size_t bytes_per_texel(Format format) {
    switch (format) {
    case Format::R8_UNORM: return 1;
    case Format::R8G8B8A8_UNORM: return 4;
    case Format::R32_FLOAT: return 4;
    case Format::R32G32B32A32_FLOAT: return 16;
    case Format::D32_FLOAT: return 4;
    }
    return 0;
}

int channel_count(Format format) {
    switch (format) {
    case Format::R8_UNORM: return 1;
    case Format::R8G8B8A8_UNORM: return 4;
    case Format::R32_FLOAT: return 1;
    case Format::R32G32B32A32_FLOAT: return 4;
    case Format::D32_FLOAT: return 1;
    }
    return 0;
}

bool is_depth_format(Format format) { return format == Format::D32_FLOAT; }

std::uint8_t float_to_unorm8(float value) {
    if (!(value > 0.0f)) return 0;  // also NaN
    if (value >= 1.0f) return 255;
    return std::uint8_t(value * 255.0f + 0.5f);
}

Surface::Surface(int width, int height, Format format) : width_(width), height_(height), format_(format) {
    if (width <= 0 || height <= 0 || width > max_surface_dimension || height > max_surface_dimension) {
        throw std::invalid_argument("surface size " + std::to_string(width) + " x " + std::to_string(height) +
                                    " is outside 1 .. " + std::to_string(max_surface_dimension));
    }
    data_.resize(std::size_t(width) * std::size_t(height) * bytes_per_texel(format));
}

glm::vec4 Surface::load(int x, int y) const {
    const std::byte* p = texel_address(x, y);
    switch (format_) {
    case Format::R8_UNORM: return {unorm8_to_float(std::uint8_t(p[0])), 0.0f, 0.0f, 1.0f};
    case Format::R8G8B8A8_UNORM:
        return {unorm8_to_float(std::uint8_t(p[0])), unorm8_to_float(std::uint8_t(p[1])),
                unorm8_to_float(std::uint8_t(p[2])), unorm8_to_float(std::uint8_t(p[3]))};
    case Format::R32_FLOAT:
    case Format::D32_FLOAT: {
        float v;
        std::memcpy(&v, p, sizeof v);
        return {v, 0.0f, 0.0f, 1.0f};
    }
    case Format::R32G32B32A32_FLOAT: {
        glm::vec4 v;
        std::memcpy(&v, p, sizeof v);
        return v;
    }
    }
    return {};
}

void Surface::store(int x, int y, const glm::vec4& value) {
    std::byte* p = texel_address(x, y);
    switch (format_) {
    case Format::R8_UNORM: p[0] = std::byte(float_to_unorm8(value.x)); break;
    case Format::R8G8B8A8_UNORM:
        for (int c = 0; c < 4; ++c) p[c] = std::byte(float_to_unorm8(value[c]));
        break;
    case Format::R32_FLOAT:
    case Format::D32_FLOAT: std::memcpy(p, &value.x, sizeof(float)); break;
    case Format::R32G32B32A32_FLOAT: std::memcpy(p, &value, sizeof value); break;
    }
}

void Surface::clear(const glm::vec4& value) {
    if (empty()) return;
    store(0, 0, value);
    const std::size_t texel = bytes_per_texel(format_);
    for (std::size_t offset = texel; offset < data_.size(); offset += texel) {
        std::memcpy(data_.data() + offset, data_.data(), texel);
    }
}

}  // namespace tessera::raster
