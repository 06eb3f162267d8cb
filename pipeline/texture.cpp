#include "pipeline/texture.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tessera::pipeline {

namespace {

std::string size_text(int width, int height) { return std::to_string(width) + " x " + std::to_string(height); }

[[noreturn]] void throw_bad_level(int mip, int count) {
    throw std::out_of_range("mip level " + std::to_string(mip) + " is outside 0 .. " + std::to_string(count - 1) +
                            " (the texture has " + std::to_string(count) + " levels)");
}

/// One texel of the next level down: the bilinear sample of `src` at the centre of texel
/// (x, y) of a dst_w x dst_h level. Along an axis the centre (i + 0.5) / dst in normalized
/// coordinates is, in source texels less 0.5, ((2i + 1) * src - dst) / (2 * dst): exactly
/// 2i + 0.5 for an even source (the 2 x 2 box), and unshifted for an odd one.
glm::vec4 box_texel(const raster::Surface& src, int x, int y, int dst_w, int dst_h) {
    const int sw = src.width();
    const int sh = src.height();
    const float su = float((2 * x + 1) * sw - dst_w) / float(2 * dst_w);
    const float sv = float((2 * y + 1) * sh - dst_h) / float(2 * dst_h);
    const float fu = std::floor(su);
    const float fv = std::floor(sv);
    const float wu1 = su - fu;
    const float wv1 = sv - fv;
    const float wu0 = 1.0f - wu1;
    const float wv0 = 1.0f - wv1;
    const int x0 = std::clamp(int(fu), 0, sw - 1);
    const int x1 = std::clamp(int(fu) + 1, 0, sw - 1);
    const int y0 = std::clamp(int(fv), 0, sh - 1);
    const int y1 = std::clamp(int(fv) + 1, 0, sh - 1);
    return src.load(x0, y0) * (wu0 * wv0) + src.load(x0, y1) * (wu0 * wv1) + src.load(x1, y0) * (wu1 * wv0) +
           src.load(x1, y1) * (wu1 * wv1);
}

}  // namespace

int full_mip_count(int width, int height) {
    int size = std::max(width, height);
    int count = 1;
    while (size > 1) {
        size /= 2;
        ++count;
    }
    return count;
}

TextureView::TextureView(std::span<const raster::Surface> chain) {
    if (chain.empty()) return;
    const raster::Surface& level0 = chain[0];
    if (level0.empty()) throw std::invalid_argument("texture view: level 0 is an empty surface");
    const int full = full_mip_count(level0.width(), level0.height());
    if (int(chain.size()) > full) {
        throw std::invalid_argument("texture view: " + std::to_string(chain.size()) + " levels for a " +
                                    size_text(level0.width(), level0.height()) + " level 0, whose full chain has " +
                                    std::to_string(full));
    }
    for (std::size_t i = 1; i < chain.size(); ++i) {
        const raster::Surface& s = chain[i];
        const int w = std::max(1, level0.width() >> i);
        const int h = std::max(1, level0.height() >> i);
        if (s.width() != w || s.height() != h) {
            throw std::invalid_argument("texture view: level " + std::to_string(i) + " is " +
                                        size_text(s.width(), s.height()) + ", expected " + size_text(w, h));
        }
        if (s.format() != level0.format()) {
            throw std::invalid_argument("texture view: level " + std::to_string(i) + " is " +
                                        std::string(raster::format_name(s.format())) + ", level 0 is " +
                                        std::string(raster::format_name(level0.format())));
        }
    }
    levels_ = chain.data();
    count_ = int(chain.size());
}

const raster::Surface& TextureView::level(int mip) const {
    if (mip < 0 || mip >= count_) throw_bad_level(mip, count_);
    return levels_[mip];
}

Texture2D::Texture2D(raster::Surface level0) {
    if (level0.empty()) throw std::invalid_argument("Texture2D: level 0 is an empty surface");
    levels_.push_back(std::move(level0));
}

Texture2D::Texture2D(std::span<const std::uint8_t> pixels, int width, int height, int channels) {
    if (channels != 1 && channels != 3 && channels != 4) {
        throw std::invalid_argument("Texture2D: " + std::to_string(channels) +
                                    " channels per pixel; 8-bit pixels must have 1, 3 or 4");
    }
    raster::Surface surface(width, height, channels == 1 ? raster::Format::R8_UNORM : raster::Format::R8G8B8A8_UNORM);
    const std::size_t texels = std::size_t(width) * std::size_t(height);
    const std::size_t expected = texels * std::size_t(channels);
    if (pixels.size() != expected) {
        throw std::invalid_argument("Texture2D: " + std::to_string(pixels.size()) + " bytes of pixels for " +
                                    size_text(width, height) + " x " + std::to_string(channels) +
                                    " channels, expected " + std::to_string(expected));
    }
    std::byte* out = surface.bytes().data();
    if (channels == 3) {
        for (std::size_t i = 0; i < texels; ++i) {
            out[4 * i + 0] = std::byte(pixels[3 * i + 0]);
            out[4 * i + 1] = std::byte(pixels[3 * i + 1]);
            out[4 * i + 2] = std::byte(pixels[3 * i + 2]);
            out[4 * i + 3] = std::byte(255);
        }
    } else {
        std::memcpy(out, pixels.data(), expected);
    }
    levels_.push_back(std::move(surface));
}

const raster::Surface& Texture2D::level(int mip) const {
    if (mip < 0 || mip >= mip_levels()) throw_bad_level(mip, mip_levels());
    return levels_[std::size_t(mip)];
}

raster::Surface& Texture2D::level(int mip) {
    if (mip < 0 || mip >= mip_levels()) throw_bad_level(mip, mip_levels());
    return levels_[std::size_t(mip)];
}

raster::Format Texture2D::format() const {
    if (levels_.empty()) throw std::logic_error("Texture2D::format of an empty texture");
    return levels_[0].format();
}

void Texture2D::generate_mips() {
    if (levels_.empty()) throw std::logic_error("Texture2D::generate_mips on an empty texture");
    const raster::Format format = levels_[0].format();
    if (raster::is_depth_format(format)) {
        throw std::invalid_argument("Texture2D::generate_mips: format " + std::string(raster::format_name(format)) +
                                    " is a depth format, which D3D11 cannot generate mips for");
    }
    const int count = full_mip_count(levels_[0].width(), levels_[0].height());
    levels_.resize(1);
    levels_.reserve(std::size_t(count));
    for (int i = 1; i < count; ++i) {
        const raster::Surface& src = levels_[std::size_t(i - 1)];
        const int w = std::max(1, src.width() / 2);
        const int h = std::max(1, src.height() / 2);
        raster::Surface dst(w, h, format);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) dst.store(x, y, box_texel(src, x, y, w, h));
        }
        levels_.push_back(std::move(dst));  // capacity reserved: `src` stays valid
    }
}

}  // namespace tessera::pipeline
