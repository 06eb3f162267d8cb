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

/// Integer bits of Tessera's fixed point, sign included: 17.8. D3D11 requires at least 16.8
/// (functional spec 15.16, about [-32768, 32767] pixels); the one bit more holds the guard band
/// below and the float rounding at its edges.
inline constexpr int fixed_integer_bits = 17;
/// The extremes of a snapped coordinate, in fixed point (FixedMin and FixedMax of spec 3.2.4.1):
/// -65536 and 65536 - 1/256 pixels.
///@{
inline constexpr std::int64_t fixed_min = -(std::int64_t(1) << (fixed_integer_bits - 1 + subpixel_bits));
inline constexpr std::int64_t fixed_max = -fixed_min - 1;
///@}
/// The same extremes in pixels.
///@{
inline constexpr double fixed_min_pixels = double(fixed_min) / double(subpixel_one);
inline constexpr double fixed_max_pixels = double(fixed_max) / double(subpixel_one);
///@}

/// Screen coordinates are kept within +-guard_band_pixels by clipping x and y in clip space
/// (only for primitives that reach beyond it), well inside the fixed-point range. A snapped
/// coordinate fits in 25 bits, an edge function's products in 51: 64-bit edge functions are
/// exact for any input.
inline constexpr float guard_band_pixels = 32768.0f;

/// The render target and viewport edge limit (D3D11_VIEWPORT_BOUNDS_MAX).
inline constexpr float viewport_bounds = 32767.0f;

/// True when a screen coordinate lies in the fixed-point range, so that snapping keeps it.
inline bool in_fixed_range(float pixels) { return pixels >= fixed_min_pixels && pixels <= fixed_max_pixels; }

/// Snaps a screen coordinate in pixels to fixed point as D3D11 converts float to fixed point
/// (3.2.4.1): to nearest even, clamped to [fixed_min, fixed_max] (infinities too), NaN to 0.
inline std::int64_t snap_to_fixed(float pixels) {
    const double f = double(pixels) * double(subpixel_one);
    if (std::isnan(f)) return 0;
    if (f >= double(fixed_max)) return fixed_max;
    if (f <= double(fixed_min)) return fixed_min;
    // To nearest even in the current (default) rounding mode, as nearbyint, without its libm
    // call in the baseline instruction set: |f| < 2^51, so adding 1.5 * 2^52 leaves no fraction
    // bits and the addition itself rounds.
    constexpr double round_shift = 6755399441055744.0;  // 1.5 * 2^52
    static_assert(double(fixed_max) < 2251799813685248.0, "the fixed range must be below 2^51");
    return std::int64_t((f + round_shift) - round_shift);
}

/// The fixed-point position of pixel index i's centre.
inline constexpr std::int64_t pixel_centre(std::int64_t i) { return i * subpixel_one + subpixel_half; }

/// floor(a / b) for b > 0.
inline constexpr std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    std::int64_t q = a / b;
    return (a % b != 0 && a < 0) ? q - 1 : q;
}

}  // namespace tessera::raster
