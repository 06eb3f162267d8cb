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

Surface::Surface(int width, int height, Format format) : width_(width), height_(height), format_(format) {
    if (width <= 0 || height <= 0 || width > max_surface_dimension || height > max_surface_dimension) {
        throw std::invalid_argument("surface size " + std::to_string(width) + " x " + std::to_string(height) +
                                    " is outside 1 .. " + std::to_string(max_surface_dimension));
    }
    const std::size_t bytes = std::size_t(width) * std::size_t(height) * bytes_per_texel(format);
    try {
        data_.resize(bytes);
    } catch (const std::bad_alloc&) {
        throw AllocationError("cannot allocate a " + std::to_string(width) + " x " + std::to_string(height) + " " +
                              std::string(format_name(format)) + " surface: " + std::to_string(bytes >> 20) +
                              " MiB (out of memory)");
    }
}

void Surface::clear_rows(const glm::vec4& value, int first_row, int end_row) {
    if (empty() || first_row >= end_row) return;
    std::byte* begin = texel_address(0, first_row);
    const std::size_t size = std::size_t(end_row - first_row) * std::size_t(width_) * bytes_per_texel(format_);
    store(0, first_row, value);
    // Doubling copies of the texels done so far: log2(texels) large memcpy calls.
    for (std::size_t done = bytes_per_texel(format_); done < size; done *= 2) {
        std::memcpy(begin + done, begin, std::min(done, size - done));
    }
}

void Surface::clear_rect(const glm::vec4& value, const Rect& rect) {
    if (empty() || rect.empty()) return;
    if (rect.left == 0 && rect.right == width_) return clear_rows(value, rect.top, rect.bottom);
    std::byte* first = texel_address(rect.left, rect.top);
    const std::size_t row = std::size_t(rect.right - rect.left) * bytes_per_texel(format_);
    store(rect.left, rect.top, value);
    // The first row by doubling copies (clear_rows'), then a copy of it a row.
    for (std::size_t done = bytes_per_texel(format_); done < row; done *= 2) {
        std::memcpy(first + done, first, std::min(done, row - done));
    }
    for (int y = rect.top + 1; y < rect.bottom; ++y) std::memcpy(texel_address(rect.left, y), first, row);
}

}  // namespace tessera::raster
