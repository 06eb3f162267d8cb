// Surfaces: the memory of render targets, depth buffers and textures, in D3D11's formats.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/state.hpp"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace tessera::raster {

/// DXGI_FORMAT: the texel formats surfaces can hold (UNORM colour, float colour, float depth).
enum class Format : std::uint8_t {
    R8_UNORM,
    R8G8B8A8_UNORM,
    R32_FLOAT,
    R32G32B32A32_FLOAT,
    D32_FLOAT,
};

/// The DXGI name without the prefix ("R8G8B8A8_UNORM"), for messages.
std::string_view format_name(Format format);
/// The size of one texel of the format.
constexpr std::size_t bytes_per_texel(Format format) {
    switch (format) {
    case Format::R8_UNORM: return 1;
    case Format::R8G8B8A8_UNORM: return 4;
    case Format::R32_FLOAT: return 4;
    case Format::R32G32B32A32_FLOAT: return 16;
    case Format::D32_FLOAT: return 4;
    }
    return 0;
}
/// How many channels the format stores (1 or 4); the others read as D3D11's defaults.
int channel_count(Format format);
/// True for the depth formats (D32_FLOAT), which the depth test reads and writes.
bool is_depth_format(Format format);

/// D3D11 FLOAT -> UNORM8: NaN -> 0, clamp to [0, 1], then round to nearest.
inline std::uint8_t float_to_unorm8(float value) {
    const float positive = value > 0.0f ? value : 0.0f;  // also NaN
    const float clamped = positive < 1.0f ? positive : 1.0f;
    return std::uint8_t(clamped * 255.0f + 0.5f);
}
/// D3D11 UNORM8 -> FLOAT: value / 255.
inline float unorm8_to_float(std::uint8_t value) { return float(value) * (1.0f / 255.0f); }

/// float_to_unorm8 of the four channels, packed little-endian (x in the low byte): one SSE2
/// sequence on x86-64 with the same results (max with 0 takes NaN to 0 as the scalar test
/// does; the multiply and add round the same; truncation is the conversion's).
inline std::uint32_t float4_to_unorm8x4(const glm::vec4& value) {
#if defined(__SSE2__)
    __m128 v = _mm_loadu_ps(&value.x);
    v = _mm_min_ps(_mm_max_ps(v, _mm_setzero_ps()), _mm_set1_ps(1.0f));
    v = _mm_add_ps(_mm_mul_ps(v, _mm_set1_ps(255.0f)), _mm_set1_ps(0.5f));
    const __m128i words = _mm_packs_epi32(_mm_cvttps_epi32(v), _mm_setzero_si128());
    return std::uint32_t(_mm_cvtsi128_si32(_mm_packus_epi16(words, words)));
#else
    return std::uint32_t(float_to_unorm8(value.x)) | std::uint32_t(float_to_unorm8(value.y)) << 8 |
           std::uint32_t(float_to_unorm8(value.z)) << 16 | std::uint32_t(float_to_unorm8(value.w)) << 24;
#endif
}

namespace detail {
/// A std::allocator on 64-byte (cache line) boundaries.
template <class T>
struct CacheLineAllocator {
    using value_type = T;
    static constexpr std::align_val_t alignment{64};
    CacheLineAllocator() = default;
    template <class U>
    CacheLineAllocator(const CacheLineAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), alignment)); }
    void deallocate(T* p, std::size_t n) noexcept { ::operator delete(p, n * sizeof(T), alignment); }
    template <class U>
    bool operator==(const CacheLineAllocator<U>&) const noexcept { return true; }
};
}  // namespace detail

/// The largest width or height of a surface (D3D11_REQ_TEXTURE2D_U_OR_V_DIMENSION).
inline constexpr int max_surface_dimension = 16384;

/// A std::bad_alloc that says what could not be allocated and how large it was.
class AllocationError : public std::bad_alloc {
public:
    explicit AllocationError(std::string what) : what_(std::move(what)) {}  ///< with the message
    const char* what() const noexcept override { return what_.c_str(); }     ///< the message
private:
    std::string what_;
};

/// One 2D image of texels in one format, rows top to bottom, tightly packed.
/// Texel values are read and written as vec4 in D3D11's conventions: missing channels read
/// as 0 for colour and 1 for alpha; a depth surface holds its value in x.
class Surface {
public:
    Surface() = default;
    /// Throws std::invalid_argument for a zero, negative or too large size, AllocationError
    /// (naming the size, format and bytes) when its memory cannot be had.
    Surface(int width, int height, Format format);

    int width() const { return width_; }     ///< in texels (0 when empty)
    int height() const { return height_; }   ///< in texels (0 when empty)
    Format format() const { return format_; }  ///< the texel format
    /// True for a default-constructed surface, which has no texels.
    bool empty() const { return width_ == 0; }

    /// The texel at column x, row y (in range) as vec4, converted from the format. Always
    /// inlined: the output merger and the samplers call it per pixel.
    [[gnu::always_inline]] glm::vec4 load(int x, int y) const {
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
    /// Writes the texel at column x, row y (in range), converted to the format: UNORM channels
    /// saturate and round, channels the format lacks are dropped.
    [[gnu::always_inline]] void store(int x, int y, const glm::vec4& value) {
        std::byte* p = texel_address(x, y);
        switch (format_) {
        case Format::R8_UNORM: p[0] = std::byte(float_to_unorm8(value.x)); break;
        case Format::R8G8B8A8_UNORM: {
            const std::uint32_t packed = float4_to_unorm8x4(value);
            std::memcpy(p, &packed, sizeof packed);
            break;
        }
        case Format::R32_FLOAT:
        case Format::D32_FLOAT: std::memcpy(p, &value.x, sizeof(float)); break;
        case Format::R32G32B32A32_FLOAT: std::memcpy(p, &value, sizeof value); break;
        }
    }
    /// Stores value into every texel.
    void clear(const glm::vec4& value) { clear_rows(value, 0, height_); }
    /// Stores value into every texel of rows [first_row, end_row) (in range, first_row <= end_row).
    void clear_rows(const glm::vec4& value, int first_row, int end_row);
    /// Stores value into every texel of `rect` (in range): clear's bytes.
    void clear_rect(const glm::vec4& value, const Rect& rect);

    /// The float at (x, y) of a 32-bit float surface (D32_FLOAT, R32_FLOAT), without the format
    /// switch: the depth test's fast path.
    float load_depth(int x, int y) const { return reinterpret_cast<const float*>(data_.data())[index(x, y)]; }
    /// Writes the float at (x, y) of a 32-bit float surface, as load_depth reads it.
    void store_depth(int x, int y, float depth) { reinterpret_cast<float*>(data_.data())[index(x, y)] = depth; }

    /// All texels' bytes, row after row (width() * bytes_per_texel(format()) bytes a row).
    ///@{
    std::span<std::byte> bytes() { return {data_.data(), data_.size()}; }
    std::span<const std::byte> bytes() const { return {data_.data(), data_.size()}; }
    ///@}
    /// The first byte of the texel at column x, row y (in range).
    ///@{
    std::byte* texel_address(int x, int y) { return data_.data() + index(x, y) * bytes_per_texel(format_); }
    const std::byte* texel_address(int x, int y) const {
        return data_.data() + index(x, y) * bytes_per_texel(format_);
    }
    ///@}

private:
    std::size_t index(int x, int y) const { return std::size_t(y) * std::size_t(width_) + std::size_t(x); }

    int width_ = 0;
    int height_ = 0;
    Format format_ = Format::R8G8B8A8_UNORM;
    /// Texel memory on 64-byte (cache line) boundaries: with row pitches that are multiples of
    /// 64 bytes, two threads shading neighbouring tiles never write to the same cache line.
    std::vector<std::byte, detail::CacheLineAllocator<std::byte>> data_;
};

}  // namespace tessera::raster
