#include "pipeline/back_end.hpp"

#include <algorithm>

namespace tessera::pipeline {

namespace {

/// Triangles whose part of the tile is at most this many pixels wide and high: their rows'
/// edge functions are evaluated at every pixel (small_triangle_rows) instead of rejecting and
/// accepting 8 x 8 blocks, whose tests cost more than they save on a triangle of a few blocks'
/// corners (the shadow pass's, about 17 pixels each).
constexpr int small_triangle_pixels = 16;

typedef double Doubles8 __attribute__((vector_size(64)));
typedef float Floats8 __attribute__((vector_size(32)));

/// raster::rasterize_rows for a small triangle (s.kind == Triangle) in r = its bounds inside
/// the tile: the same RowFragments, so the same bits, in rows within 8-pixel columns. The edge
/// functions are exact integers below 2^53 (raster/fixed_point.hpp), so doubles hold them
/// exactly, as rasterize_rows' do.
template <class Sink>
inline void small_triangle_rows(const raster::PrimitiveSetup& s, const raster::Rect& r, Sink&& sink) {
    const std::int64_t step = raster::subpixel_one;
    const Doubles8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
    // E > threshold for integers E: E - (threshold + 1/2) > 0, never 0 (exact: |E| < 2^51), so
    // the smallest of the three is positive where all pass, and its sign (kept by the
    // conversion to float) is the coverage.
    Doubles8 along[3];
    double down[3], cut[3];
    for (int i = 0; i < 3; ++i) {
        along[i] = lane * double(step * s.a[i]);
        down[i] = double(step * s.b[i]);
        cut[i] = double(s.threshold[i]) + 0.5;
    }
    for (int x = r.left & ~7; x < r.right; x += 8) {
        // The columns of r in this group of eight.
        const unsigned columns = ((1u << std::min(8, r.right - x)) - 1u) & ~((1u << std::max(0, r.left - x)) - 1u);
        double e[3];
        for (int i = 0; i < 3; ++i) {
            e[i] = double(s.a[i] * raster::pixel_centre(x) + s.b[i] * raster::pixel_centre(r.top) + s.c[i]);
        }
        for (int y = r.top; y < r.bottom; ++y, e[0] += down[0], e[1] += down[1], e[2] += down[2]) {
            const Doubles8 e0 = along[0] + e[0], e1 = along[1] + e[1], e2 = along[2] + e[2];
            const Doubles8 d0 = e0 - cut[0], d1 = e1 - cut[1], d2 = e2 - cut[2];
            const Doubles8 d01 = d0 < d1 ? d0 : d1;
            const Doubles8 least = d01 < d2 ? d01 : d2;
            const Lanes<8> sign(__builtin_convertvector(least, Floats8));
            const unsigned mask = ~LaneMask<8>(sign < 0.0f).bits() & columns;
            if (mask == 0) continue;
            raster::RowFragment f;
            f.x = x;
            f.y = y;
            f.mask = mask;
            const Floats8 l1 = __builtin_convertvector(e1, Floats8) * s.inv_area2;
            const Floats8 l2 = __builtin_convertvector(e2, Floats8) * s.inv_area2;
            std::memcpy(f.l1.data(), &l1, sizeof l1);
            std::memcpy(f.l2.data(), &l2, sizeof l2);
            sink(f);
        }
    }
}

/// depth_only_tile's work, inlined into a kernel per instruction set.
inline std::uint64_t depth_only_kernel(const PipelineState& state, const RenderTargets& targets,
                                       std::span<const raster::BinnedPrimitive> primitives,
                                       const raster::Rect& rect) {
    const detail::TileDepth depth(state, targets);
    std::uint64_t passed = 0;
    if (!primitives.empty()) depth.prefetch(rect);
    for (const raster::BinnedPrimitive& binned : primitives) {
        const raster::PrimitiveSetup& prim = *binned.setup;
        const float* planes = binned.planes;
        if (prim.kind == raster::PrimitiveKind::Triangle && depth) {
            // Rows of eight: no helpers are needed, and a row's depths are one load and store.
            const Lanes<8> z0(planes[0]), dz1(planes[1]), dz2(planes[2]);
            const auto test_row = [&](const raster::RowFragment& f) {
                Lanes<8> l1, l2;
                std::memcpy(&l1, f.l1.data(), sizeof l1);
                std::memcpy(&l2, f.l2.data(), sizeof l2);
                // eval_plane_quad's sum, in its order: the same bits.
                passed += unsigned(__builtin_popcount(depth.test_row(f.x, f.y, z0 + l1 * dz1 + l2 * dz2, f.mask)));
            };
            const raster::Rect r = raster::intersect(prim.bounds, rect);
            if (r.right - r.left <= small_triangle_pixels && r.bottom - r.top <= small_triangle_pixels) {
                if (!r.empty()) small_triangle_rows(prim, r, test_row);
            } else {
                raster::rasterize_rows(prim, rect, test_row);
            }
            continue;
        }
        raster::rasterize(prim, rect, [&](const raster::QuadFragment& q) {
            const unsigned mask = depth ? depth.test_quad(q.x, q.y, detail::eval_plane_quad(planes, 0, q), q.mask) : q.mask;
            passed += unsigned(__builtin_popcount(mask));
        });
    }
    return passed;
}

// A kernel per instruction set, as the lane kernels (back_end.hpp): flatten builds the
// rasterizer inlined into each for its instruction set (target_clones cannot be combined with
// flatten in Clang).
[[gnu::flatten]] std::uint64_t depth_only_portable(const PipelineState& state, const RenderTargets& targets,
                                                   std::span<const raster::BinnedPrimitive> primitives,
                                                   const raster::Rect& rect) {
    return depth_only_kernel(state, targets, primitives, rect);
}

[[gnu::target(TESSERA_LANES8_TARGET)]] [[gnu::flatten]] std::uint64_t depth_only_avx2(
    const PipelineState& state, const RenderTargets& targets, std::span<const raster::BinnedPrimitive> primitives,
    const raster::Rect& rect) {
    return depth_only_kernel(state, targets, primitives, rect);
}

[[gnu::target(TESSERA_LANES16_TARGET)]] [[gnu::flatten]]
std::uint64_t depth_only_avx512(const PipelineState& state, const RenderTargets& targets,
                                std::span<const raster::BinnedPrimitive> primitives,
                                const raster::Rect& rect) {
    return depth_only_kernel(state, targets, primitives, rect);
}

}  // namespace

std::uint64_t depth_only_tile(const PipelineState& state, const RenderTargets& targets,
                              std::span<const raster::BinnedPrimitive> primitives,
                              const raster::Rect& rect) {
#if !defined(__SANITIZE_THREAD__)
    // The baseline's popcount is a libgcc call per quad; AVX2's compares and selects are wider.
    static const bool avx512 = lane_width_native(LaneWidth::sixteen), avx2 = lane_width_native(LaneWidth::eight);
    if (avx512) return depth_only_avx512(state, targets, primitives, rect);
    if (avx2) return depth_only_avx2(state, targets, primitives, rect);
#endif
    return depth_only_portable(state, targets, primitives, rect);
}

}  // namespace tessera::pipeline
