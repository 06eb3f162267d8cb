// D3D11's fixed-point rasterization constants (functional spec 3.2.4, 3.4.2): one place for all.
#pragma once

#include <cmath>
#include <cstdint>

namespace tessera::raster {

/// Vertices snap to 16.8 fixed point: 8 bits of sub-pixel precision.
inline constexpr int subpixel_bits = 8;
/// One pixel in fixed point.
inline constexpr std::int64_t subpixel_one = std::int64_t(1) << subpixel_bits;
/// Half a pixel in fixed point: a pixel's centre from its corner.
inline constexpr std::int64_t subpixel_half = subpixel_one / 2;

/// Screen coordinates are kept within +-guard_band_pixels by clipping x and y in clip space
/// (only for primitives that reach beyond it). With 8 fractional bits a coordinate then fits in
/// 24 bits and an edge function's products in 49, so 64-bit edge functions are exact.
inline constexpr float guard_band_pixels = 32768.0f;

/// The render target and viewport edge limit (D3D11_VIEWPORT_BOUNDS_MAX).
inline constexpr float viewport_bounds = 32767.0f;

/// Snaps a screen coordinate in pixels to 16.8 fixed point, rounding to nearest even as D3D11
/// converts float to fixed point.
inline std::int64_t snap_to_fixed(float pixels) {
    return std::int64_t(std::nearbyint(double(pixels) * double(subpixel_one)));
}

/// The fixed-point position of pixel index i's centre.
inline constexpr std::int64_t pixel_centre(std::int64_t i) { return i * subpixel_one + subpixel_half; }

/// floor(a / b) for b > 0.
inline constexpr std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

}  // namespace tessera::raster
