#include "raster/rasterize.hpp"

namespace tessera::raster::detail {

// Pixels of the 8 x 8 block at (bx, by) whose centres a triangle covers, within columns
// [x0, x1) and rows [y0, y1) of the block (bit y * 8 + x). A row's eight pixels are two vectors
// of four int64 edge values per edge, stepped by a * subpixel_one across and b * subpixel_one
// down: the same exact integers as evaluating each pixel (AVX2: vpcmpgtq, four at once).
TESSERA_AVX2_CLONES std::uint64_t block_coverage(const PrimitiveSetup& s, int bx, int by, int x0, int x1, int y0,
                                                 int y1) {
    typedef std::int64_t i64x4 __attribute__((vector_size(32)));
    i64x4 left[3], right[3], threshold[3];  // the edges at pixels 0..3 and 4..7 of row y0
    std::int64_t down[3];
    for (int i = 0; i < 3; ++i) {
        const std::int64_t across = s.a[i] * subpixel_one;
        const std::int64_t first = s.a[i] * pixel_centre(bx) + s.b[i] * pixel_centre(by + y0) + s.c[i];
        left[i] = i64x4{0, 1, 2, 3} * across + first;
        right[i] = i64x4{4, 5, 6, 7} * across + first;
        threshold[i] = i64x4{} + s.threshold[i];
        down[i] = s.b[i] * subpixel_one;
    }
    const unsigned columns = ((1u << x1) - 1u) & ~((1u << x0) - 1u);
    std::uint64_t mask = 0;
    for (int y = y0; y < y1; ++y) {
        const i64x4 in_left = (left[0] > threshold[0]) & (left[1] > threshold[1]) & (left[2] > threshold[2]);
        const i64x4 in_right = (right[0] > threshold[0]) & (right[1] > threshold[1]) & (right[2] > threshold[2]);
        // Lane k's bit k (left) or k + 4 (right), OR-reduced across the four lanes.
        i64x4 bits = (in_left & i64x4{1, 2, 4, 8}) | (in_right & i64x4{16, 32, 64, 128});
        bits |= __builtin_shufflevector(bits, bits, 2, 3, 0, 1);
        bits |= __builtin_shufflevector(bits, bits, 1, 0, 3, 2);
        mask |= std::uint64_t(unsigned(bits[0]) & columns) << (8 * y);
        for (int i = 0; i < 3; ++i) {
            left[i] += down[i];
            right[i] += down[i];
        }
    }
    return mask;
}

}  // namespace tessera::raster::detail
